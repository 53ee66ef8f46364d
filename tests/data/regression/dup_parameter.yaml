kanedyn: 1
name: Four-bar linkage struck by a particle (Bajodah, Hodges & Chen 2004)
parameters: {L1: 1.0, L2: 3.0, L3: 2.5, L4: 2.5, m1: 1.0, m2: 1.0, m3: 1.0, x3: 0.98006658, m1: 2.0}

coordinates: [q1, q2, q3, y3]        # y3: height of the striking particle P3
speeds:                              # u_r as functions of coordinate rates
  u1: L1*q1'
  u2: q2'
  u3: q3'
  u4: y3'

frames:
  N: inertial

points:
  O:  {fixed_in: N}
  P1: {from: O, position: [L1*cos(q1), L1*sin(q1), 0], frame: N}
  P2: {from: O, position: [q2, q3, 0], frame: N}
  P3: {from: O, position: [x3, y3, 0], frame: N}   # x3 = L1*cos(0.2): P3 moves along j only

particles:
  P1: {mass: m1}                     # a particle takes the name of its point
  P2: {mass: m2}
  P3: {mass: m3}

constraints:
  holonomic:
    - q2^2 + q3^2 - L3^2
    - L4 + q3 - sqrt(L2^2 - (q2 - L1*cos(q1))^2) - L1*sin(q1)
  dependent: [u2, u3]                # speeds eliminated by the constraints; u1, u4 independent

state:
  coordinates: {q1: 0.2, q2: -1.9, q3: -1.6, y3: 0.19866933}
  solve: [q2, q3]                    # found from the holonomic constraints; values above are guesses
  speeds: {u1: 0, u4: 5}             # dependent speeds follow from the constraints

impulse:
  impacts:
    - name: R
      points: [P1, P3]               # P3 strikes P1 from below
      normal: [0, 1, 0]              # components in N, from P3 towards P1: P1 receives +R j
      restitution: 0.8
