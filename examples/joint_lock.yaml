kanedyn: 1
name: Double pendulum of two bars whose elbow joint locks
description: >
  Two uniform bars (rigid bodies) in the vertical x-y plane: bar 1 hinged at the fixed point O,
  bar 2 hinged to the end E of bar 1. q1 is the angle of bar 1 from the downward vertical, q2 the
  elbow angle of bar 2 relative to bar 1. At the state the elbow suddenly locks at q2 = qlock
  (a holonomic constraint that activates; its velocity form is u2 = 0). The pair then turns as one
  rigid body about O with the angular momentum about O it had before.
parameters: {L1: 1.0, L2: 0.7, m1: 2.0, m2: 1.2, qlock: 0.5}

coordinates: [q1, q2]
speeds:
  u1: q1'                            # angular speed of bar 1
  u2: q2'                            # elbow rate (relative)

frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}   # bar 1, lying along -a2
  B: {parent: A, rotation: {axis: [0, 0, 1], angle: q2}}   # bar 2, lying along -b2

points:
  O:  {fixed_in: N}
  G1: {from: O, position: [0, -L1/2, 0], frame: A}
  E:  {from: O, position: [0, -L1, 0], frame: A}           # the elbow
  G2: {from: E, position: [0, -L2/2, 0], frame: B}

bodies:
  # Uniform bars along their y axis: m L^2/12 about x and z; a small Iyy (finite thickness).
  bar1: {frame: A, mass_center: G1, mass: m1, inertia: [m1*L1^2/12, 1e-4, m1*L1^2/12, 0, 0, 0]}
  bar2: {frame: B, mass_center: G2, mass: m2, inertia: [m2*L2^2/12, 1e-4, m2*L2^2/12, 0, 0, 0]}

state:
  coordinates: {q1: 0.2, q2: 0.5}    # q2 = qlock: the lock can engage here
  speeds: {u1: 1.0, u2: 3.0}

impulse:
  activate:
    holonomic:
      - {name: lock, expr: "q2 - qlock"}
    dependent: [u2]
