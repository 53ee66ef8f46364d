# Gain design keeping an existing PD part (the example's kp = 1, kd = 10, a = b = 1): only ki and
# xi_max are chosen. For the example's body (largest principal moment 20.7 kg m^2) ki_max = 0.133215
# (docs/attitude.md "Gain design"); with margin 0.9 the design takes ki = ki_max(20.7 / 0.9).
# Run:  kanedyn attitude design examples/attitude/design_pd.yaml --monte-carlo 500
kanedyn: 1
name: Integral action for the example's PD (largest moment 20.7 kg m^2)
design:
  principal_moments: [10, 20.7]
  disturbance: 0.005
  torque_limit: 1
  margin: 0.9
  pd: {kp: 1, kd: 10, a: 1, b: 1}
