kanedyn: 1
name: Particle striking a wall, restitution a parameter
description: >
  A particle of mass m moving along x at speed u strikes a fixed wall with Newton's restitution e,
  a parameter: u_after = -e u and lambda = m (1 + e) u in closed form, for every value of e given
  after loading (Python's state(parameters=...), impulse_batch, sweeps).
parameters: {m: 2.0, e: 0.5}
coordinates: [x]
speeds: {u: x'}
frames:
  N: inertial
points:
  O: {fixed_in: N}
  P: {from: O, position: [x, 0, 0], frame: N}
  W: {from: O, position: [1, 0, 0], frame: N}
particles:
  P: {mass: m}
state:
  coordinates: {x: 1}
  speeds: {u: 3}
impulse:
  impacts:
    - {name: wall, points: [P, W], normal: [-1, 0, 0], restitution: e}
