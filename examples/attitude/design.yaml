# Gain design for the anti-windup velocity-free PI (law 5, docs/attitude.md "Gain design"):
# bodies whose principal moments lie in [10, 46.8] kg m^2 (46.8 = 0.9 x the J_max of the design),
# constant disturbances up to 5 mN m per axis, a 1 N m reaction wheel, settling to 0.5 deg in
# 1500 s from any attitude.
# Run:  kanedyn attitude design examples/attitude/design.yaml --monte-carlo 500
kanedyn: 1
name: Anti-windup PI for a 10 to 46.8 kg m^2 spacecraft
design:
  principal_moments: [10, 46.8]   # kg m^2, range of the principal moments
  disturbance: 0.005              # N m, bound per axis of a constant disturbance
  torque_limit: 1                 # N m per axis
  settling_time: 1500             # s, wanted settling time to 0.5 deg
  margin: 0.9                     # largest moment = margin x J_max
  rates: 0.05                     # rad/s, bound per axis of the initial rate
