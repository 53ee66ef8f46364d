kanedyn: 1
name: Bouncing ball
description: >
  A ball dropped from 1 m onto a floor with restitution 0.8. Apex heights fall by e^2 per bounce;
  once the rebound speed would drop below rest_speed the ball stays on the floor (a resting
  contact) and the run goes on.
parameters: {m: 1.0, g: 9.81}
coordinates: [y]
speeds: {v: y'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [0, y, 0], frame: N}
particles:
  P: {mass: m}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {y: 1.0}
  speeds: {v: 0}
simulate:
  duration: 6
  output: 0.005
  integrator: {method: bdf, rtol: 1e-10, atol: 1e-12}
  contacts:
    - {name: floor, point: P, gap: y, normal: [0, 1, 0], restitution: 0.8, rest_speed: 0.01}
  events:
    - {name: apex, when: v, direction: falling}
