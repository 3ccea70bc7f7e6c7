# The iiwa 7 of iiwa7.yaml (same URDF, stiffness and rotor inertia) as a robot runs it: a 1-kHz
# joint-torque loop with the torque applied one sample after the measurement (FRI-class
# interfaces), the motor velocity differenced from the encoder, 1e-5 rad encoder noise and
# 1e-6 rad resolution (SPEC §2 "A digital controller", docs/digital_controller.md).
#
# Spring damping (a modelling assumption, like the stiffness): 1 Nm s/rad on each gear, a damping
# ratio of about 0.002 on the shoulder joints' elastic modes and 0.05-0.1 on the wrist's. Gears
# always dissipate, and it matters here: with none (iiwa7.yaml) the light wrist's elastic mode
# (~373 Hz, near the 500-Hz Nyquist frequency) is damped only through the motor, and no motor-side
# PD keeps it stable through the sample-and-hold lag (ejtune check: ρ_sampled > 1 for every gain
# set tried, lowest stable rate about 3 kHz; with 0.1 Nm s/rad, stable at 1 kHz).
name: iiwa7-fri
kind: urdf
urdf: lbr_iiwa7.urdf
gravity: 9.81
joints:
  stiffness: [15000, 15000, 10000, 10000, 7500, 5000, 5000]   # K, Nm/rad
  rotor_inertia: [2.0, 2.0, 1.5, 1.5, 1.0, 0.5, 0.5]          # B, kg m^2 (link side)
  damping: [1, 1, 1, 1, 1, 1, 1]                              # D, Nm s/rad on each spring
  # torque_limit, speed_limit: from the URDF's <limit effort velocity>, the published KUKA values
controller:
  rate: 1000            # Hz
  delay: 1              # samples
  velocity_filter: 0    # the plain backward difference
  position_noise: 1.0e-5
  quantization: 1.0e-6
