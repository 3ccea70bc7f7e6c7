# The seed report's arm (SPEC §1): 3 uniform links of 1 m in the vertical plane, high stiffness.
name: seed-3r
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: 7.5}
  - {length: 1.0, mass: 5.0}
joints:
  stiffness: [14210, 29800, 13500]   # K, Nm/rad ("high" in SPEC §7)
  rotor_inertia: [1, 1, 1]           # B, kg m^2, link side
