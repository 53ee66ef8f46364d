kanedyn: 1
name: Two-link arm whose elbow locks
description: >
  Two uniform links in a horizontal plane, pinned at the shoulder O and at the elbow A. When the
  elbow angle reaches q2lock a latch locks it (sudden activation of q2 - q2lock = 0); angular
  momentum about the shoulder is conserved through the lock, kinetic energy is not.
parameters: {l1: 1.0, l2: 0.8, m1: 2.0, m2: 1.5, q2lock: 0.5}
coordinates: [q1, q2]
speeds: {u1: q1', u2: q2'}
frames:
  N: inertial
  L1: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}
  L2: {parent: L1, rotation: {axis: [0, 0, 1], angle: q2}}
points:
  O:  {fixed_in: N}
  G1: {from: O, position: [l1/2, 0, 0], frame: L1}
  A:  {from: O, position: [l1, 0, 0], frame: L1}
  G2: {from: A, position: [l2/2, 0, 0], frame: L2}
bodies:
  link1: {frame: L1, mass_center: G1, mass: m1, inertia: [1e-4, m1*l1^2/12, m1*l1^2/12, 0, 0, 0]}
  link2: {frame: L2, mass_center: G2, mass: m2, inertia: [1e-4, m2*l2^2/12, m2*l2^2/12, 0, 0, 0]}
state:
  coordinates: {q1: 0, q2: 0.3}
  speeds: {u1: 1.0, u2: 2.0}
simulate:
  duration: 3
  output: 0.01
  integrator: {method: bdf, rtol: 1e-11, atol: 1e-12}
  events:
    - name: lock
      when: q2 - q2lock
      direction: rising
      activate: {holonomic: [{name: elbow, expr: q2 - q2lock}], dependent: [u2]}
