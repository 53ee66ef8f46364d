# What flight hardware adds (docs/attitude.md, "Flight hardware"): the anti-windup PI of
# pi_anti_windup.yaml run as a digital controller at 10 Hz with zero-order hold, reading a star
# tracker with 5 arcsec (1 sigma per axis) of noise, through 1 N m reaction wheels.
# Run:  kanedyn attitude examples/attitude/pi_flight.yaml               (one case + sampled analysis)
#       kanedyn attitude examples/attitude/pi_flight.yaml --monte-carlo 500
kanedyn: 1
name: Anti-windup PI at 10 Hz with a 5 arcsec star tracker and 1 N m wheels
attitude:
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]
  initial: {axis: [1, 1, 1], angle: 2.0, rates: [0.05, -0.05, 0.02]}
  disturbance: {constant: [0.005, -0.003, 0.004]}
  saturation: 1
  duration: 6000
  step: 0.1
  sampling: {rate: 10, noise_arcsec: 5, seed: 1}
  settling: {angle_deg: 0.5, rate: 1e-4}
  controllers:
    - {name: vfpi, type: velocity-free-pi, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1}
    - {name: vfpi-aw, type: velocity-free-pi-bounded, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1, xi_max: 2}
  monte_carlo: {principal_moments: [10, 46.7775], rates: 0.05, disturbance: 0.005}
