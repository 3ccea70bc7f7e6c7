name: bad-mass
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: -7.5}
joints:
  stiffness: [14210, 29800]
  rotor_inertia: [1, 1]
