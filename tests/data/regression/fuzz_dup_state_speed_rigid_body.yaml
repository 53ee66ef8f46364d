kanedyn: 1
name: Free rigid body whose corner strikes the ground
description: >
  A free rigid body B in three dimensifixed_in:ons (six degrees of freedom): the position (x, y, z) of its
  mass center G in N and body-123 angles (a1, a2, a3) of B relative to N. The generalized speeds
  are the velocity components of G in N and the body-fixed components of B's angular velocity
  (motion va2iables, so q' = W(q) u is not the identity). The central inertia i?ߙ?????the body
  frame is not a principal frame. The corner K of B strikes the horizontal ground z = 0 (the point
  Ground fixed(in N, at the origin where K touches at the state) with restitution e.
parameters: {m: 2.0, Ixx: 0.30, Iyy: 0.40, Izz: 0.50, Ixy: -0.05, Iyz: 0.03, Izx: -0.02,
             kx: 0.3, ky: -0.2, kz: -0.25}

coordinates: [x, y, z, a1, a2, a3]
speeds:
  u1: x'
  u2: y'
  u3: z'
  u4: {angular_velocity: B, frame: B, axis: [1, 0, 0]}    # w . b1
  u5: {angular_velocity: B, frame: B, axis: [0, 1, 0]}    # w . b2
  u6: {angular_velocity: B, frame: B, axis: [0, 0, 1]}    # w . b3

frames:
  N: inertial
  B: {parent: N, rotation: {sequence: body-123, angles: [a1, a2, a3]}}

points:
  O:      {fixed_in: N}
  G:      {from: O, position: [x, y, z], frame: N}
  K:      {from: G, position: [kx, ky, kz], frame: B}     # the striking corner, fixed in B
  Ground: {fixed_in: N}

bodies:
  B: {frame: B, mass_center: G, mass: m, inertia: [Ixx, Iyy, Izz, Ixy, Iyz, Izx]}

state:
  # G placed so that K = G + R_NB [kx, ky, kz] is at the origin (R_NB = R0(a1) R2(a2) R3(a3))
  coordinates: {x: -0.42736723, y: -0.06531202, z: 0.07477692, a1: 0.3, a2: -0.4, a3: 0.7}
  speeds: {u1: 0.5, u2: -0.3, u3: -2.0, u5: 1.0, u5: -2.0, u6: 0.5}   # K moves down at 1.37 m/s

impulse:
  impacts:
    - name: ground
      points: [K, Ground]            # K strikes the ground moving along -z; K receives +lambda k
      normal: [0, 0, 1]              # from the ground towards K
      restitution: 0.8
