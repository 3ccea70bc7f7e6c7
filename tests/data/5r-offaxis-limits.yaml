# A 5R arm, centres of mass off the link axes, joint limits that exclude the torus maximum.
name: 5r-offaxis-limits
kind: planar
gravity: 9.81
links:
  - {length: 0.8, mass: 10.0, com: [0.35, -0.08]}
  - {length: 0.7, mass: 7.0, com: [0.3, 0.1]}
  - {length: 0.6, mass: 5.0, com: [0.25, -0.12]}
  - {length: 0.4, mass: 3.0, com: [0.2, 0.05]}
  - {length: 0.2, mass: 1.0, com: [0.1, 0.04]}
joints:
  stiffness: [20000, 15000, 10000, 5000, 2000]
  rotor_inertia: [1, 1, 0.5, 0.3, 0.1]
  limits: [[-0.3, 1.2], [-1.0, 0.4], [-2.2, 2.2], [0.2, 1.9], [-2.5, -0.5]]
