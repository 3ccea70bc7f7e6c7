#!/usr/bin/python3
"""Independent generator of rest-pose logs for `ejtune identify` (SPEC section 8).

Written from the URDF specification and the statics of an elastic joint, sharing no code with
ejtune's model: forward kinematics by composing each joint's <origin xyz rpy> with its rotation
about <axis>, and the gravity torque by virtual work over every body below a joint,

    g_k(q) = - sum_{bodies i below joint k} m_i  g_vec . ( a_k x (c_i - o_k) ),

with a_k and o_k the world axis and origin of joint k, c_i body i's world centre of mass and
g_vec = (0, 0, -g0). A point payload of mass m at `at` in the last moving link's frame is one more
body. At rest u = K (theta - q - o) = g(q): the motor sits at theta = q + o + g(q)/K and holds u =
g(q). The log adds independent Gaussian noise to each sample's q, theta (encoder) and u (torque).

Usage (writes the CSV on stdout or --out, and the truth as JSON with --truth):
  /usr/bin/python3 bench/reference/rest_poses.py arms/iiwa7.yaml --random 20 --seed 1 \
      --payload-mass 2.5 --payload-at 0.05,0.03,0.08 --offsets random:0.003 \
      --stiffness-scale random:0.1 --samples 100 --encoder-noise 1e-5 --torque-noise 0.05 \
      --out log.csv --truth truth.json
  poses from a file instead of --random: --poses poses.yaml (a YAML list of {q: [...]})
  all poses with some joints held: --hold 5:0.3,6:-0.7 (1-based joint: angle)
"""

import argparse
import json
import math
import os
import sys

import numpy as np
import xml.etree.ElementTree as ET
import yaml


def rotation_rpy(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx  # URDF: fixed axes roll, pitch, yaw


def rotation_axis(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def floats(text, default):
    return [float(x) for x in text.split()] if text is not None else list(default)


class UrdfTree:
    """Links with mass and centre of mass; joints (revolute or fixed) from parent to child."""

    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.links = {}
        for link in root.findall("link"):
            inertial = link.find("inertial")
            mass, com = 0.0, np.zeros(3)
            if inertial is not None:
                mass = float(inertial.find("mass").get("value"))
                origin = inertial.find("origin")
                com = np.array(floats(origin.get("xyz") if origin is not None else None, [0, 0, 0]))
            self.links[link.get("name")] = (mass, com)
        self.children = {}
        self.moving = []  # revolute/continuous joint names in chain order
        children_of = {}
        for joint in root.findall("joint"):
            origin = joint.find("origin")
            axis = joint.find("axis")
            limit = joint.find("limit")
            entry = {
                "name": joint.get("name"), "type": joint.get("type"),
                "parent": joint.find("parent").get("link"), "child": joint.find("child").get("link"),
                "xyz": np.array(floats(origin.get("xyz") if origin is not None else None, [0, 0, 0])),
                "rpy": floats(origin.get("rpy") if origin is not None else None, [0, 0, 0]),
                "axis": floats(axis.get("xyz") if axis is not None else None, [1, 0, 0]),
                "limits": (float(limit.get("lower")), float(limit.get("upper")))
                if limit is not None and limit.get("lower") is not None else (-math.pi, math.pi),
            }
            children_of.setdefault(entry["parent"], []).append(entry)
        childs = {j["child"] for js in children_of.values() for j in js}
        self.root = next(name for name in self.links if name not in childs)
        self.children_of = children_of
        self._order(self.root)

    def _order(self, link):
        for joint in self.children_of.get(link, []):
            if joint["type"] in ("revolute", "continuous"):
                self.moving.append(joint)
            self._order(joint["child"])

    def last_link(self):
        return self.moving[-1]["child"]

    def world(self, q):
        """World frames of every link, and world axis/origin of every moving joint."""
        index = {j["name"]: k for k, j in enumerate(self.moving)}
        frames = {self.root: (np.eye(3), np.zeros(3))}
        axes = {}
        stack = [self.root]
        while stack:
            link = stack.pop()
            rot, pos = frames[link]
            for joint in self.children_of.get(link, []):
                r_joint = rot @ rotation_rpy(joint["rpy"])
                p_joint = pos + rot @ joint["xyz"]
                if joint["name"] in index:
                    k = index[joint["name"]]
                    axes[k] = (r_joint @ (np.asarray(joint["axis"]) / np.linalg.norm(joint["axis"])), p_joint)
                    r_joint = r_joint @ rotation_axis(joint["axis"], q[k])
                frames[joint["child"]] = (r_joint, p_joint)
                stack.append(joint["child"])
        return frames, axes

    def below(self, joint):
        """Links in the subtree of a moving joint's child."""
        out, stack = [], [joint["child"]]
        while stack:
            link = stack.pop()
            out.append(link)
            stack.extend(j["child"] for j in self.children_of.get(link, []))
        return out

    def gravity(self, q, g0, payload_mass=0.0, payload_at=(0, 0, 0)):
        frames, axes = self.world(q)
        gvec = np.array([0.0, 0.0, -g0])
        bodies = {name: (m, frames[name][1] + frames[name][0] @ com) for name, (m, com) in self.links.items()}
        last = self.last_link()
        payload = (payload_mass, frames[last][1] + frames[last][0] @ np.asarray(payload_at, float))
        tau = np.zeros(len(self.moving))
        for k, joint in enumerate(self.moving):
            axis, origin = axes[k]
            masses = [bodies[name] for name in self.below(joint)]
            if payload_mass > 0:
                masses.append(payload)
            tau[k] = -sum(m * gvec.dot(np.cross(axis, c - origin)) for m, c in masses)
        return tau


def parse_vector(text, n):
    values = [float(x) for x in text.split(",")]
    return np.array(values * n if len(values) == 1 else values)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("arm")
    ap.add_argument("--random", type=int)
    ap.add_argument("--poses")
    ap.add_argument("--hold", default="")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--payload-mass", type=float, default=0.0)
    ap.add_argument("--payload-at", default="0,0,0")
    ap.add_argument("--stiffness", help="true K (default: the arm file's)")
    ap.add_argument("--stiffness-scale", default="1", help="x or random:r (each K_j x U(1-r, 1+r))")
    ap.add_argument("--offsets", default="0", help="o1,.. or random:r (each U(-r, r)) [rad]")
    ap.add_argument("--samples", type=int, default=1, help="samples per pose")
    ap.add_argument("--encoder-noise", type=float, default=0.0)
    ap.add_argument("--torque-noise", type=float, default=0.0)
    ap.add_argument("--margin", type=float, default=0.05, help="random poses this far inside the limits [rad]")
    ap.add_argument("--out")
    ap.add_argument("--truth")
    a = ap.parse_args(argv)

    with open(a.arm) as f:
        arm = yaml.safe_load(f)
    if arm.get("kind") != "urdf":
        sys.exit("rest_poses.py: only URDF arms (kind: urdf)")
    tree = UrdfTree(os.path.join(os.path.dirname(os.path.abspath(a.arm)), arm["urdf"]))
    n = len(tree.moving)
    g0 = float(arm.get("gravity", 9.81))
    rng = np.random.default_rng(a.seed)
    stiffness = parse_vector(a.stiffness, n) if a.stiffness else np.array(arm["joints"]["stiffness"], float)
    if a.stiffness_scale.startswith("random:"):
        r = float(a.stiffness_scale.split(":")[1])
        stiffness = stiffness * rng.uniform(1 - r, 1 + r, n)
    else:
        stiffness = stiffness * parse_vector(a.stiffness_scale, n)
    if a.offsets.startswith("random:"):
        r = float(a.offsets.split(":")[1])
        offsets = rng.uniform(-r, r, n)
    else:
        offsets = parse_vector(a.offsets, n)
    if a.poses:
        with open(a.poses) as f:
            poses = [np.array(p["q"], float) for p in yaml.safe_load(f)]
    else:
        lo = np.array([j["limits"][0] for j in tree.moving]) + a.margin
        hi = np.array([j["limits"][1] for j in tree.moving]) - a.margin
        poses = [rng.uniform(lo, hi) for _ in range(a.random)]
    for item in filter(None, a.hold.split(",")):
        joint, angle = item.split(":")
        for q in poses:
            q[int(joint) - 1] = float(angle)
    at = parse_vector(a.payload_at, 3)

    lines = ["pose," + ",".join(f"q{j+1}" for j in range(n)) + "," + ",".join(f"theta{j+1}" for j in range(n))
             + "," + ",".join(f"u{j+1}" for j in range(n))]
    for p, q in enumerate(poses):
        u = tree.gravity(q, g0, a.payload_mass, at)
        theta = q + offsets + u / stiffness
        for _ in range(a.samples):
            row = np.concatenate([q + rng.normal(0, a.encoder_noise, n), theta + rng.normal(0, a.encoder_noise, n),
                                  u + rng.normal(0, a.torque_noise, n)])
            lines.append(f"P{p+1}," + ",".join(repr(float(x)) for x in row))
    text = "\n".join(lines) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    if a.truth:
        with open(a.truth, "w") as f:
            json.dump({"stiffness": stiffness.tolist(), "offset": offsets.tolist(), "payload_mass": a.payload_mass,
                       "payload_at": at.tolist(), "poses": [q.tolist() for q in poses],
                       "gravity": [tree.gravity(q, g0, a.payload_mass, at).tolist() for q in poses]}, f)


if __name__ == "__main__":
    main()
