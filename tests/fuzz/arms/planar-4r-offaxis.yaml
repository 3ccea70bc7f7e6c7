# A four-link arm in the vertical plane (SPEC §1, kind planar) that uses every optional field:
# centres of mass off the link axis ([along, across], across to the left of the link), explicit
# link inertias, spring damping D, viscous friction on both sides of the springs, rotor masses
# riding at the joints and the reduction ratios of the complete model. Softer and lighter towards
# the tip, like a real arm's wrist. The off-axis masses make g(q) ≠ 0 straight up or down.
name: planar-4r-offaxis
kind: planar
gravity: 9.81
links:
  - {length: 0.7, mass: 8.0, com: [0.32, 0.05], inertia: 0.35}
  - {length: 0.6, mass: 5.0, com: [0.28, -0.04], inertia: 0.16}
  - {length: 0.4, mass: 2.5, com: [0.22, 0.03], inertia: 0.04}
  - {length: 0.25, mass: 1.0, com: [0.10, -0.02]}       # inertia m l²/12 by default
joints:
  stiffness: [9000, 6000, 2500, 1200]       # K, Nm/rad
  rotor_inertia: [0.9, 0.6, 0.25, 0.1]      # B, kg m^2, link side
  damping: [4.0, 3.0, 1.5, 0.5]             # D, Nm s/rad, across each spring
  link_friction: [1.0, 0.8, 0.4, 0.2]       # F_q, Nm s/rad, viscous, joint bearings
  motor_friction: [2.0, 1.5, 0.8, 0.3]      # F_theta, Nm s/rad, viscous, motor and gear
  reduction: [100, 100, 80, 50]             # n_i (complete model)
  rotor_mass: [3.0, 2.2, 1.2, 0.6]          # kg at joints 1..4 (joint 1's rotor sits on the base)
