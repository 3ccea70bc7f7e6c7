# A single link: g(q) = m g0 l_c cos q, so α = sup |∂g/∂q| = m g0 l_c (tests/python/test_alpha.py).
name: one-link
kind: planar
gravity: 9.81
links:
  - {length: 0.8, mass: 3.0}            # l_c = 0.4 (default: mid-link)
joints:
  stiffness: [5000]
  rotor_inertia: [0.5]
