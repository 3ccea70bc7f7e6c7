# A two-link arm in the vertical plane (SPEC §1, kind planar): the textbook 2R elastic-joint
# arm, shoulder and elbow, with uniform links (centre of mass at mid-length, inertia m l²/12 by
# default) and stiff harmonic drives. No dissipation: the free robot conserves energy.
name: planar-2r
kind: planar
gravity: 9.81
links:
  - {length: 0.6, mass: 5.0}     # upper arm
  - {length: 0.5, mass: 3.0}     # forearm
joints:
  stiffness: [8000, 5000]        # K, Nm/rad
  rotor_inertia: [0.5, 0.3]      # B, kg m^2, reflected to the link side
