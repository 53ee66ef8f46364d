kanedyn: 1
name: Chaplygin sled whose knife edge engages
description: >
  A sled (rigid body B) slides freely on the horizontal x-y plane of N: mass center G at (x, y),
  heading theta. The generalized speeds are motion variables: u1, u2 the components of G's
  velocity along the body axes b1, b2, and u3 = theta'. At the state a knife edge at K, a distance
  a ahead of G along b1, bites: K can no longer move sideways, v_K . b2 = u2 + a u3 = 0 (the
  nonholonomic constraint of the Chaplygin sled). The edge exerts an impulse along b2 at K.
parameters: {m: 5.0, Izz: 0.8, a: 0.4}

coordinates: [x, y, theta]
speeds:
  u1: {velocity: G, frame: B, axis: [1, 0, 0]}             # forward speed along b1
  u2: {velocity: G, frame: B, axis: [0, 1, 0]}             # sideways speed along b2
  u3: theta'

frames:
  N: inertial
  B: {parent: N, rotation: {axis: [0, 0, 1], angle: theta}}

points:
  O: {fixed_in: N}
  G: {from: O, position: [x, y, 0], frame: N}
  K: {from: G, position: [a, 0, 0], frame: B}              # the knife edge, along b1

bodies:
  # Only Izz matters in plane motion; Ixx, Iyy those of a flat plate (Ixx + Iyy = Izz).
  sled: {frame: B, mass_center: G, mass: m, inertia: [0.3, 0.5, Izz, 0, 0, 0]}

state:
  coordinates: {x: 0.2, y: -0.1, theta: 0.7}
  speeds: {u1: 1.5, u2: 0.8, u3: -0.6}

impulse:
  activate:
    nonholonomic:
      - {name: knife, expr: "u2 + a*u3"}
    dependent: [u2]
