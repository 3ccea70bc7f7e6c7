# Gains for tests/data/deploy-2r.yaml (K_P/β = 800, 500 against K = 8000, 5000; K_D near the
# rotors' critical damping 2√(K_P' B)): `ejtune simulate tests/data/deploy-2r.yaml --gains THIS
# --q0 0,0 --qd 0.5,-0.3` converges by t = 2.75 s, peak torques 84 and 16 Nm (within the limits).
kp: [400, 250]
kd: [40, 25]
beta: 0.5
trigger: either
period: 1.0
threshold: 0.001
min_dwell: 0.5
ramp: 0.5
