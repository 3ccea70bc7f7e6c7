"""ejtune.alpha against closed forms (SPEC §3: α = sup_q ‖∂g/∂q‖₂)."""
import math

import numpy as np

from conftest import DATA

G0 = 9.81


def test_one_link_alpha_is_m_g_lc(ejtune):
    # g(q) = m g0 l_c cos q  ⇒  |∂g/∂q| = m g0 l_c |sin q|, largest at q = ±π/2.
    expected = 3.0 * G0 * 0.4
    a = ejtune.alpha(ejtune.load_arm(str(DATA / "one-link.yaml")))
    assert a.certified
    assert a.lower <= expected * (1 + 1e-9)
    assert a.upper >= expected * (1 - 1e-9)
    assert a.lower == np.float64(a.lower)
    assert abs(a.lower - expected) <= 1e-6 * expected
    assert abs(abs(math.sin(a.argmax[0])) - 1.0) < 1e-3


def two_link_hessian(q1, q2):
    """∂g/∂q of the two-link arm in closed form: with c1 = m1 l_c1 + m2 l1, c2 = m2 l_c2,
    g1 = g0 (c1 cos q1 + c2 cos(q1+q2)), g2 = g0 c2 cos(q1+q2)."""
    m1, l1, lc1 = 4.0, 1.2, 0.3
    m2, lc2 = 2.5, 0.5
    c1, c2 = m1 * lc1 + m2 * l1, m2 * lc2
    s1, s12 = np.sin(q1), np.sin(q1 + q2)
    return -G0 * np.array([[c1 * s1 + c2 * s12, c2 * s12], [c2 * s12, c2 * s12]])


def test_two_link_alpha_brackets_the_closed_form(ejtune):
    # The sup of the spectral norm of the closed-form Jacobian, on a fine grid then refined.
    grid = np.linspace(-math.pi, math.pi, 721)
    best, where = 0.0, (0.0, 0.0)
    for q1 in grid:
        for q2 in grid[::4]:
            v = np.max(np.abs(np.linalg.eigvalsh(two_link_hessian(q1, q2))))
            if v > best:
                best, where = v, (q1, q2)
    from scipy.optimize import minimize
    res = minimize(lambda q: -np.max(np.abs(np.linalg.eigvalsh(two_link_hessian(*q)))), where, method="Nelder-Mead",
                   options={"xatol": 1e-10, "fatol": 1e-12})
    expected = max(best, -res.fun)
    a = ejtune.alpha(ejtune.load_arm(str(DATA / "two-link.yaml")))
    assert a.certified
    assert a.lower <= expected * (1 + 1e-9) and a.upper >= expected * (1 - 1e-9)
    assert a.upper - a.lower <= 1e-6 * expected
    # and ejtune's argmax attains it in the closed form
    at_argmax = np.max(np.abs(np.linalg.eigvalsh(two_link_hessian(*a.argmax))))
    assert abs(at_argmax - a.lower) <= 1e-9 * expected


def seed_alpha():
    """The seed arm stretched horizontally (all cos = 1): ∂g/∂q = g0 W with W_ki = Σ_{j ≥ max(k,i)} A_j,
    A_j = m_j l_j / 2 + l_j Σ_{i > j} m_i — its largest eigenvalue is α (tests/cli/alpha.sh)."""
    m, l = [10.0, 7.5, 5.0], [1.0, 1.0, 1.0]
    A = [m[j] * l[j] / 2 + l[j] * sum(m[j + 1:]) for j in range(3)]
    W = np.array([[G0 * sum(A[max(k, i):]) for i in range(3)] for k in range(3)])
    return max(np.linalg.eigvalsh(W))


def test_seed_arm_alpha_bracket(ejtune, seed_arm):
    expected = seed_alpha()
    a = ejtune.alpha(seed_arm)
    assert a.lower <= expected * (1 + 1e-12) and a.upper >= expected * (1 - 1e-12)
    assert a.upper - a.lower <= 1e-9 * expected


def test_alpha_to_dict_is_the_cli_json(ejtune, seed_arm):
    a = ejtune.alpha(seed_arm, method="sampling", samples=500)
    d = a.to_dict()
    assert set(["lower", "upper", "argmax", "method", "evaluations", "seconds"]) <= set(d)
    assert d["lower"] == a.lower and d["method"] == "sampling"
    assert len(d["argmax"]) == 3
