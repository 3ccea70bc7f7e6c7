# Test arm: the seed's stiffness with centres of mass off the link axes, explicit inertias and
# rotor masses, no dissipation (reference cross-check, case 3).
name: offaxis-3r
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0, com: [0.45, 0.08], inertia: 0.9}
  - {length: 0.9, mass: 7.5, com: [0.4, -0.06], inertia: 0.5}
  - {length: 0.8, mass: 5.0, com: [0.35, 0.1], inertia: 0.3}
joints:
  stiffness: [14210, 29800, 13500]
  rotor_inertia: [1, 1, 1]
  rotor_mass: [4.0, 3.0, 2.0]
