"""ejtune: tuning iterative gravity learning on robots with elastic joints (SPEC §10).

    import ejtune
    arm = ejtune.load_arm("arms/seed-3r.yaml")
    a = ejtune.alpha(arm)                       # a.lower <= alpha <= a.upper
    run = ejtune.simulate(arm, kp=..., kd=..., beta=..., q0=..., qd=...)
    run.t, run.q                                # numpy, shapes (m,) and (m, n)
    c = ejtune.Controller(qd, arm, gains="gains.yaml")   # the deployable controller (SPEC §10)
    u = c.step(t, theta, q)                     # once per sample: the torque to command

Every function mirrors a subcommand of the `ejtune` command line, its options as keyword
arguments (the flag's name with _ for -); every result has attributes and to_dict() (the
command line's JSON). Bad input raises ejtune.InputError, a ValueError naming the file, line
and field (or the keyword).
"""
import os as _os

from ._ejtune import (  # noqa: F401
    InputError,
    Arm,
    load_arm,
    alpha,
    check,
    simulate,
    verify,
    tune,
    region,
    Controller,
    identify,
    plan_rest_poses,
    IdentificationResult,
    PosePlan,
    loaded_plugins,
    __version__,
)
from . import _ejtune

# The plug-ins (Ipopt for tune, urdfdom for URDF arms) live in the prefix's lib/ejtune; the
# interpreter is not installed beside them, so tell the library where they are.
_ejtune._add_plugin_directory(
    _os.path.normpath(_os.path.join(_os.path.dirname(__file__), _ejtune._PLUGINS_FROM_PACKAGE)))
