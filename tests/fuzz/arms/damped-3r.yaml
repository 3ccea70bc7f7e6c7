# Test arm: the seed arm with spring damping D and viscous friction on both sides of the
# springs (reference cross-check, case 4).
name: damped-3r
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: 7.5}
  - {length: 1.0, mass: 5.0}
joints:
  stiffness: [14210, 29800, 13500]
  rotor_inertia: [1, 1, 1]
  damping: [30, 20, 10]
  link_friction: [8, 5, 3]
  motor_friction: [4, 3, 2]
