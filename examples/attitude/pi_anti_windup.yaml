# The anti-windup PI (law 5, docs/attitude.md) against the plain velocity-free PI (law 4) on random
# bodies whose largest principal moment reaches 0.9 J_max (J_max = 51.975 kg m^2 for both: the
# same gains, the same linearization), attitudes uniform on SO(3) (eta of both signs), rates up to
# 0.05 rad/s and constant disturbances up to 5 mN m per axis.
# Run:  kanedyn attitude examples/attitude/pi_anti_windup.yaml --monte-carlo 500
# xi_max = 2: ki xi_max = 0.1 < kp - |d|max = 1 - 0.0087, and the exact-PI region |xi| <= xi_max / 2
# holds the equilibrium xi* = d / ki (|xi*| <= 0.17).
kanedyn: 1
name: Anti-windup PI against the plain PI up to 0.9 J_max
attitude:
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]
  initial: {axis: [1, 1, 1], angle: 2.0, rates: [0.05, -0.05, 0.02]}
  disturbance: {constant: [0.005, -0.003, 0.004]}
  duration: 6000
  step: 0.1
  controllers:
    - {name: vfpi, type: velocity-free-pi, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1}
    - {name: vfpi-aw, type: velocity-free-pi-bounded, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1, xi_max: 2}
  monte_carlo: {principal_moments: [10, 46.7775], rates: 0.05, disturbance: 0.005}
