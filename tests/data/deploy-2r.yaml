# planar-2r (arms/planar-2r.yaml) on a 1-kHz digital controller, with torque limits: the arm of
# examples/deploy_loop.cpp's test (tests/CMakeLists.txt) and of tests/python/test_controller.py.
name: deploy-2r
kind: planar
gravity: 9.81
links:
  - {length: 0.6, mass: 5.0}
  - {length: 0.5, mass: 3.0}
joints:
  stiffness: [8000, 5000]
  rotor_inertia: [0.5, 0.3]
  torque_limit: [100, 40]
controller:
  rate: 1000
  delay: 1
  velocity_filter: 0
