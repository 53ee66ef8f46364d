# The comparison of docs/attitude.md: velocity-free PD (controller 3) against the
# differentiator-free PI (controller 4, Subbarao & Akella 2004) under a constant disturbance.
# Neither law reads the angular velocity. Run:  kanedyn attitude examples/attitude/pd_vs_pi.yaml --plot pd_vs_pi.svg
kanedyn: 1
name: PD vs PI under a constant disturbance
attitude:
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]      # kg m^2, body frame
  initial: {axis: [1, 1, 1], angle: 2.0, rates: [0.05, -0.05, 0.02]}   # rad, rad/s
  disturbance: {constant: [0.005, -0.003, 0.004]}                 # N m, body frame
  duration: 300                                                   # s
  step: 0.01                                                      # s, fixed-step RK4
  controllers:
    - {name: vfpd, type: velocity-free-pd, kp: 1, kd: 10, a: 1, b: 1}
    - {name: vfpi, type: velocity-free-pi, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1}
