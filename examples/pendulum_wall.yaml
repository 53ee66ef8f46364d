kanedyn: 1
name: Pendulum bob hitting a wall
parameters: {L: 1.0, m: 1.0}
coordinates: [th]                  # speeds default to u1 = th'
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: th}}
points:
  O: {fixed_in: N}
  P: {from: O, position: [L, 0, 0], frame: A}
  W: {from: O, position: [0, -1, 0], frame: N}   # a fixed point: the wall
particles:
  P: {mass: m}
state:
  coordinates: {th: -1.5707963267948966}
  speeds: {u1: 2}
impulse:
  impacts:
    - {name: wall, points: [P, W], normal: [-1, 0, 0], restitution: 0.5}
