# A 7-joint lightweight arm: KUKA LBR iiwa 7 kinematics and link inertials from the URDF beside
# this file (see its notice), with elastic drives added here, one entry per joint in chain order.
#
# The drive data are modelling assumptions, not manufacturer data. Stiffness: strain-wave (harmonic)
# gears with joint torque sensors, as in this class of arm, are of the order of 10^4 Nm/rad at the
# shoulder and lower at the smaller wrist joints; graded here from 15000 down to 5000 Nm/rad.
# Rotor inertia (link side) B_i = n_i^2 J_m,i: frameless motors of J_m ~ 1e-4 kg m^2 behind
# reductions n ~ 100-160 give 1-2.5 kg m^2; smaller wrist motors give less.
name: iiwa7
kind: urdf
urdf: lbr_iiwa7.urdf
gravity: 9.81
joints:
  stiffness: [15000, 15000, 10000, 10000, 7500, 5000, 5000]   # K, Nm/rad
  rotor_inertia: [2.0, 2.0, 1.5, 1.5, 1.0, 0.5, 0.5]          # B, kg m^2 (link side)
  # limits: the URDF's joint limits are the α domain (SPEC §1)
  # torque_limit, speed_limit: from the URDF's <limit effort velocity>, the published KUKA values
  # (see its notice); no spring_torque_limit is published for the gears, so none is set here.
