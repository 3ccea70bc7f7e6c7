# Two links, centres of mass off the middle: the closed form of ∂g/∂q is in test_alpha.py.
name: two-link
kind: planar
gravity: 9.81
links:
  - {length: 1.2, mass: 4.0, com: [0.3, 0.0]}
  - {length: 0.7, mass: 2.5, com: [0.5, 0.0]}
joints:
  stiffness: [8000, 6000]
  rotor_inertia: [1, 1]
