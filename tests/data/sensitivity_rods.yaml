kanedyn: 1
name: Two rigid rods, the first pinned at O in Cartesian coordinates, the tip striking a wall
description: >
  Rod 1 (rigid body, mass center (x1, y1), angle th1) is pinned at its end to the fixed point O by
  two holonomic constraints; rod 2 is hinged at rod 1's far end at the relative angle th2. The tip
  P2 of rod 2 strikes the wall point W along +x. Used by the sensitivity tests: a rigid body,
  holonomic constraints with solved coordinates, inertia depending on parameters.
parameters: {l1: 1.0, l2: 0.8, m1: 1.2, m2: 0.7, xw: 1.5}

coordinates: [x1, y1, th1, th2]

frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: th1}}
  B: {parent: A, rotation: {axis: [0, 0, 1], angle: th2}}

points:
  O:  {fixed_in: N}
  G1: {from: O, position: [x1, y1, 0], frame: N}
  P1: {from: G1, position: [l1/2, 0, 0], frame: A}
  G2: {from: P1, position: [l2/2, 0, 0], frame: B}
  P2: {from: G2, position: [l2/2, 0, 0], frame: B}
  W:  {from: O, position: [xw, 0, 0], frame: N}

bodies:
  rod1: {frame: A, mass_center: G1, mass: m1, inertia: [0.001, m1*l1^2/12, m1*l1^2/12, 0, 0, 0]}
  rod2: {frame: B, mass_center: G2, mass: m2, inertia: [0.001, m2*l2^2/12, m2*l2^2/12, 0, 0, 0]}

constraints:
  holonomic:
    - x1 - l1/2*cos(th1)
    - y1 - l1/2*sin(th1)
  dependent: [u1, u2]

state:
  coordinates: {x1: 0.4, y1: 0.2, th1: 0.5, th2: -1.1}
  solve: [x1, y1]
  speeds: {u3: 1.3, u4: 0.8}

impulse:
  impacts:
    - name: wall
      points: [P2, W]
      normal: [-1, 0, 0]
      restitution: 0.6
