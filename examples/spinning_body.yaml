kanedyn: 1
name: Torque-free rigid body, quaternion coordinates
description: >
  Euler parameters e0..e3 (scalar first) with the body-frame angular velocity w1..w3 as speeds,
  q' = 1/2 q (x) (0, w). Energy and the inertial angular momentum are conserved.
parameters: {m: 1.0, I1: 1.0, I2: 2.0, I3: 3.0}
coordinates: [e0, e1, e2, e3]
speeds: [w1, w2, w3]
kinematics:
  e0': -(e1*w1 + e2*w2 + e3*w3)/2
  e1': (e0*w1 + e2*w3 - e3*w2)/2
  e2': (e0*w2 + e3*w1 - e1*w3)/2
  e3': (e0*w3 + e1*w2 - e2*w1)/2
frames:
  N: inertial
  B: {parent: N, rotation: {quaternion: [e0, e1, e2, e3]}}
points:
  O: {fixed_in: N}
bodies:
  body: {frame: B, mass_center: O, mass: m, inertia: [I1, I2, I3, 0, 0, 0]}
state:
  coordinates: {e0: 1, e1: 0, e2: 0, e3: 0}
  speeds: {w1: 0.3, w2: 1.0, w3: 0.4}
simulate:
  duration: 20
  output: 0.01
  integrator: {method: bdf, rtol: 1e-11, atol: 1e-12}
