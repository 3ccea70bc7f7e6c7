"""The independent MuJoCo reference (bench/reference/mujoco_reference.py driving
build/bench/mujoco_elastic) as tests call it on `kind: urdf` arms: tuned gains files re-simulated
outside ejtune (issue 11), with the arm's limits as SPEC §2 defines them (torque saturating at
the arm file's or the URDF's effort unless told otherwise).

Imported by the Python of tests/cli/*.sh (not a test itself), e.g.

    sys.path.insert(0, f"{src}/tests/cli/lib")
    from mujoco_check import MujocoReference
    ref = MujocoReference(src, ejtune, f"{src}/arms/iiwa7.yaml")
    run = ref.tuned(f"{out}/gains.yaml", scenario, convergence_time)
    assert run["converged"] and run["limits"]["torque_within"]
"""

import json
import os
import subprocess

import yaml


def urdf_limits(src):
    """The iiwa's published effort [Nm] and velocity [rad/s] limits, read from the URDF's own text
    (not through ejtune), in chain order."""
    import xml.etree.ElementTree as ET
    import numpy as np
    urdf = ET.parse(f"{src}/arms/lbr_iiwa7.urdf").getroot()
    limits = [j.find("limit") for j in urdf.findall("joint") if j.get("type") == "revolute"]
    return (np.array([float(l.get("effort")) for l in limits]), np.array([float(l.get("velocity")) for l in limits]))


def _vector(values):
    return ",".join(repr(float(x)) for x in values)


class MujocoReference:
    """mujoco_reference.py on one arm; the binary next to the ejtune under test (build/bench/)."""

    def __init__(self, src, ejtune, arm, binary=None):
        binary = binary or os.environ.get("MUJOCO_ELASTIC") or \
            os.path.join(os.path.dirname(os.path.abspath(ejtune)), "bench", "mujoco_elastic")
        if not os.access(binary, os.X_OK):
            raise RuntimeError(f"{binary} not built: install libmujoco-dev (scripts/install-deps.sh), re-run cmake")
        self.command = ["/usr/bin/python3", f"{src}/bench/reference/mujoco_reference.py", arm, "--binary", binary]

    def run(self, q0, qd, duration, gains_file=None, flags=()):
        """One run; flags as mujoco_reference.py takes them (--kp .., --torque-limit .., --no-limits)."""
        cmd = self.command + [f"--q0={_vector(q0)}", f"--qd={_vector(qd)}", "--duration", repr(duration)]
        if gains_file:
            cmd += ["--gains", gains_file]
        out = subprocess.run(cmd + list(flags), check=True, capture_output=True, text=True).stdout
        return json.loads(out)

    def tuned(self, gains_file, scenario, convergence_time, flags=()):
        """A tuned gains file on a scenario ({"q0", "qd"}), over a horizon reaching two settle
        windows past the t_c ejtune found (SPEC §2: max(2T, 2 s) must pass within the band)."""
        with open(gains_file) as handle:
            gains = yaml.safe_load(handle)
        dwell = gains.get("period") if gains.get("trigger", "timer") != "velocity" else gains.get("min_dwell", 0.5)
        window = max(2 * float(dwell or 0.0), 2.0)
        return self.run(scenario["q0"], scenario["qd"], convergence_time + 2 * window + 2, gains_file, flags)
