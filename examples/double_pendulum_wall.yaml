kanedyn: 1
name: Double pendulum whose lower bob strikes a wall
description: >
  Two point masses on massless rods, hinged at the fixed point O, in the vertical x-y plane
  (gravity along -y plays no part in an impulse). q1 is the angle of the upper rod from the
  downward vertical, q2 the angle of the lower rod relative to the upper one (relative joint
  angles, as in a Kane's-method text). The lower bob P2, swinging towards +x, strikes a vertical
  wall at the point W fixed in N (placed where P2 is at the state) with restitution e.
parameters: {L1: 1.0, L2: 0.8, m1: 1.5, m2: 1.0,
             xw: 0.92218173, yw: -1.45262446}

coordinates: [q1, q2]
speeds:
  u1: q1'                            # angular speed of the upper rod
  u2: q2'                            # rate of the elbow angle (relative)

frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}   # upper rod; the rod lies along -a2
  B: {parent: A, rotation: {axis: [0, 0, 1], angle: q2}}   # lower rod, relative angle q2

points:
  O:  {fixed_in: N}
  P1: {from: O,  position: [0, -L1, 0], frame: A}         # upper bob: L1 down the rod
  P2: {from: P1, position: [0, -L2, 0], frame: B}         # lower bob
  W:  {from: O,  position: [xw, yw, 0], frame: N}         # constant components: fixed in N

particles:
  P1: {mass: m1}
  P2: {mass: m2}

state:
  coordinates: {q1: 0.3, q2: 0.6}    # P2 = (L1 sin q1 + L2 sin(q1+q2), -L1 cos q1 - L2 cos(q1+q2)) = (xw, yw)
  speeds: {u1: 1.2, u2: 0.9}         # P2 moves towards the wall (+x)

impulse:
  impacts:
    - name: wall
      points: [P2, W]                # P2 strikes the wall point W moving along +x
      normal: [-1, 0, 0]             # from the wall towards P2: P2 receives +lambda n
      restitution: 0.7
