# Monte Carlo companion of pd_vs_pi.yaml: the same laws on random bodies whose largest principal
# moment ranges across the PI's inertia bound J_max = 51.975 kg m^2, with attitudes uniform on
# SO(3). Run:  kanedyn attitude examples/attitude/pi_inertia_range.yaml --monte-carlo 200 --plot mc.png
kanedyn: 1
name: PD vs PI over an inertia range crossing J_max
attitude:
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]
  initial: {axis: [1, 1, 1], angle: 2.0, rates: [0.05, -0.05, 0.02]}
  disturbance: {constant: [0.005, -0.003, 0.004]}
  duration: 1200
  step: 0.05
  controllers:
    - {name: vfpd, type: velocity-free-pd, kp: 1, kd: 10, a: 1, b: 1}
    - {name: vfpi, type: velocity-free-pi, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1}
  monte_carlo: {principal_moments: [10, 70], rates: 0.05, disturbance: 0.005}
