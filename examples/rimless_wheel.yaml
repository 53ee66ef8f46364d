kanedyn: 1
name: Rimless wheel rolling down a slope
description: >
  A wheel of 8 massless spokes of length l (half-angle a = pi/8 between neighbours) with its
  mass m and inertia I at the hub, on a slope of angle gam. N's x axis points down the slope, y
  along its normal. A stance foot is pinned (normal: holonomic, tangential: nonholonomic); when
  the next foot strikes, the old pin is released and the new one activated, with the impulse of
  its sudden activation. The post-strike angular speed converges to the closed-form limit cycle
  w+ = eta w-, w-^2 = 4 m g l sin(a) sin(gam) / ((m l^2 + I)(1 - eta^2)),
  eta = (m l^2 cos(2a) + I)/(m l^2 + I).
parameters: {l: 1.0, m: 1.0, I: 0.1, g: 9.81, gam: 0.1, a: 0.39269908169872414}
coordinates: [x, y, th]
speeds: {ux: x', uy: y', w: th'}
frames:
  N: inertial
  W: {parent: N, rotation: {axis: [0, 0, 1], angle: th}}
points:
  O: {fixed_in: N}
  H: {from: O, position: [x, y, 0], frame: N}
  F0: {from: H, position: ["l*sin(0*a)", "-l*cos(0*a)", 0], frame: W}
  F1: {from: H, position: ["l*sin(2*a)", "-l*cos(2*a)", 0], frame: W}
  F2: {from: H, position: ["l*sin(4*a)", "-l*cos(4*a)", 0], frame: W}
  F3: {from: H, position: ["l*sin(6*a)", "-l*cos(6*a)", 0], frame: W}
  F4: {from: H, position: ["l*sin(8*a)", "-l*cos(8*a)", 0], frame: W}
  F5: {from: H, position: ["l*sin(10*a)", "-l*cos(10*a)", 0], frame: W}
  F6: {from: H, position: ["l*sin(12*a)", "-l*cos(12*a)", 0], frame: W}
  F7: {from: H, position: ["l*sin(14*a)", "-l*cos(14*a)", 0], frame: W}
bodies:
  wheel: {frame: W, mass_center: H, mass: m, inertia: [I/2, I/2, I, 0, 0, 0]}
loads:
  gravity: ["g*sin(gam)", "-g*cos(gam)", 0]
state:
  coordinates: {x: -0.3360304461823761, y: 0.9418511237124864, th: 0.34269908169872415}   # foot F0 at the origin
  speeds: {w: -1.5}                  # ux, uy follow from the pin of F0
simulate:
  duration: 30
  output: 0.01
  integrator: {method: bdf, rtol: 1e-10, atol: 1e-12}
  active: [pin0n, pin0t]             # F0 is the stance foot at the start
  events:
    - name: strike0
      when: y - l*cos(th + 0*a)
      direction: falling
      deactivate: [pin7n, pin7t]
      activate:
        holonomic: [{name: pin0n, expr: "y - l*cos(th + 0*a)"}]
        nonholonomic: [{name: pin0t, expr: "ux + l*cos(th + 0*a)*w"}]
        dependent: [ux, uy]
    - name: strike1
      when: y - l*cos(th + 2*a)
      direction: falling
      deactivate: [pin0n, pin0t]
      activate:
        holonomic: [{name: pin1n, expr: "y - l*cos(th + 2*a)"}]
        nonholonomic: [{name: pin1t, expr: "ux + l*cos(th + 2*a)*w"}]
        dependent: [ux, uy]
    - name: strike2
      when: y - l*cos(th + 4*a)
      direction: falling
      deactivate: [pin1n, pin1t]
      activate:
        holonomic: [{name: pin2n, expr: "y - l*cos(th + 4*a)"}]
        nonholonomic: [{name: pin2t, expr: "ux + l*cos(th + 4*a)*w"}]
        dependent: [ux, uy]
    - name: strike3
      when: y - l*cos(th + 6*a)
      direction: falling
      deactivate: [pin2n, pin2t]
      activate:
        holonomic: [{name: pin3n, expr: "y - l*cos(th + 6*a)"}]
        nonholonomic: [{name: pin3t, expr: "ux + l*cos(th + 6*a)*w"}]
        dependent: [ux, uy]
    - name: strike4
      when: y - l*cos(th + 8*a)
      direction: falling
      deactivate: [pin3n, pin3t]
      activate:
        holonomic: [{name: pin4n, expr: "y - l*cos(th + 8*a)"}]
        nonholonomic: [{name: pin4t, expr: "ux + l*cos(th + 8*a)*w"}]
        dependent: [ux, uy]
    - name: strike5
      when: y - l*cos(th + 10*a)
      direction: falling
      deactivate: [pin4n, pin4t]
      activate:
        holonomic: [{name: pin5n, expr: "y - l*cos(th + 10*a)"}]
        nonholonomic: [{name: pin5t, expr: "ux + l*cos(th + 10*a)*w"}]
        dependent: [ux, uy]
    - name: strike6
      when: y - l*cos(th + 12*a)
      direction: falling
      deactivate: [pin5n, pin5t]
      activate:
        holonomic: [{name: pin6n, expr: "y - l*cos(th + 12*a)"}]
        nonholonomic: [{name: pin6t, expr: "ux + l*cos(th + 12*a)*w"}]
        dependent: [ux, uy]
    - name: strike7
      when: y - l*cos(th + 14*a)
      direction: falling
      deactivate: [pin6n, pin6t]
      activate:
        holonomic: [{name: pin7n, expr: "y - l*cos(th + 14*a)"}]
        nonholonomic: [{name: pin7t, expr: "ux + l*cos(th + 14*a)*w"}]
        dependent: [ux, uy]
