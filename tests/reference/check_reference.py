#!/usr/bin/python3
"""Self-checks of the independent SciPy reference (bench/reference/elastic_arm.py).

Each check compares the reference against a physical truth, never against numbers produced by
the reference itself.  Plain asserts; prints `N passed, M failed` last and exits non-zero on
any failure.  Run with Debian's interpreter:  /usr/bin/python3 tests/reference/check_reference.py
"""

import os
import sys
import tempfile
import time
import traceback

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "bench", "reference"))

import elastic_arm as ref  # noqa: E402

SEED_ARM = """\
name: seed-3r
kind: planar
gravity: 9.81
links:
  - {length: 1.0, mass: 10.0}
  - {length: 1.0, mass: 7.5}
  - {length: 1.0, mass: 5.0}
joints:
  stiffness: [14210, 29800, 13500]
  rotor_inertia: [1, 1, 1]
"""

# Exercises every optional field: off-axis centres of mass, explicit inertia, rotor masses,
# reductions (complete model), a fourth link.
RICH_ARM = """\
name: rich-4r
kind: planar
gravity: 9.81
links:
  - {length: 0.8, mass: 6.0, com: [0.35, 0.04]}
  - {length: 0.6, mass: 4.0, com: 0.25, inertia: 0.2}
  - {length: 0.5, mass: 2.5, com: [0.3, -0.06], inertia: 0.05}
  - {length: 0.3, mass: 1.0}
joints:
  stiffness: [3000, 2500, 1800, 900]
  rotor_inertia: [0.8, 0.6, 0.4, 0.2]
  reduction: [20, 30, 40, 50]
  rotor_mass: [3.0, 2.0, 1.5, 0.7]
"""


def load(text):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as handle:
        handle.write(text)
        path = handle.name
    try:
        return ref.PlanarArm.from_yaml(path)
    finally:
        os.unlink(path)


def random_configurations(n, count, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, size=(count, n))


# ---------------------------------------------------------------------------------------------

def check_gravity_is_gradient_of_potential():
    """g(q) = dU/dq, against a central finite difference of U."""
    h = 1e-6
    for arm in (load(SEED_ARM), load(RICH_ARM)):
        for q in random_configurations(arm.n, 20, seed=1):
            fd = np.array([(arm.potential(q + h * e) - arm.potential(q - h * e)) / (2 * h)
                           for e in np.eye(arm.n)])
            g = arm.gravity_vector(q)
            assert np.allclose(g, fd, rtol=1e-7, atol=1e-6), (arm.name, q, g, fd)
    # Seed arm straight and horizontal: g_1 = g0 (10*0.5 + 7.5*1.5 + 5*2.5) by hand.
    seed = load(SEED_ARM)
    g = seed.gravity_vector(np.zeros(3))
    assert abs(g[0] - 9.81 * 28.75) < 1e-9, g
    assert abs(g[1] - 9.81 * (7.5 * 0.5 + 5 * 1.5)) < 1e-9, g
    assert abs(g[2] - 9.81 * 5 * 0.5) < 1e-9, g


def check_mass_matrix_against_point_velocities():
    """q_dot^T M q_dot / 2 equals the kinetic energy summed from finite-differenced point
    velocities, M is symmetric positive definite, and dM/dq matches finite differences."""
    h = 1e-6
    rng = np.random.default_rng(2)
    arm = load(RICH_ARM)
    n = arm.n
    ones_le = np.tril(np.ones((n, n)))        # phi = ones_le @ q
    for q in random_configurations(n, 10, seed=3):
        qdot = rng.normal(size=n)
        # Independent kinetic energy: positions differentiated numerically along qdot.
        o_p, _ = arm.kinematics(q + h * qdot)
        o_m, _ = arm.kinematics(q - h * qdot)
        phi_p, phi_m = ones_le @ (q + h * qdot), ones_le @ (q - h * qdot)

        def com(origins, phi, i):
            a, b = arm.com_along[i], arm.com_across[i]
            c, s = np.cos(phi[i]), np.sin(phi[i])
            return origins[i] + a * np.array([c, s]) + b * np.array([-s, c])

        kinetic = 0.0
        for i in range(n):
            v = (com(o_p, phi_p, i) - com(o_m, phi_m, i)) / (2 * h)
            kinetic += 0.5 * arm.masses[i] * v @ v
            kinetic += 0.5 * arm.inertias[i] * (ones_le[i] @ qdot) ** 2
        for j in range(1, n):          # rotor mass j rides at joint j (j = 0: the fixed base)
            v = (o_p[j] - o_m[j]) / (2 * h)
            kinetic += 0.5 * arm.rotor_mass[j] * v @ v
        mass = arm.mass_matrix(q)
        assert np.allclose(mass, mass.T, atol=1e-12)
        assert np.min(np.linalg.eigvalsh(mass)) > 0
        assert abs(0.5 * qdot @ mass @ qdot - kinetic) < 1e-7 * max(1.0, kinetic), \
            (0.5 * qdot @ mass @ qdot, kinetic)
        dmass = arm.mass_matrix_derivative(q)
        for m in range(n):
            e = np.eye(n)[m]
            fd = (arm.mass_matrix(q + h * e) - arm.mass_matrix(q - h * e)) / (2 * h)
            assert np.allclose(dmass[m], fd, atol=1e-7), (m, dmass[m], fd)


def _energy_drift(model):
    arm = load(RICH_ARM)
    plant = ref.ElasticPlant(arm, model)
    n = arm.n
    rng = np.random.default_rng(4)
    y0 = np.concatenate((np.array([0.4, -0.7, 1.1, 0.5]),
                         np.array([0.45, -0.75, 1.05, 0.6]),
                         rng.normal(scale=0.5, size=n), rng.normal(scale=0.5, size=n)))
    zero = np.zeros(n)

    def rhs(_t, y):
        qdd, thdd = plant.accelerations(y, zero)
        return np.concatenate((y[2 * n:], qdd, thdd))

    sol = solve_ivp(rhs, (0.0, 2.0), y0, method="DOP853", rtol=1e-12, atol=1e-12)
    assert sol.success, sol.message
    energy = np.array([plant.total_energy(y) for y in sol.y.T])
    e0 = energy[0]
    assert abs(e0) > 10.0, e0      # the relative measure is meaningful
    drift = np.max(np.abs(energy - e0)) / abs(e0)
    # The motion must be far from trivial: energy really moves between its forms.
    swing = np.ptp([arm.potential(y[:n]) for y in sol.y.T])
    assert swing > 1.0, swing
    return drift


def check_energy_conserved_reduced():
    drift = _energy_drift("reduced")
    assert drift < 1e-7, drift


def check_energy_conserved_complete():
    drift = _energy_drift("complete")
    assert drift < 1e-7, drift


def check_dissipation_never_adds_energy():
    arm = load(RICH_ARM)
    arm.damping = np.array([5.0, 4.0, 3.0, 2.0])
    arm.link_friction = np.array([1.0, 0.5, 0.5, 0.2])
    arm.motor_friction = np.array([2.0, 2.0, 1.0, 1.0])
    plant = ref.ElasticPlant(arm, "complete")
    n = arm.n
    y0 = plant.rest_state(np.array([0.3, 0.5, -0.4, 0.9]))
    y0[3 * n:] = 1.0        # spinning motors
    zero = np.zeros(n)

    def rhs(_t, y):
        qdd, thdd = plant.accelerations(y, zero)
        return np.concatenate((y[2 * n:], qdd, thdd))

    sol = solve_ivp(rhs, (0.0, 1.0), y0, method="DOP853", rtol=1e-11, atol=1e-11)
    energy = np.array([plant.total_energy(y) for y in sol.y.T])
    assert np.all(np.diff(energy) < 1e-8 * abs(energy[0])), np.max(np.diff(energy))
    assert energy[-1] < energy[0] - 1.0, (energy[0], energy[-1])


def check_complete_tends_to_reduced():
    """As n_i grows the complete model's trajectory approaches the reduced one (SPEC 1)."""
    arm = load(RICH_ARM)
    arm.reduction = np.full(arm.n, 1e4)
    qd = np.array([0.5, 0.2, -0.3, 0.4])
    q0 = np.array([-0.5, 0.3, 0.2, 0.0])
    finals = []
    for model in ("reduced", "complete"):
        ctrl = ref.IterativeController(np.full(4, 100.0), np.full(4, 30.0), 0.3, qd)
        out = ref.simulate(ref.ElasticPlant(arm, model), ctrl, q0, 1.0, period=0.5)
        finals.append(np.array(out["final"]["q"]))
    assert np.max(np.abs(finals[0] - finals[1])) < 1e-5, finals


def check_iterative_equilibrium_reaches_qd():
    """Seed 'high' gains with a long horizon: q -> q_d, the learned u -> g(q_d) and
    theta_d -> q_d + K^-1 g(q_d) (SPEC 2)."""
    arm = load(SEED_ARM)
    plant = ref.ElasticPlant(arm, "reduced")
    qd = np.array([np.pi / 4, 0.0, np.pi / 2])
    ctrl = ref.IterativeController([600, 500, 400], [200, 200, 200], 0.47, qd)
    out = ref.simulate(plant, ctrl, np.array([-np.pi / 2, 0.0, 0.0]), 30.0, period=3.0)
    errors = [u["error"] for u in out["updates"]]
    assert len(errors) == 9, len(errors)
    assert all(b < a for a, b in zip(errors, errors[1:])), errors
    assert not out["diverged"]
    assert out["converged"], out["convergence_time"]
    assert out["final"]["error"] < 1e-4, out["final"]["error"]
    g_qd = arm.gravity_vector(qd)
    last = out["updates"][-1]
    assert np.allclose(last["u"], g_qd, rtol=1e-3, atol=1e-2), (last["u"], g_qd)
    assert np.allclose(last["theta_d"], qd + g_qd / arm.stiffness, atol=1e-5)
    # The end-of-iteration state is (nearly) static: deflection balances gravity.
    q_f, th_f = np.array(out["final"]["q"]), np.array(out["final"]["theta"])
    assert np.allclose(arm.stiffness * (th_f - q_f), arm.gravity_vector(q_f), atol=1e-2)


CHECKS = [
    check_gravity_is_gradient_of_potential,
    check_mass_matrix_against_point_velocities,
    check_energy_conserved_reduced,
    check_energy_conserved_complete,
    check_dissipation_never_adds_energy,
    check_complete_tends_to_reduced,
    check_iterative_equilibrium_reaches_qd,
]


def main():
    passed = failed = 0
    for check in CHECKS:
        start = time.time()
        try:
            check()
        except Exception:  # noqa: BLE001 - report every failure, keep going
            failed += 1
            print("FAIL %s (%.1f s)" % (check.__name__, time.time() - start))
            traceback.print_exc()
        else:
            passed += 1
            print("ok   %s (%.1f s)" % (check.__name__, time.time() - start))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
