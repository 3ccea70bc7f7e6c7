#!/usr/bin/python3
"""Driver of the MuJoCo reference simulator (bench/reference/mujoco_elastic.cpp) for `kind: urdf`
arm files: reads the arm YAML and, optionally, a gains YAML as `ejtune tune --out` writes it, and
runs the C++ program with flags. Prints its JSON (same keys as `ejtune simulate --json`, plus the
limit report of SPEC §2) on stdout.

Nothing of ejtune is used: the URDF goes to MuJoCo as it is; this script reads only the drive
data and the limits from the YAML files (and, for the default torque/speed limits and the joint
order check, the URDF's <joint> elements with xml.etree).

  /usr/bin/python3 bench/reference/mujoco_reference.py arms/iiwa7.yaml --gains DIR/gains.yaml \\
      --q0=0,0,0,0,0,0,0 --qd=0.5,0.4,0,-1,0,0.6,0 --duration 20

Flags override the gains file; limits: --torque-limit > gains `torque_limit` > arm
`joints.torque_limit` > URDF <limit effort>; --no-limits turns saturation off. The arm's speed and
spring-torque limits (`joints.speed_limit` or URDF <limit velocity>, `joints.spring_torque_limit`)
are reported against, not enforced (SPEC §2).

The digital controller (SPEC §2, §9, docs/digital_controller.md): the arm file's optional
`controller:` block (rate, delay, velocity_filter, position_noise, quantization; rate required in
it) makes the run sampled; --control-rate, --delay, --velocity-filter, --position-noise,
--quantization override its keys one by one, --noise-seed picks the noise (not an arm key);
--control-rate 0 or --continuous runs the continuous law (--continuous ignores the arm's block and
refuses the other digital flags). The binary then adds "sampling" to its JSON. A gains file's own
`controller:` block (what `tune` tuned for) is not applied: a note on stderr says so.

  /usr/bin/python3 bench/reference/mujoco_reference.py arms/iiwa7.yaml --gains DIR/gains.yaml \\
      --q0=0,0,0,0,0,0,0 --qd=0.5,0.4,0,-1,0,0.6,0 --duration 20 --control-rate 1000 --delay 1
"""

import argparse
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
# The arm file's `controller:` keys (SPEC §9) and the flags that override them.
CONTROLLER_FLAGS = {"rate": "control_rate", "delay": "delay", "velocity_filter": "velocity_filter",
                    "position_noise": "position_noise", "quantization": "quantization"}


class InputError(Exception):
    pass


def find_binary(explicit):
    candidates = [explicit, os.environ.get("MUJOCO_ELASTIC"),
                  os.path.join(HERE, "..", "..", "build", "bench", "mujoco_elastic")]
    for path in candidates:
        if path and os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    raise InputError("mujoco_elastic not found: build it (cmake target mujoco_elastic, needs libmujoco-dev) "
                     "and pass --binary or set MUJOCO_ELASTIC")


def urdf_joints(path):
    """Movable joints in chain order (root to tip of the serial chain), with their <limit>s."""
    root = ET.parse(path).getroot()
    joints = root.findall("joint")
    children = {j.find("child").get("link") for j in joints}
    links = [l.get("name") for l in root.findall("link")]
    roots = [l for l in links if l not in children]
    if len(roots) != 1:
        raise InputError("%s: expected one root link, found %s" % (path, roots))
    by_parent = {}
    for j in joints:
        by_parent.setdefault(j.find("parent").get("link"), []).append(j)
    chain, link = [], roots[0]
    while link in by_parent:
        if len(by_parent[link]) != 1:
            raise InputError("%s: link %s branches: not a serial chain" % (path, link))
        j = by_parent[link][0]
        if j.get("type") in ("revolute", "continuous"):
            lim = j.find("limit")
            effort = velocity = None
            if lim is not None and j.get("type") == "revolute":
                effort = float(lim.get("effort")) if lim.get("effort") else None
                velocity = float(lim.get("velocity")) if lim.get("velocity") else None
            chain.append({"name": j.get("name"), "effort": effort, "velocity": velocity})
        elif j.get("type") != "fixed":
            raise InputError("%s: joint %s of type %s" % (path, j.get("name"), j.get("type")))
        link = j.find("child").get("link")
    return chain


def vector(values):
    return ",".join(repr(float(x)) for x in values)


def joint_list(joints, key, n, default=None):
    value = joints.get(key)
    if value is None:
        return None if default is None else [default] * n
    if not isinstance(value, list) or len(value) != n:
        raise InputError("joints.%s: expected %d values" % (key, n))
    return [float(x) for x in value]


def arm_controller(arm, path):
    """The arm file's `controller:` block as {key: number}; {} without one. Only the form is checked
    here (the binary checks the domains, naming its flags)."""
    block = arm.get("controller")
    if block is None:
        return {}
    if not isinstance(block, dict):
        raise InputError("%s: controller: expected a mapping" % path)
    for key in block:
        if key not in CONTROLLER_FLAGS:
            raise InputError("%s: controller.%s: unknown key (expected %s)" % (path, key, ", ".join(CONTROLLER_FLAGS)))
    if "rate" not in block:
        raise InputError("%s: controller.rate: is required (Hz)" % path)
    settings = {}
    for key, value in block.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise InputError("%s: controller.%s: expected a number, got %r" % (path, key, value))
        settings[key] = value
    if not settings["rate"] > 0:
        raise InputError("%s: controller.rate: must be > 0 Hz (no block, or --continuous: the continuous law)" % path)
    if "delay" in settings and settings["delay"] != int(settings["delay"]):
        raise InputError("%s: controller.delay: must be a whole number of samples" % path)
    return settings


def sampling_flags(args, arm, arm_path):
    """The digital controller's flags for the binary: the arm's block, each key overridden by its
    flag; none for the continuous law."""
    given = {key: getattr(args, flag) for key, flag in CONTROLLER_FLAGS.items() if getattr(args, flag) is not None}
    if args.noise_seed is not None:
        given["noise_seed"] = args.noise_seed
    if args.continuous:
        if given:
            key = next(iter(given))
            raise InputError("--continuous: conflicts with --%s" % CONTROLLER_FLAGS.get(key, key).replace("_", "-"))
        return []
    settings = arm_controller(arm, arm_path)
    try:
        rate = float(given.get("rate", settings.get("rate", 0)))
    except ValueError:
        raise InputError("--control-rate: expected a number in Hz, got %r" % given["rate"])
    if rate == 0:  # switched off on the command line: the arm's other keys go with it
        settings = {}
    settings.update(given)
    flags = []
    for key, value in settings.items():
        if key == "delay" and not isinstance(value, str):
            value = str(int(value))
        flags += ["--" + CONTROLLER_FLAGS.get(key, key).replace("_", "-"),
                  value if isinstance(value, str) else repr(float(value))]
    return flags


def build_command(args):
    arm_path = os.path.abspath(args.arm)
    arm = yaml.safe_load(open(arm_path))
    if arm.get("kind") != "urdf":
        raise InputError("%s: kind must be urdf (planar arms: bench/reference/elastic_arm.py)" % arm_path)
    urdf = os.path.join(os.path.dirname(arm_path), arm["urdf"])
    chain = urdf_joints(urdf)
    n = len(chain)
    joints = arm.get("joints") or {}
    if any(x != 0 for x in joint_list(joints, "rotor_mass", n, 0.0)):
        raise InputError("joints.rotor_mass: not supported by the MuJoCo reference")
    gains = {}
    if args.gains:
        gains = yaml.safe_load(open(args.gains)) or {}
        if "stiffness" in gains:
            print("mujoco_reference: note: the gains file's `stiffness` is ignored, as ejtune does "
                  "(use --stiffness)", file=sys.stderr)
        if "controller" in gains:
            print("mujoco_reference: note: the gains file's `controller:` block is not applied (the arm "
                  "file's block and the flags are)", file=sys.stderr)

    def pick(flag, key, default=None):
        if flag is not None:
            return flag
        value = gains.get(key)
        if value is None:
            return default
        return vector(value) if isinstance(value, list) else repr(value) if not isinstance(value, str) else value

    stiffness = args.stiffness or vector(joint_list(joints, "stiffness", n))
    cmd = [find_binary(args.binary), "--urdf", urdf, "--gravity", repr(float(arm.get("gravity", 9.81))),
           "--stiffness", stiffness,
           "--rotor-inertia", vector(joint_list(joints, "rotor_inertia", n)),
           "--damping", vector(joint_list(joints, "damping", n, 0.0)),
           "--link-friction", vector(joint_list(joints, "link_friction", n, 0.0)),
           "--motor-friction", vector(joint_list(joints, "motor_friction", n, 0.0)),
           f"--q0={args.q0}", f"--qd={args.qd}", "--duration", args.duration]
    for flag, key, default in (("kp", "kp", None), ("kd", "kd", None), ("beta", "beta", None),
                               ("trigger", "trigger", "timer"), ("period", "period", None),
                               ("threshold", "threshold", None), ("min_dwell", "min_dwell", None),
                               ("ramp", "ramp", None), ("ramp_speed", "ramp_speed", None)):
        value = pick(getattr(args, flag), key, default)
        if value is None:
            if flag in ("kp", "kd", "beta"):
                raise InputError("--%s is required (or --gains FILE)" % flag)
            continue
        cmd += ["--" + flag.replace("_", "-"), value]
    # The torque limit saturates the motors (SPEC §2): flag, gains file, arm file, URDF effort.
    limit = None
    if not args.no_limits:
        limit = pick(args.torque_limit, "torque_limit")
        if limit is None and joints.get("torque_limit") is not None:
            limit = vector(joint_list(joints, "torque_limit", n))
        if limit is None and all(j["effort"] for j in chain):
            limit = vector(j["effort"] for j in chain)
    if limit is not None:
        cmd += ["--torque-limit", limit]
    for flag in ("tol", "rtol", "atol", "max_step"):
        if getattr(args, flag) is not None:
            cmd += ["--" + flag.replace("_", "-"), getattr(args, flag)]
    cmd += sampling_flags(args, arm, arm_path)
    # Limits reported against (not enforced): speed on |q̇|, spring torque on |K δ|.
    speed = joint_list(joints, "speed_limit", n)
    if speed is None and all(j["velocity"] for j in chain):
        speed = [j["velocity"] for j in chain]
    spring = joint_list(joints, "spring_torque_limit", n)
    return cmd, chain, (None if args.no_limits else speed), (None if args.no_limits else spring)


def main(argv=None):
    p = argparse.ArgumentParser(description="MuJoCo reference simulation of a URDF arm file (SPEC §1, §2).")
    p.add_argument("arm")
    p.add_argument("--gains")
    for flag in ("kp", "kd", "beta", "trigger", "period", "threshold", "min-dwell", "ramp", "ramp-speed",
                 "torque-limit", "stiffness", "tol", "rtol", "atol", "max-step"):
        p.add_argument("--" + flag)
    p.add_argument("--q0", required=True)
    p.add_argument("--qd", required=True)
    p.add_argument("--duration", required=True)
    p.add_argument("--no-limits", action="store_true")
    for flag, what in (("control-rate", "Hz, the digital controller's rate (0: the continuous law)"),
                       ("delay", "samples between measurement and torque (default 1 with a rate)"),
                       ("velocity-filter", "Hz, low-pass on the velocity estimate (0: none)"),
                       ("position-noise", "rad, standard deviation on θ and q"),
                       ("quantization", "rad, encoder resolution"),
                       ("noise-seed", "seed of the position noise")):
        p.add_argument("--" + flag, help=what + " (overrides the arm's controller: block)")
    p.add_argument("--continuous", action="store_true", help="ignore the arm's controller: block")
    p.add_argument("--binary", help="path of mujoco_elastic (default: $MUJOCO_ELASTIC, build/bench/)")
    p.add_argument("--json", action="store_true", help="accepted for symmetry; always JSON")
    p.add_argument("--print-command", action="store_true", help="print the mujoco_elastic command on stderr")
    args = p.parse_args(argv)
    try:
        cmd, chain, speed, spring = build_command(args)
    except (InputError, OSError, yaml.YAMLError, ET.ParseError, KeyError) as exc:
        print("mujoco_reference.py: error: %s" % exc, file=sys.stderr)
        return 2
    if args.print_command:
        print(" ".join(cmd), file=sys.stderr)
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        sys.stderr.write(run.stderr)
        return run.returncode
    result = json.loads(run.stdout)
    # MuJoCo's joint order must be the URDF's chain order: the drive data are given in that order.
    names = [j["name"] for j in chain]
    if result["joints"] != names:
        print("mujoco_reference.py: error: MuJoCo's joint order %s differs from the URDF chain %s"
              % (result["joints"], names), file=sys.stderr)
        return 1
    limits = {}
    if speed is not None:
        limits["speed_limit"] = speed
        limits["speed_within"] = all(p <= v for p, v in zip(result["peak_speed"], speed))
    if spring is not None:
        limits["spring_torque_limit"] = spring
        limits["spring_within"] = all(p <= v for p, v in zip(result["peak_spring_torque"], spring))
    if result["torque_limit"] is not None:
        limits["torque_within"] = all(p <= v for p, v in zip(result["peak_demanded_torque"],
                                                              result["torque_limit"]))
    result["limits"] = limits
    json.dump(result, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
