kanedyn: 1
name: Rod landing flat on a rising platform while driven sideways (codegen test)
# tests/codegen: the generated impulse solve where the library's terms that the examples leave at
# zero are not: two simultaneous impacts (a 2 x 2 restitution system), impact points that move in
# explicit time (the platform rises at w: r0 != 0) and a constraint with a time term (the centre
# is driven sideways at vd: c != 0, so B and b are not zero).
parameters: {m: 1.5, Iy: 0.08, l: 0.8, w: 0.7, vd: 0.4}

coordinates: [x, z, th]
speeds:
  u1: x'
  u2: z'
  u3: th'

frames:
  N: inertial
  R: {parent: N, rotation: {axis: [0, 1, 0], angle: th}}

points:
  O:  {fixed_in: N}
  G:  {from: O, position: [x, 0, z], frame: N}
  E1: {from: G, position: [-l/2, 0, 0], frame: R}
  E2: {from: G, position: [l/2, 0, 0], frame: R}
  S1: {from: O, position: [-l/2, 0, w*t], frame: N}   # platform points under the ends at t = 0
  S2: {from: O, position: [l/2, 0, w*t], frame: N}

bodies:
  R: {frame: R, mass_center: G, mass: m, inertia: [0.01, Iy, Iy, 0, 0, 0]}

constraints:
  nonholonomic:
    - {name: drive, expr: "u1 - vd"}
  dependent: [u1]

state:
  coordinates: {x: 0, z: 0, th: 0}
  speeds: {u2: -2.0, u3: 0.9}            # falling and turning: both ends approach the platform

impulse:
  impacts:
    - {name: left, points: [E1, S1], normal: [0, 0, 1], restitution: 0.6}
    - {name: right, points: [E2, S2], normal: [0, 0, 1], restitution: 0.3}
