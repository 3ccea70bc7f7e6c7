# The seed arm (SPEC §1) with joint limits that exclude "straight up" and pull joints 1 and 2
# against each other (the best φ_2 needs q_1 high, the best φ_1 needs it low).
name: seed-3r-limits
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: 7.5}
  - {length: 1.0, mass: 5.0}
joints:
  stiffness: [14210, 29800, 13500]
  rotor_inertia: [1, 1, 1]
  limits: [[1.8, 2.6], [-2.4, -1.6], [-1.5, 1.5]]
