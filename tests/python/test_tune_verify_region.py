"""verify, tune and region from Python: the results' attributes against what the theory demands."""
import math

import numpy as np
import pytest

SEED_ALPHA = 339.4365086082182  # the seed arm's α in closed form (test_alpha.py)
HIGH = dict(kp=[600, 500, 400], kd=200, beta=0.47, period=3.0)


def test_verify_the_seed_gains_on_the_seed_scenario(ejtune, seed_arm):
    lines = []
    v = ejtune.verify(seed_arm, **HIGH, progress=lines.append)
    assert v.scenarios == 1 and v.converged == 1  # SPEC §7 "high" converges
    assert len(lines) == 1  # one progress line per scenario, to the callback
    d = v.to_dict()
    assert d["scenarios"] == 1 and d["converged"] == 1 and d["worst_time"] == v.worst_time


def test_strict_tune_imposes_condition_b(ejtune, seed_arm):
    # Strict mode imposes (b) λ_min(K_P) > α with the certified α: here, the closed form's.
    t = ejtune.tune(seed_arm, mode="strict", evaluations=20, time_budget=4, holdout=0, max_horizon=40,
                    no_global=True)
    assert t.feasible, t.reason
    kp = np.asarray(t.gains.kp)
    assert kp.shape == (3,) and kp.min() > SEED_ALPHA
    assert t.alpha >= SEED_ALPHA * (1 - 1e-12)
    d = t.to_dict()
    assert d["mode"] == "strict" and d["gains"]["beta"] == t.gains.beta
    assert d["conditions"]["all_hold"] is True
    assert t.verification is not None and t.verification.scenarios >= 1


def test_region_theory_only(ejtune, seed_arm):
    r = ejtune.region(seed_arm, x="kp_scale:0.5:2", y="beta:0.1:0.9", q0=[-math.pi / 2, 0, 0],
                      qd=[math.pi / 4, 0, math.pi / 2], **HIGH, resolution=9, coarse=5, no_simulation=True,
                      alpha=SEED_ALPHA)
    d = r.to_dict()
    for key in ("theory", "static", "simulated", "overlap"):
        assert key in d
    assert r.domain_area == pytest.approx(1.5 * 0.8)
    assert 0 <= r.theory_area <= r.domain_area
    # (b) needs s · λ_min(K_P) = 400 s > α: no point with s < α/400 = 0.849 is in the theory region
    assert r.theory_area <= (2 - SEED_ALPHA / 400) * 0.8 + 1e-9


def test_robust_tune_uses_the_worst_case_and_reports_its_plants(ejtune, seed_arm):
    # 3 kg at the tip: α of the arm straight up with the payload (closed form, as tests/cli/uncertainty.sh).
    m, l, g0, mp = [10.0, 7.5, 5.0], 1.0, 9.81, 3.0
    A = [m[j] * l / 2 + l * (sum(m[j + 1:]) + mp) for j in range(3)]
    alpha_3kg = max(np.linalg.eigvalsh(np.array([[g0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])))
    t = ejtune.tune(seed_arm, stiffness=[2100, 4500, 1500], payload=(0, 3), stiffness_tolerance=0.15,
                    evaluations=20, time_budget=6, holdout=0, no_global=True, plants=3, tuning_plants=2,
                    no_nominal=True, max_horizon=60)
    assert t.alpha >= alpha_3kg * (1 - 1e-12) and t.alpha <= alpha_3kg * 1.01
    r = t.robustness
    assert [p["plant"] for p in r["tuning_plants"]][:2] == ["heaviest+softest", "lightest+stiffest"]
    assert r["verification"]["count"] == 3 and r["nominal_optimum"] is None
    # (a) with the softest springs: λ_min(0.85 K) > γ α.
    assert 0.85 * 1500 > t.gains.gamma * t.alpha


def test_robust_flags_need_an_uncertain_arm(ejtune, seed_arm):
    with pytest.raises(ejtune.InputError) as e:
        ejtune.tune(seed_arm, plants=4, evaluations=1)
    assert e.value.field == "plants" and isinstance(e.value, ValueError)
