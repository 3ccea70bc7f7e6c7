# 6r.yaml with joint limits that exclude the configuration of the torus maximum.
name: 6r-limits
kind: planar
gravity: 9.81
links:
  - {length: 0.6, mass: 9.0, com: [0.3, 0.05]}
  - {length: 0.6, mass: 7.0, com: [0.25, -0.06]}
  - {length: 0.5, mass: 5.0, com: [0.25, 0.04]}
  - {length: 0.4, mass: 3.5, com: [0.2, -0.03]}
  - {length: 0.3, mass: 2.0, com: [0.15, 0.02]}
  - {length: 0.2, mass: 1.0, com: [0.1, 0.0]}
joints:
  stiffness: [20000, 18000, 12000, 8000, 4000, 2000]
  rotor_inertia: [1, 1, 0.5, 0.5, 0.2, 0.1]
  limits: [[1.8, 2.6], [-2.4, -1.6], [-0.4, 0.6], [-1.0, 1.0], [0.5, 1.5], [-1.0, 1.0]]
