kanedyn: 1
name: Double pendulum in Cartesian coordinates striking a wall
description: >
  The pendulum of double_pendulum_wall.yaml described with the redundant coordinates x1, y1, x2, y2
  of its bobs (4 coordinates for 2 degrees of freedom) and two holonomic rod-length constraints,
  the nonminimal description of Bajodah, Hodges & Chen. The vertical speeds y1', y2' are taken as
  dependent. After the impact the bobs must move exactly as in the angle description.
parameters: {L1: 1.0, L2: 0.8, m1: 1.5, m2: 1.0,
             xw: 0.92218173, yw: -1.45262446}

coordinates: [x1, y1, x2, y2]        # bob positions in N; speeds u1..u4 = x1', y1', x2', y2'

frames:
  N: inertial

points:
  O:  {fixed_in: N}
  P1: {from: O, position: [x1, y1, 0], frame: N}
  P2: {from: O, position: [x2, y2, 0], frame: N}
  W:  {from: O, position: [xw, yw, 0], frame: N}

particles:
  P1: {mass: m1}
  P2: {mass: m2}

constraints:
  holonomic:
    - {name: rod1, expr: "x1^2 + y1^2 - L1^2"}
    - {name: rod2, expr: "(x2 - x1)^2 + (y2 - y1)^2 - L2^2"}
  dependent: [u2, u4]                # y1', y2' follow from x1', x2' (rods not horizontal)

state:
  # q1 = 0.3, q2 = 0.6 of the angle model: x1 = L1 sin q1, x2 = x1 + L2 sin(q1 + q2)
  coordinates: {x1: 0.29552021, y1: -0.9, x2: 0.92218173, y2: -1.4}
  solve: [y1, y2]                    # guesses below the pivot: the hanging branch
  # u1 = 1.2 and u2 = 0.9 of the angle model: x1' = L1 cos q1 u1, x2' = x1' + L2 cos(q1+q2) (u1+u2)
  speeds: {u1: 1.14640379, u3: 2.19070853}

impulse:
  impacts:
    - name: wall
      points: [P2, W]
      normal: [-1, 0, 0]
      restitution: 0.7
