# A 4R arm with centres of mass off the link axes and rotor masses (alpha benchmark and tests).
name: 4r-offaxis
kind: planar
gravity: 9.81
links:
  - {length: 0.9, mass: 12.0, com: [0.4, 0.1]}
  - {length: 0.7, mass: 8.0, com: [0.3, -0.15]}
  - {length: 0.5, mass: 4.0, com: [0.2, 0.08]}
  - {length: 0.3, mass: 1.5, com: [0.1, -0.05]}
joints:
  stiffness: [20000, 15000, 8000, 3000]
  rotor_inertia: [1, 1, 0.5, 0.2]
  rotor_mass: [0, 2.0, 1.2, 0.6]
