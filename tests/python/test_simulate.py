"""ejtune.simulate: numpy series, the seed's converged run and the independent reference."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import SOURCE

HIGH = dict(kp=[600, 500, 400], kd=200, beta=0.47, q0=[-math.pi / 2, 0, 0], qd=[math.pi / 4, 0, math.pi / 2],
            period=3.0, duration=12.0)


@pytest.fixture(scope="module")
def high_run(ejtune, seed_arm):
    return ejtune.simulate(seed_arm, **HIGH)


def test_series_are_numpy_with_the_right_shapes(high_run):
    t, q, theta = high_run.t, high_run.q, high_run.theta
    assert isinstance(t, np.ndarray) and isinstance(q, np.ndarray) and isinstance(theta, np.ndarray)
    m = len(t)
    assert m > 10 and t.shape == (m,) and q.shape == (m, 3) and theta.shape == (m, 3)
    assert np.all(np.diff(t) >= 0) and t[0] == 0.0 and abs(t[-1] - 12.0) < 1e-9
    # the start at rest: q(0) = q0 and θ0 = q0 + K⁻¹ g(q0) (SPEC §2)
    assert np.allclose(q[0], HIGH["q0"], atol=1e-12)


def test_converged_seed_run_ends_at_qd(ejtune, seed_arm):
    # SPEC §7 "high": converged in about 4 iterations; "converged" (SPEC §2) needs ‖q − q_d‖∞ ≤ 1e-3
    # held for a settle window of max(2T, 2 s) = 6 s, so a 30-s horizon (12 s ends inside it).
    run = ejtune.simulate(seed_arm, **{**HIGH, "duration": 30.0})
    assert run.converged and not run.diverged
    assert run.convergence_time is not None and run.convergence_time <= 24.0
    qd = np.array(HIGH["qd"])
    assert np.max(np.abs(run.final_q - qd)) <= 1e-3 and np.max(np.abs(run.q[-1] - qd)) <= 1e-3
    # at rest on q_d the springs carry gravity: θ − q = K⁻¹ g(q_d) (SPEC §2), with g(q_d) of the
    # seed arm in closed form: g_k = g0 Σ_{j ≥ k} (m_j l_j/2 + l_j Σ_{i > j} m_i) cos(q_1 + … + q_j)
    m, l, g0 = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0], 9.81
    A = [m[j] * l[j] / 2 + l[j] * sum(m[j + 1:]) for j in range(3)]
    phi = np.cumsum(qd)
    g = np.array([g0 * sum(A[j] * np.cos(phi[j]) for j in range(k, 3)) for k in range(3)])
    K = np.array([14210.0, 29800.0, 13500.0])
    assert np.max(np.abs((run.final_theta - run.final_q) - g / K)) < 1e-4


def test_updates_match_the_independent_reference(high_run, seed_arm):
    # bench/reference/elastic_arm.py: a separate Lagrangian simulator (NumPy/SciPy, DOP853).
    out = subprocess.run([sys.executable, str(SOURCE / "bench" / "reference" / "elastic_arm.py"),
                          str(SOURCE / "arms" / "seed-3r.yaml"), "--kp", "600,500,400", "--kd", "200,200,200",
                          "--beta", "0.47", "--q0=-pi/2,0,0", "--qd=pi/4,0,pi/2", "--period", "3",
                          "--duration", "12"], check=True, capture_output=True, text=True).stdout
    reference = json.loads(out)
    ours = high_run.updates
    assert len(ours) == len(reference["updates"]) == 3  # updates at 3, 6, 9 s
    for u, r in zip(ours, reference["updates"]):
        assert abs(u.time - r["time"]) < 1e-9
        assert abs(u.error - r["error"]) <= 1e-4 * r["error"]
        assert isinstance(u.q, np.ndarray) and u.q.shape == (3,)
        assert np.max(np.abs(u.q - np.array(r["q"]))) < 1e-5
        # error is ‖q_d − q‖₂ just before the update (SPEC §8)
        assert abs(u.error - np.linalg.norm(np.array(HIGH["qd"]) - u.q)) < 1e-12


def test_to_dict_has_the_cli_keys(high_run):
    d = high_run.to_dict()
    for key in ("updates", "final", "converged", "convergence_time", "diverged", "peak_torque"):
        assert key in d
    assert d["converged"] is False  # 12 s ends inside the settle window (see above)
    assert d["final"]["error"] == high_run.final_error
    assert len(d["updates"]) == len(high_run.updates)
    assert d["updates"][0]["error"] == high_run.updates[0].error


def test_pi_expressions_and_broadcasts_are_accepted(ejtune, seed_arm):
    run = ejtune.simulate(seed_arm, kp="600,500,400", kd=200, beta=0.47, q0="-pi/2,0,0", qd="pi/4,0,pi/2",
                          duration=3.5)
    assert len(run.updates) == 1


def test_endless_horizon_is_fast_forwarded(ejtune, seed_arm):
    # Issue 25: at its fixed point (t = 51 s here) the rest of the horizon is not integrated; the
    # result counts its updates and says from where. fast_forward=False integrates every second.
    endless = ejtune.simulate(seed_arm, **{**HIGH, "duration": 1e8})
    truth = ejtune.simulate(seed_arm, **{**HIGH, "duration": 60.0, "fast_forward": False})
    assert endless.converged and endless.convergence_time == truth.convergence_time
    f = endless.to_dict()["fast_forward"]
    assert f["from"] < 60.0 and endless.update_count == 33333333 == len(endless.updates) + f["updates"]
    assert endless.final_time == 1e8 and len(endless.t) < len(truth.t) + 2
    assert "fast_forward" not in truth.to_dict() and truth.update_count == len(truth.updates) == 19


def test_a_stiff_damped_run_goes_to_rosenbrock4_and_an_explicit_one_is_refused(ejtune, seed_arm):
    # K_D = 1e9 on rotors of B = 1 kg m²: a motor mode decaying at K_D/B = 1e9 /s (issue 25), which
    # an explicit stepper would need 12 s × 1e9 /s / 5.0 = 2.4e9 steps for (rkf78's real-axis interval).
    stiff = dict(kp=200, kd=1e9, beta=0.3, q0=[0, 0, 0], qd=[0.3, 0.2, 0.1], duration=12.0)
    run = ejtune.simulate(seed_arm, **stiff)
    assert run.integrator == "rosenbrock4"
    d = run.to_dict()
    assert abs(d["stiff"]["spectral_radius"] / 1e9 - 1) < 1e-3
    assert "motor" in d["stiff"]["cause"] and d["integrator"] == "rosenbrock4"
    with pytest.raises(ejtune.InputError) as caught:
        ejtune.simulate(seed_arm, **stiff, integrator="rkf78")
    assert caught.value.field == "max_steps" and "2.4e+09 steps" in str(caught.value)
    assert ejtune.simulate(seed_arm, **HIGH).integrator == "rkf78"  # the seed itself is not stiff
