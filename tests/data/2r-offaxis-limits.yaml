# 2r-offaxis.yaml with joint limits that exclude the configuration of the torus maximum.
name: 2r-offaxis-limits
kind: planar
gravity: 9.81
links:
  - {length: 0.8, mass: 6.0, com: [0.3, 0.12]}
  - {length: 0.6, mass: 3.0, com: [0.35, -0.2]}
joints:
  stiffness: [3000, 2000]
  rotor_inertia: [0.5, 0.5]
  rotor_mass: [0.0, 1.5]
  limits: [[1.8, 2.8], [-2.5, -2.0]]
