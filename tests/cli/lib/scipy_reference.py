"""The independent SciPy simulator (bench/reference/elastic_arm.py) as the tune tests call it:
the seed's gains or the tuned ones, on the seed scenario or any start/target pair.

Imported by the Python of tests/cli/tune_*.sh (not a test itself)."""

import json
import math
import subprocess

# The seed scenario (SPEC §7): from q0 at rest to qd.
SEED_Q0 = [-math.pi / 2, 0, 0]
SEED_QD = [math.pi / 4, 0, math.pi / 2]


def _vector(values):
    return ",".join(repr(float(x)) for x in values)


class Reference:
    """elastic_arm.py on one arm, with --stiffness K when given (else the arm file's)."""

    def __init__(self, src, arm, stiffness=None):
        self.command = ["/usr/bin/python3", f"{src}/bench/reference/elastic_arm.py", arm]
        if stiffness is not None:
            self.command += ["--stiffness", stiffness]

    def run(self, kp, kd, beta, period, ramp, q0, qd, duration):
        """One run of the iterative scheme; the reference's JSON (converged, convergence_time, ...)."""
        out = subprocess.run(self.command + ["--kp", _vector(kp), "--kd", _vector(kd),
                                             "--beta", repr(beta), "--period", repr(period), "--ramp", repr(ramp),
                                             f"--q0={_vector(q0)}", f"--qd={_vector(qd)}", "--duration", repr(duration)],
                             check=True, capture_output=True, text=True).stdout
        return json.loads(out)

    def tuned(self, gains, q0, qd, convergence_time):
        """The tuned gains (tune's "gains" object) from q0 to qd, over a horizon that reaches two
        settle windows past the t_c ejtune found (SPEC §2: max(2T, 2 s) must pass within the band)."""
        window = max(2 * gains["period"], 2.0)
        return self.run(gains["kp"], gains["kd"], gains["beta"], gains["period"], gains["ramp"], q0, qd,
                        convergence_time + 2 * window + 2)


def seed_plant(src, work, name, payload, stiffness_scale, stiffness=(2100.0, 4500.0, 1500.0)):
    """The reference on one plant of the seed arm written out here from the geometry: `payload` kg
    at the tip of link 3 merged into it by the parallel-axis rule (link 3: 1 m, 5 kg, centre at
    0.5 m, I = 5/12), the springs `stiffness` scaled by `stiffness_scale` (one factor, or one per joint)."""
    mass = 5.0 + payload
    com = (5.0 * 0.5 + payload * 1.0) / mass
    inertia = 5.0 / 12 + 5.0 * (com - 0.5) ** 2 + payload * (1.0 - com) ** 2
    path = f"{work}/{name}.yaml"
    with open(path, "w") as f:
        f.write("name: seed-3r-plant\nlinks:\n  - {length: 1.0, mass: 10.0}\n  - {length: 1.0, mass: 7.5}\n"
                f"  - {{length: 1.0, mass: {mass!r}, com: {com!r}, inertia: {inertia!r}}}\n"
                "joints:\n  stiffness: [2100, 4500, 1500]\n  rotor_inertia: [1, 1, 1]\n")
    scales = stiffness_scale if isinstance(stiffness_scale, (list, tuple)) else [stiffness_scale] * 3
    return Reference(src, path, ",".join(repr(s * k) for s, k in zip(scales, stiffness)))
