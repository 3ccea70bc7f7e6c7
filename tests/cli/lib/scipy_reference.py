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
