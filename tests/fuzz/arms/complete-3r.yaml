# Test arm: the seed arm with small reduction ratios, so that the complete model's rotor
# coupling S = B/n (SPEC §1) is a large effect (reference cross-check, case 5).
name: complete-3r
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: 7.5}
  - {length: 1.0, mass: 5.0}
joints:
  stiffness: [14210, 29800, 13500]
  rotor_inertia: [1, 1, 1]
  reduction: [3, 4, 5]
