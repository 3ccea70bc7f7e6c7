# The seed report's arm (SPEC §1, arms/seed-3r.yaml) described by a URDF instead of links:
# the same robot, so α, g, M and every simulation must agree with the planar model.
name: seed-3r-urdf
kind: urdf
urdf: seed-3r.urdf
gravity: 9.81
joints:
  stiffness: [14210, 29800, 13500]   # K, Nm/rad ("high" in SPEC §7)
  rotor_inertia: [1, 1, 1]           # B, kg m^2, link side
