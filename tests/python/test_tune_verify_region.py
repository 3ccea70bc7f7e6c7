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
