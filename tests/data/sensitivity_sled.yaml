kanedyn: 1
name: Sled kicked sideways while its knife edge engages
description: >
  A sled (rigid body B) on the horizontal plane, speeds the coordinate rates. At the state an
  impulse in N strikes the sled at H and, at the same instant, the knife edge at K (a distance a
  ahead of G along b1) bites: v_K . b2 = -sin(theta) x' + cos(theta) y' + a theta' = 0. Used by the sensitivity
  tests: an activated nonholonomic constraint and an applied impulse, both depending on q and on
  parameters.
parameters: {m: 5.0, Izz: 0.8, a: 0.4, b: 0.3, Px: 0.5, Py: -1.2}

coordinates: [x, y, theta]
speeds: {u1: x', u2: y', u3: theta'}

frames:
  N: inertial
  B: {parent: N, rotation: {axis: [0, 0, 1], angle: theta}}

points:
  O: {fixed_in: N}
  G: {from: O, position: [x, y, 0], frame: N}
  K: {from: G, position: [a, 0, 0], frame: B}
  H: {from: G, position: [-b, 0.1, 0], frame: B}

bodies:
  sled: {frame: B, mass_center: G, mass: m, inertia: [0.3, 0.6, Izz, 0, 0, 0]}

state:
  coordinates: {x: 0.2, y: -0.1, theta: 0.7}
  speeds: {u1: 1.5, u2: 0.8, u3: -0.6}

impulse:
  applied:
    - {point: H, impulse: [Px, Py*a, 0]}
  activate:
    nonholonomic:
      - {name: knife, expr: "-sin(theta)*u1 + cos(theta)*u2 + a*u3"}
    dependent: [u2]
