kanedyn: 1
name: Benchmark bicycle (Meijaard et al. 2007)
description: >
  The benchmark bicycle of Meijaard, Papadopoulos, Ruina and Schwab, "Linearized dynamics equations
  for the balance and steer of a bicycle: a benchmark and review", Proc. R. Soc. A 463:1955-1982
  (2007), Table 1: rear wheel R, rear frame with rider B, front frame (handlebar and fork) H,
  front wheel F; knife-edge wheels rolling without slip on flat level ground. Axes as in the paper: x forward, y to the
  right, z down; the rear contact is at (x, y, 0). Coordinates: heading psi, lean phi (to the
  right positive), rear-frame pitch theta (fixed by the front wheel's ground contact: solved),
  steer delta (to the right positive, about the steer axis, tilted lam from the vertical), wheel
  rotations thR, thF. The forward speed is v = -rR thR'. Linearized about upright straight running,
  the lean-steer equations are M q'' + v C1 q' + (g K0 + v^2 K2) q = [Tphi, Tdelta] (Eq. 5.3).
parameters:
  w: 1.02                      # wheelbase
  c: 0.08                      # trail
  lam: 0.3141592653589793      # steer axis tilt from the vertical, pi/10
  g: 9.81
  rR: 0.3
  mR: 2.0
  IRxx: 0.0603
  IRyy: 0.12
  xB: 0.3
  zB: -0.9
  mB: 85.0
  IBxx: 9.2
  IByy: 11.0
  IBzz: 2.8
  IBxz: 2.4
  xH: 0.9
  zH: -0.7
  mH: 4.0
  IHxx: 0.05892
  IHyy: 0.06
  IHzz: 0.00708
  IHxz: -0.00756
  rF: 0.35
  mF: 3.0
  IFxx: 0.1405
  IFyy: 0.28
  Tphi: 0.0                    # lean torque on the rear frame (input)
  Tdelta: 0.0                  # steer torque, front frame against rear frame (input)

coordinates: [x, y, psi, phi, theta, delta, thR, thF]
speeds:
  ux: x'
  uy: y'
  upsi: psi'
  uphi: phi'
  utheta: theta'
  udelta: delta'
  v: -rR*thR'                  # forward speed
  uF: thF'

frames:
  N: inertial
  Y: {parent: N, rotation: {axis: [0, 0, 1], angle: psi}}      # heading
  L: {parent: Y, rotation: {axis: [1, 0, 0], angle: phi}}      # lean
  B: {parent: L, rotation: {axis: [0, 1, 0], angle: theta}}    # rear frame (pitch)
  R: {parent: B, rotation: {axis: [0, 1, 0], angle: thR}}      # rear wheel
  S: {parent: B, rotation: {axis: [0, 1, 0], angle: lam}}      # z along the steer axis (downwards)
  Hs: {parent: S, rotation: {axis: [0, 0, 1], angle: delta}}   # steered
  H: {parent: Hs, rotation: {axis: [0, 1, 0], angle: -lam}}    # front frame; equals B at delta = 0
  F: {parent: H, rotation: {axis: [0, 1, 0], angle: thF}}      # front wheel

points:
  O: {fixed_in: N}
  CR: {from: O, position: [x, y, 0], frame: N}                 # rear contact
  GR: {from: CR, position: [0, 0, -rR], frame: L}              # rear wheel centre
  GB: {from: GR, position: [xB, 0, zB + rR], frame: B}
  S0: {from: GR, position: [w + c, 0, rR], frame: B}           # steer axis at the ground (reference)
  GH: {from: S0, position: [xH - w - c, 0, zH], frame: H}
  GF: {from: S0, position: [-c, 0, -rF], frame: H}             # front wheel centre
  CF:                                                          # front contact: the wheel's lowest point
    disc_contact: {center: GF, axis: [0, 1, 0], frame: F, radius: rF, normal: [0, 0, -1]}

bodies:
  rear_wheel: {frame: R, mass_center: GR, mass: mR, inertia: [IRxx, IRyy, IRxx, 0, 0, 0]}
  rear_frame: {frame: B, mass_center: GB, mass: mB, inertia: [[IBxx, 0, IBxz], [0, IByy, 0], [IBxz, 0, IBzz]]}
  front_frame: {frame: H, mass_center: GH, mass: mH, inertia: [[IHxx, 0, IHxz], [0, IHyy, 0], [IHxz, 0, IHzz]]}
  front_wheel: {frame: F, mass_center: GF, mass: mF, inertia: [IFxx, IFyy, IFxx, 0, 0, 0]}

constraints:
  holonomic:
    - {name: front_ground, position_zero: {point: CF, along: [0, 0, 1]}}
  nonholonomic:                # no slip: the wheels' material points at the contacts stand still
    - {name: rear, velocity_zero: {point: CR, body: rear_wheel, along: [[1, 0, 0], [0, 1, 0]]}}
    - {name: front, velocity_zero: {point: CF, body: front_wheel, along: [[1, 0, 0], [0, 1, 0]]}}
  dependent: [utheta, ux, uy, upsi, uF]

loads:
  gravity: [0, 0, g]
  torques:
    - {body: rear_frame, torque: [Tphi, 0, 0], frame: Y}
    - {body: front_frame, torque: [0, 0, Tdelta], frame: S}
    - {body: rear_frame, torque: [0, 0, -Tdelta], frame: S}

state:                         # upright, straight ahead at 5 m/s
  coordinates: {x: 0, y: 0, psi: 0, phi: 0, theta: 0, delta: 0, thR: 0, thF: 0}
  solve: [theta]
  speeds: {v: 5}

linearize:
  inputs: [Tphi, Tdelta]
