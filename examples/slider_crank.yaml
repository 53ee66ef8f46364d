kanedyn: 1
name: Slider-crank whose slider strikes a stop
description: >
  A crank OA (uniform bar, rigid body) turns about the fixed pivot O; a connecting rod AB (uniform
  bar, rigid body) joins the crank pin A to the slider S (a particle) that runs along the x axis of
  N. The rod is described by the absolute coordinates of its mass center (x2, y2) and its angle q2,
  the slider by x3: five coordinates for one degree of freedom, closed by four loop-closure
  (pin) constraints. Turning clockwise (u1 < 0), the crank drives the slider towards +x into a stop
  fixed in N, with restitution e.
parameters: {L1: 0.3, L2: 1.0, m1: 2.0, m2: 3.0, m3: 1.5, xs: 1.25287752}

coordinates: [q1, x2, y2, q2, x3]
speeds:
  u1: q1'                            # crank angular speed (the independent speed)
  u2: x2'                            # rod mass-center velocity, N components
  u3: y2'
  u4: q2'                            # rod angular speed
  u5: x3'                            # slider speed

frames:
  N: inertial
  C: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}   # crank, c1 from O to A
  R: {parent: N, rotation: {axis: [0, 0, 1], angle: q2}}   # rod, r1 from A to B

points:
  O:    {fixed_in: N}
  G1:   {from: O,  position: [L1/2, 0, 0], frame: C}        # crank mass center
  A:    {from: O,  position: [L1, 0, 0], frame: C}          # crank pin, on the crank
  G2:   {from: O,  position: [x2, y2, 0], frame: N}         # rod mass center
  Ar:   {from: G2, position: [-L2/2, 0, 0], frame: R}       # rod end at the crank pin (= A)
  B:    {from: G2, position: [L2/2, 0, 0], frame: R}        # rod end at the slider (= S)
  S:    {from: O,  position: [x3, 0, 0], frame: N}          # slider
  Stop: {from: O,  position: [xs, 0, 0], frame: N}          # fixed: constant components

particles:
  S: {mass: m3}

bodies:
  # Uniform bars along their body x axis: central inertia m L^2/12 about y and z; the small Ixx
  # (a bar of finite thickness) keeps the inertia positive definite and plays no part in plane motion.
  crank: {frame: C, mass_center: G1, mass: m1, inertia: [1e-4, m1*L1^2/12, m1*L1^2/12, 0, 0, 0]}
  rod:   {frame: R, mass_center: G2, mass: m2, inertia: [1e-4, m2*L2^2/12, m2*L2^2/12, 0, 0, 0]}

constraints:
  holonomic:                         # the rod's ends coincide with the crank pin and the slider
    - {name: pinA_x, expr: "x2 - L2/2*cos(q2) - L1*cos(q1)"}
    - {name: pinA_y, expr: "y2 - L2/2*sin(q2) - L1*sin(q1)"}
    - {name: pinB_x, expr: "x2 + L2/2*cos(q2) - x3"}
    - {name: pinB_y, expr: "y2 + L2/2*sin(q2)"}
  dependent: [u2, u3, u4, u5]

state:
  coordinates: {q1: 0.5, x2: 0.7, y2: 0.1, q2: -0.1, x3: 1.2}
  solve: [x2, y2, q2, x3]            # values above are guesses; Newton finds the closed loop
  speeds: {u1: -4.0}                 # clockwise: the slider moves towards +x

impulse:
  impacts:
    - name: stop
      points: [S, Stop]              # the slider strikes the stop moving along +x
      normal: [-1, 0, 0]             # from the stop towards the slider
      restitution: 0.5
