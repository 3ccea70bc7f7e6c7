#!/usr/bin/python3
"""Independent reference simulator for planar elastic-joint arms (ejtune SPEC sections 1, 2, 8).

Written in Python/NumPy/SciPy, deliberately *not* following a Newton-Euler recursion, so that
it can serve as the independent peer against which `ejtune simulate` is checked and timed.

Dynamics route (Lagrangian, explicit Jacobians):

  * Every mass is a point p on some link i (the link's centre of mass, or a rotor mass riding
    at the distal joint of link i).  For a planar revolute chain the Jacobian column of p with
    respect to joint k is  dp/dq_k = R (p - o_k)  for k <= i (R: rotation by +90 deg, o_k:
    position of joint k), zero otherwise.  Link angular velocity is phi_dot_i = sum_{k<=i} q_dot_k.
  * M(q) = sum_p m_p J_p^T J_p + sum_i I_i 1_{<=i} 1_{<=i}^T, i.e.
    M_kj = sum_p m_p [k,j <= i_p] (p - o_k).(p - o_j) + sum_i I_i [k,j <= i].
  * dM/dq analytically: d(p - o_k)/dq_m = R (p - o_max(k,m)) for k, m <= i_p, so
    dM_kj/dq_m = sum_p m_p [k,j,m <= i_p] ( d_{p,max(k,m)} x d_{p,j} + d_{p,max(j,m)} x d_{p,k} )
    with d_{p,k} = p - o_k and x the planar cross product.
  * Coriolis/centrifugal terms from the Christoffel symbols of the first kind:
    c = Mdot q_dot - 1/2 [q_dot^T (dM/dq_k) q_dot]_k.
  * Gravity g = dU/dq with U = g0 sum_p m_p p_y, hence g_k = g0 sum_p m_p [k <= i_p] (p - o_k)_x.

Models (SPEC 1):
  reduced : M q'' + c + g + K(q - th) = -F_q q' - D(q' - th')
            B th''             + K(th - q) = u - F_th th' - D(th' - q')
  complete: [[M + M_r, S], [S^T, B]] [q''; th''] = same right-hand sides, with rotor i on
            link i-1, I_ri = B_ii / n_i^2, S_ji = B_ii / n_i (j < i), M_r = sum_i I_ri 1_{<i} 1_{<i}^T.

Controllers (SPEC 2): the iterative gravity-learning scheme with a timer trigger and optional
cubic reference ramp, and the plain PD baseline.

Digital controller (SPEC 2 "A digital controller", docs/digital_controller.md), written from
that page, not from ejtune's code: with a rate (`--control-rate` or the arm file's `controller:`
block, flags overriding its fields) the law runs on samples t_k = k/rate from measured positions
(noise, quantization), a backward-difference velocity (optional low-pass), updates on samples
(timer, velocity or either trigger), the speed-limited ramp and a torque clamp; the torque is
delayed d samples and held; between samples the plant is integrated from the sample's state
with the torque constant (fixed-step RK4, substeps from the plant's fastest mode, or solve_ivp
DOP853 per interval). Without a rate the continuous-time law above runs exactly as before.

Usage (prints one JSON object on stdout, same keys as `ejtune simulate --json`):
  /usr/bin/python3 bench/reference/elastic_arm.py ARM.yaml --kp 600,500,400 --kd 200,200,200 \
      --beta 0.47 --q0=-pi/2,0,0 --qd=pi/4,0,pi/2 --period 3 --duration 12 \
      [--model reduced|complete] [--ramp S] [--controller iterative|pd] [--rtol 1e-9] [--atol 1e-9]
  sampled: [--control-rate HZ] [--delay N] [--velocity-filter HZ] [--position-noise SIGMA]
      [--quantization R] [--noise-seed S] [--continuous] [--trigger timer|velocity|either]
      [--threshold THR] [--min-dwell S] [--ramp-speed V] [--torque-limit L]
      [--sample-integrator rk4|dop853] [--substeps N]; adds "peak_demanded_torque",
      "saturated_time" and "sampling" to the JSON.
"""

import argparse
import ast
import json
import math
import operator
import sys

import numpy as np
import yaml
from scipy.integrate import solve_ivp


class InputError(Exception):
    """Bad arm file or bad command line: exit status 2."""


# --------------------------------------------------------------------------------------------
# Vector parsing with `pi` expressions
# --------------------------------------------------------------------------------------------

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}
_UNARY = {ast.UAdd: operator.pos, ast.USub: operator.neg}
_NAMES = {"pi": math.pi, "e": math.e}


def _eval_node(node):
    if isinstance(node, ast.Expression):
        return _eval_node(node.body)
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
        return float(node.value)
    if isinstance(node, ast.Name) and node.id.lower() in _NAMES:
        return _NAMES[node.id.lower()]
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        return _BINARY[type(node.op)](_eval_node(node.left), _eval_node(node.right))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_eval_node(node.operand))
    raise ValueError("unsupported expression")


def parse_scalar(text):
    """A number or an arithmetic expression in `pi`, e.g. '-pi/2', '3*pi/4', '1e-3'."""
    try:
        value = _eval_node(ast.parse(text.strip(), mode="eval"))
    except (SyntaxError, ValueError, ZeroDivisionError) as exc:
        raise InputError("cannot parse number '%s': %s" % (text, exc))
    if not math.isfinite(value):
        raise InputError("non-finite number '%s'" % text)
    return value


def parse_vector(text, n, name):
    """Comma-separated values; a single value is broadcast to all n joints."""
    values = [parse_scalar(item) for item in text.split(",")]
    if len(values) == 1:
        values = values * n
    if len(values) != n:
        raise InputError("--%s: expected %d values (or 1), got %d" % (name, n, len(values)))
    return np.array(values, dtype=float)


# --------------------------------------------------------------------------------------------
# Arm description
# --------------------------------------------------------------------------------------------

_TOP_KEYS = {"name", "kind", "gravity", "links", "joints", "controller"}
_LINK_KEYS = {"length", "mass", "com", "inertia"}
_JOINT_KEYS = {"stiffness", "rotor_inertia", "damping", "link_friction", "motor_friction",
               "limits", "reduction", "rotor_mass"}


def _finite(value, where):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InputError("%s: not a number: %r" % (where, value))
    if not math.isfinite(value):
        raise InputError("%s: non-finite value" % where)
    return value


def _joint_vector(joints, key, n, path, default=None, positive=False, nonnegative=False):
    if key not in joints or joints[key] is None:
        if default is None:
            return None
        return np.full(n, float(default))
    raw = joints[key]
    if not isinstance(raw, list) or len(raw) != n:
        raise InputError("%s: joints.%s: expected a list of %d values" % (path, key, n))
    vec = np.array([_finite(v, "%s: joints.%s[%d]" % (path, key, i)) for i, v in enumerate(raw)])
    if positive and np.any(vec <= 0):
        raise InputError("%s: joints.%s: values must be > 0" % (path, key))
    if nonnegative and np.any(vec < 0):
        raise InputError("%s: joints.%s: values must be >= 0" % (path, key))
    return vec


class PlanarArm:
    """What a planar elastic-joint arm *is*: geometry, inertia, drive data (SI units)."""

    def __init__(self, name, gravity, lengths, masses, com_along, com_across, inertias,
                 stiffness, rotor_inertia, damping, link_friction, motor_friction,
                 reduction, rotor_mass, sampling=None):
        self.name = name
        self.gravity = float(gravity)
        self.lengths = np.asarray(lengths, float)
        self.masses = np.asarray(masses, float)
        self.com_along = np.asarray(com_along, float)
        self.com_across = np.asarray(com_across, float)
        self.inertias = np.asarray(inertias, float)
        self.stiffness = np.asarray(stiffness, float)
        self.rotor_inertia = np.asarray(rotor_inertia, float)
        self.damping = np.asarray(damping, float)
        self.link_friction = np.asarray(link_friction, float)
        self.motor_friction = np.asarray(motor_friction, float)
        self.reduction = None if reduction is None else np.asarray(reduction, float)
        self.rotor_mass = np.asarray(rotor_mass, float)
        self.n = len(self.lengths)
        self.sampling = sampling        # the file's `controller:` block (a Sampling) or None
        self._build_point_masses()

    @classmethod
    def from_yaml(cls, path):
        try:
            with open(path) as handle:
                doc = yaml.safe_load(handle)
        except OSError as exc:
            raise InputError("%s: cannot read: %s" % (path, exc))
        except yaml.YAMLError as exc:
            raise InputError("%s: YAML error: %s" % (path, exc))
        if not isinstance(doc, dict):
            raise InputError("%s: top level must be a mapping" % path)
        unknown = set(doc) - _TOP_KEYS
        if unknown:
            raise InputError("%s: unknown key(s): %s" % (path, ", ".join(sorted(unknown))))
        kind = doc.get("kind", "planar")
        if kind != "planar":
            raise InputError("%s: kind: only 'planar' is supported by the reference" % path)
        gravity = _finite(doc.get("gravity", 9.81), "%s: gravity" % path)
        links = doc.get("links")
        if not isinstance(links, list) or not links:
            raise InputError("%s: links: expected a non-empty list" % path)
        lengths, masses, along, across, inertias = [], [], [], [], []
        for i, link in enumerate(links):
            where = "%s: links[%d]" % (path, i)
            if not isinstance(link, dict):
                raise InputError("%s: expected a mapping" % where)
            unknown = set(link) - _LINK_KEYS
            if unknown:
                raise InputError("%s: unknown key(s): %s" % (where, ", ".join(sorted(unknown))))
            if "length" not in link or "mass" not in link:
                raise InputError("%s: length and mass are required" % where)
            length = _finite(link["length"], where + ".length")
            mass = _finite(link["mass"], where + ".mass")
            if length <= 0 or mass <= 0:
                raise InputError("%s: length and mass must be > 0" % where)
            com = link.get("com", None)
            if com is None:
                com_a, com_b = length / 2.0, 0.0
            elif isinstance(com, list):
                if len(com) != 2:
                    raise InputError("%s.com: expected a scalar or [along, across]" % where)
                com_a = _finite(com[0], where + ".com[0]")
                com_b = _finite(com[1], where + ".com[1]")
            else:
                com_a, com_b = _finite(com, where + ".com"), 0.0
            inertia = link.get("inertia", None)
            inertia = mass * length ** 2 / 12.0 if inertia is None else \
                _finite(inertia, where + ".inertia")
            if inertia < 0:
                raise InputError("%s.inertia: must be >= 0" % where)
            lengths.append(length)
            masses.append(mass)
            along.append(com_a)
            across.append(com_b)
            inertias.append(inertia)
        n = len(links)
        joints = doc.get("joints")
        if not isinstance(joints, dict):
            raise InputError("%s: joints: expected a mapping" % path)
        unknown = set(joints) - _JOINT_KEYS
        if unknown:
            raise InputError("%s: joints: unknown key(s): %s" % (path, ", ".join(sorted(unknown))))
        stiffness = _joint_vector(joints, "stiffness", n, path, positive=True)
        rotor_inertia = _joint_vector(joints, "rotor_inertia", n, path, positive=True)
        if stiffness is None or rotor_inertia is None:
            raise InputError("%s: joints.stiffness and joints.rotor_inertia are required" % path)
        return cls(name=doc.get("name", path), gravity=gravity, lengths=lengths, masses=masses,
                   com_along=along, com_across=across, inertias=inertias,
                   stiffness=stiffness, rotor_inertia=rotor_inertia,
                   damping=_joint_vector(joints, "damping", n, path, 0.0, nonnegative=True),
                   link_friction=_joint_vector(joints, "link_friction", n, path, 0.0,
                                               nonnegative=True),
                   motor_friction=_joint_vector(joints, "motor_friction", n, path, 0.0,
                                                nonnegative=True),
                   reduction=_joint_vector(joints, "reduction", n, path, positive=True),
                   rotor_mass=_joint_vector(joints, "rotor_mass", n, path, 0.0,
                                            nonnegative=True),
                   sampling=Sampling.from_block(doc["controller"], path)
                   if "controller" in doc else None)

    def _build_point_masses(self):
        """Collect every mass as a point on a link: (mass, link index, along, across)."""
        n = self.n
        mass, link, along, across = [], [], [], []
        for i in range(n):
            mass.append(self.masses[i])
            link.append(i)
            along.append(self.com_along[i])
            across.append(self.com_across[i])
        # Rotor mass j sits at joint j, i.e. at the distal end of link j-1; at joint 1 (the base
        # origin) it never moves and contributes nothing.
        for j in range(1, n):
            if self.rotor_mass[j] > 0:
                mass.append(self.rotor_mass[j])
                link.append(j - 1)
                along.append(self.lengths[j - 1])
                across.append(0.0)
        self._pm = np.array(mass)
        self._plink = np.array(link, dtype=int)
        self._palong = np.array(along)
        self._pacross = np.array(across)
        k = np.arange(n)
        # mask[p, k] = 1 if joint k moves point p (k <= link of p)
        self._mask = (k[None, :] <= self._plink[:, None]).astype(float)
        self._wmass2 = self._pm[:, None, None] * self._mask[:, :, None] * self._mask[:, None, :]
        self._wmass3 = (self._pm[:, None, None, None] * self._mask[:, :, None, None]
                        * self._mask[:, None, :, None] * self._mask[:, None, None, :])
        self._wgrav = self.gravity * self._pm[:, None] * self._mask
        # Constant rotational part of M: sum_i I_i 1_{<=i} 1_{<=i}^T
        ones_le = (k[None, :] <= k[:, None]).astype(float)          # row i: 1 for k <= i
        self._m_rot = np.einsum("i,ik,ij->kj", self.inertias, ones_le, ones_le)
        # Index arrays for dM[m, k, j] = X[max(k, m), j] + X[max(j, m), k]
        mm, kk, jj = np.meshgrid(k, k, k, indexing="ij")
        self._idx_a1 = np.maximum(kk, mm)
        self._idx_b1 = jj
        self._idx_a2 = np.maximum(jj, mm)
        self._idx_b2 = kk

    # ---- kinematics ---------------------------------------------------------------------
    def kinematics(self, q):
        """Joint positions o_1..o_{N+1} (N+1, 2) and mass-point positions (P, 2)."""
        phi = np.cumsum(q)
        cphi, sphi = np.cos(phi), np.sin(phi)
        origins = np.zeros((self.n + 1, 2))
        origins[1:, 0] = np.cumsum(self.lengths * cphi)
        origins[1:, 1] = np.cumsum(self.lengths * sphi)
        c, s = cphi[self._plink], sphi[self._plink]
        points = origins[self._plink].copy()
        points[:, 0] += self._palong * c - self._pacross * s
        points[:, 1] += self._palong * s + self._pacross * c
        return origins, points

    def _offsets(self, q):
        origins, points = self.kinematics(q)
        return points[:, None, :] - origins[None, : self.n, :]      # d[p, k] = p - o_k

    # ---- dynamics terms -----------------------------------------------------------------
    def potential(self, q):
        """U(q) = g0 * sum_p m_p y_p (zero at the base height)."""
        _, points = self.kinematics(q)
        return self.gravity * float(np.dot(self._pm, points[:, 1]))

    def gravity_vector(self, q):
        """g(q) = dU/dq, g_k = g0 sum_p m_p [k <= i_p] (p - o_k)_x."""
        d = self._offsets(q)
        return (self._wgrav * d[:, :, 0]).sum(axis=0)

    def mass_matrix(self, q):
        d = self._offsets(q)
        gram = np.matmul(d, d.transpose(0, 2, 1))
        return self._m_rot + (self._wmass2 * gram).sum(axis=0)

    def mass_matrix_derivative(self, q):
        """dM[m, k, j] = dM_kj / dq_m (analytic)."""
        d = self._offsets(q)
        return self._dm_from_offsets(d)

    def _dm_from_offsets(self, d):
        cross = (d[:, :, None, 0] * d[:, None, :, 1] - d[:, :, None, 1] * d[:, None, :, 0])
        terms = cross[:, self._idx_a1, self._idx_b1] + cross[:, self._idx_a2, self._idx_b2]
        return (self._wmass3 * terms).sum(axis=0)

    def dynamics_terms(self, q, qdot):
        """M(q), c(q, qdot), g(q) from a single kinematics pass."""
        n = self.n
        d = self._offsets(q)
        gram = np.matmul(d, d.transpose(0, 2, 1))
        mass = self._m_rot + (self._wmass2 * gram).sum(axis=0)
        dmass = self._dm_from_offsets(d)
        mdot = qdot @ dmass.reshape(n, n * n)
        coriolis = mdot.reshape(n, n) @ qdot - 0.5 * ((dmass @ qdot) @ qdot)
        grav = (self._wgrav * d[:, :, 0]).sum(axis=0)
        return mass, coriolis, grav


# --------------------------------------------------------------------------------------------
# Plant: elastic joints, reduced or complete model
# --------------------------------------------------------------------------------------------

class ElasticPlant:
    """State y = [q, theta, q_dot, theta_dot]; the input u is given by the caller."""

    def __init__(self, arm, model="reduced"):
        self.arm = arm
        self.n = arm.n
        self.model = model
        n = self.n
        self.K = arm.stiffness
        self.B = arm.rotor_inertia
        self.D = arm.damping
        self.Fq = arm.link_friction
        self.Fth = arm.motor_friction
        if model == "complete":
            if arm.reduction is None:
                raise InputError("--model complete needs joints.reduction in the arm file")
            red = arm.reduction
            rotor_spin = self.B / red ** 2                                # I_ri
            k = np.arange(n)
            below = (k[None, :] < k[:, None]).astype(float)              # row i: 1 for j < i
            self.M_rotor = np.einsum("i,ij,ik->jk", rotor_spin, below, below)
            self.S = (below * (self.B / red)[:, None]).T                 # S[j, i] for j < i
        elif model == "reduced":
            self.M_rotor = None
            self.S = None
        else:
            raise InputError("--model: expected reduced or complete, got '%s'" % model)
        self._block = np.zeros((2 * n, 2 * n))
        if self.S is not None:
            self._block[:n, n:] = self.S
            self._block[n:, :n] = self.S.T
            self._block[n:, n:] = np.diag(self.B)

    def accelerations(self, y, u):
        n = self.n
        q, theta, qdot, thetadot = y[:n], y[n:2 * n], y[2 * n:3 * n], y[3 * n:]
        mass, coriolis, grav = self.arm.dynamics_terms(q, qdot)
        spring = self.K * (q - theta)
        rel = self.D * (qdot - thetadot)
        rhs_q = -coriolis - grav - spring - self.Fq * qdot - rel
        rhs_th = u + spring - self.Fth * thetadot + rel
        if self.S is None:
            return np.linalg.solve(mass, rhs_q), rhs_th / self.B
        block = self._block
        block[:n, :n] = mass + self.M_rotor
        acc = np.linalg.solve(block, np.concatenate((rhs_q, rhs_th)))
        return acc[:n], acc[n:]

    def kinetic_energy(self, y):
        n = self.n
        q, qdot, thetadot = y[:n], y[2 * n:3 * n], y[3 * n:]
        mass = self.arm.mass_matrix(q)
        energy = 0.5 * qdot @ mass @ qdot + 0.5 * thetadot @ (self.B * thetadot)
        if self.S is not None:
            energy += 0.5 * qdot @ self.M_rotor @ qdot + qdot @ self.S @ thetadot
        return float(energy)

    def total_energy(self, y):
        n = self.n
        q, theta = y[:n], y[n:2 * n]
        defl = q - theta
        return self.kinetic_energy(y) + self.arm.potential(q) + 0.5 * float(defl @ (self.K * defl))

    def rest_state(self, q0):
        """At rest at q0 with theta0 = q0 + K^-1 g(q0)."""
        q0 = np.asarray(q0, float)
        theta0 = q0 + self.arm.gravity_vector(q0) / self.K
        return np.concatenate((q0, theta0, np.zeros(2 * self.n)))


# --------------------------------------------------------------------------------------------
# Controllers
# --------------------------------------------------------------------------------------------

def ramp_profile(tau):
    tau = np.clip(tau, 0.0, 1.0)
    return tau * tau * (3.0 - 2.0 * tau)


class IterativeController:
    """SPEC 2: u = (1/beta) K_P (theta_ref(t) - theta) - K_D theta_dot + u_{i-1}."""

    has_updates = True

    def __init__(self, kp, kd, beta, qd, ramp=0.0):
        self.kp_beta = np.asarray(kp, float) / beta
        self.kd = np.asarray(kd, float)
        self.qd = np.asarray(qd, float)
        self.ramp = float(ramp)
        self.u_ff = np.zeros_like(self.qd)          # u_0 = 0
        self.theta_d = self.qd.copy()               # theta_{d,0} = q_d
        self.t_start = 0.0
        self.theta_start = None

    def begin(self, t, theta):
        self.t_start = t
        self.theta_start = np.array(theta, float)

    def reference(self, t):
        """theta_ref(t), scalar t or array of times (returns (N,) or (len(t), N))."""
        if self.ramp <= 0.0:
            return self.theta_d if np.ndim(t) == 0 else np.broadcast_to(
                self.theta_d, (len(t), len(self.theta_d)))
        s = ramp_profile((np.asarray(t) - self.t_start) / self.ramp)
        return self.theta_start + np.multiply.outer(s, self.theta_d - self.theta_start)

    def torque(self, t, theta, thetadot):
        return self.kp_beta * (self.reference(t) - theta) - self.kd * thetadot + self.u_ff

    def update(self, q, theta):
        """End of iteration: u_i = (1/beta) K_P (theta_{d,i-1} - theta_i) + u_{i-1};
        theta_{d,i} = theta_i + (q_d - q_i)."""
        self.u_ff = self.kp_beta * (self.theta_d - theta) + self.u_ff
        self.theta_d = theta + (self.qd - q)

    def breakpoints(self):
        """Times inside the current iteration where the control law has a kink (ramp end)."""
        return [self.t_start + self.ramp] if self.ramp > 0.0 else []


class PDController(IterativeController):
    """Baseline PD with no compensation: u = (K_P/beta)(q_d - theta) - K_D theta_dot."""

    has_updates = False


# --------------------------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------------------------

BLOWUP = 1e4   # |q|, |theta| [rad] or their rates [rad/s] beyond this: diverged


def update_times(period, duration):
    """t = T, 2T, ... strictly before the end of the horizon."""
    times = []
    k = 1
    eps = 1e-9 * max(1.0, duration)
    while k * period < duration - eps:
        times.append(float(k * period))
        k += 1
    return times


def judge_convergence(times, errs_inf, tol, duration, period):
    """SPEC 2: within tol from t_c to the end, and the horizon reaches max(2T, 2 s) past t_c.
    Returns (converged, t_c or None)."""
    bad = np.nonzero(errs_inf > tol)[0]
    first_good = 0 if bad.size == 0 else int(bad[-1]) + 1
    if first_good < times.size:
        t_c = float(times[first_good])
        dwell = max(2.0 * period, 2.0) if period else 2.0
        if duration - t_c >= dwell - 1e-12:
            return True, t_c
    return False, None


def simulate(plant, controller, q0, duration, period=None, rtol=1e-9, atol=1e-9, tol=1e-3,
             y0=None):
    n = plant.n
    qd = controller.qd
    y = plant.rest_state(q0) if y0 is None else np.array(y0, float)

    def rhs(t, state):
        u = controller.torque(t, state[n:2 * n], state[3 * n:])
        qdd, thdd = plant.accelerations(state, u)
        return np.concatenate((state[2 * n:], qdd, thdd))

    def blowup(t, state):
        return BLOWUP - np.max(np.abs(state))
    blowup.terminal = True

    if controller.has_updates:
        if period is None or period <= 0:
            raise InputError("--period: the timer trigger needs a period T > 0")
        updates_at = update_times(period, duration)
    else:
        updates_at = []
    bounds = [0.0] + updates_at + [duration]

    times, errs_inf = [], []
    peak = np.zeros(n)
    updates = []
    diverged = False
    t_now = 0.0
    controller.begin(0.0, y[n:2 * n])

    for seg in range(len(bounds) - 1):
        t_end = bounds[seg + 1]
        cuts = [b for b in controller.breakpoints() if t_now < b < t_end] + [t_end]
        for t_cut in cuts:
            sol = solve_ivp(rhs, (t_now, t_cut), y, method="DOP853", rtol=rtol, atol=atol,
                            events=blowup)
            ts, ys = sol.t, sol.y
            finite = np.all(np.isfinite(ys), axis=0)
            if not np.all(finite):
                last = int(np.argmin(finite))
                ts, ys = ts[:last], ys[:, :last]
            if ts.size:
                u_steps = controller.torque(ts, ys[n:2 * n].T, ys[3 * n:].T)
                peak = np.maximum(peak, np.max(np.abs(u_steps), axis=0))
                times.append(ts)
                errs_inf.append(np.max(np.abs(ys[:n].T - qd), axis=1))
                y = ys[:, -1].copy()
                t_now = float(ts[-1])
            if sol.status != 0 or not np.all(finite) or ts.size == 0 or \
                    (sol.t_events[0].size > 0):
                diverged = True
                break
            t_now = t_cut
        if diverged:
            break
        if seg < len(bounds) - 2:
            # Update: q_i, theta_i are the state at this instant; error taken just before.
            q_i, th_i = y[:n].copy(), y[n:2 * n].copy()
            error = float(np.linalg.norm(qd - q_i))
            controller.update(q_i, th_i)
            controller.begin(t_now, th_i)
            u_after = controller.torque(t_now, th_i, y[3 * n:])
            peak = np.maximum(peak, np.abs(u_after))
            updates.append({"time": t_now, "q": q_i.tolist(), "theta": th_i.tolist(),
                            "u": controller.u_ff.tolist(), "theta_d": controller.theta_d.tolist(),
                            "error": error})

    times = np.concatenate(times) if times else np.array([0.0])
    errs_inf = np.concatenate(errs_inf) if errs_inf else np.array([np.inf])
    converged, t_conv = (False, None) if diverged else \
        judge_convergence(times, errs_inf, tol, duration, period)
    q_f = y[:n]
    return {
        "updates": updates,
        "final": {"time": t_now, "q": q_f.tolist(), "theta": y[n:2 * n].tolist(),
                  "error": float(np.linalg.norm(qd - q_f))},
        "converged": converged,
        "convergence_time": t_conv,
        "diverged": diverged,
        "peak_torque": peak.tolist(),
    }


# --------------------------------------------------------------------------------------------
# Digital (sampled) controller: SPEC 2 "A digital controller", docs/digital_controller.md
# --------------------------------------------------------------------------------------------

MAX_RATE = 1e6      # Hz: beyond this a loop is continuous for every purpose
MAX_DELAY = 1000    # samples: a torque 1000 samples late is a broken interface
_CONTROLLER_KEYS = {"rate", "delay", "velocity_filter", "position_noise", "quantization"}


def _check_sampling_field(field, value, where):
    """One sampling value against its range; `where` names the file field or the flag."""
    if field == "rate" and not 0.0 < value <= MAX_RATE:
        raise InputError("%s: must be in (0, 1e6] Hz" % where)
    if field == "delay" and (value != math.floor(value) or not 0 <= value <= MAX_DELAY):
        raise InputError("%s: must be a whole number of samples in [0, %d]" % (where, MAX_DELAY))
    if field == "velocity_filter" and value < 0.0:
        raise InputError("%s: must be a non-negative frequency in Hz (0: no filter)" % where)
    if field in ("position_noise", "quantization") and not 0.0 <= value < 1.0:
        raise InputError("%s: must be in [0, 1) rad" % where)
    return int(value) if field == "delay" else float(value)


class Sampling:
    """How the robot's controller samples (rate, delay, velocity filter) and what its encoders
    add (noise, resolution): plain data, from the arm file's `controller:` block and/or flags."""

    def __init__(self, rate, delay=1, velocity_filter=0.0, position_noise=0.0, quantization=0.0,
                 noise_seed=1):
        self.rate = float(rate)
        self.delay = int(delay)
        self.velocity_filter = float(velocity_filter)
        self.position_noise = float(position_noise)
        self.quantization = float(quantization)
        self.noise_seed = int(noise_seed)

    @classmethod
    def from_block(cls, block, path):
        """The arm file's `controller:` mapping (SPEC 9); `rate` is required."""
        if not isinstance(block, dict):
            raise InputError("%s: controller: expected a mapping" % path)
        unknown = set(block) - _CONTROLLER_KEYS
        if unknown:
            raise InputError("%s: controller: unknown key(s): %s"
                             % (path, ", ".join(sorted(unknown))))
        if "rate" not in block:
            raise InputError("%s: controller.rate: is required (Hz)" % path)
        values = {}
        for key, raw in block.items():
            where = "%s: controller.%s" % (path, key)
            values[key] = _check_sampling_field(key, _finite(raw, where), where)
        return cls(**values)

    def overridden(self, fields):
        """A copy with some fields replaced (flags override the file)."""
        values = dict(vars(self))
        values.update(fields)
        return Sampling(**values)

    def describe(self):
        return dict(vars(self))


class Encoders:
    """Step 1: what the controller reads, Q(x + n) per component. The noise comes from numpy's
    default_rng(seed), one (2, N) standard-normal draw per sample (theta row, then q row): runs
    are reproducible, but not bit-equal to ejtune's generator."""

    def __init__(self, n, sigma, resolution, seed):
        self.n = n
        self.sigma = float(sigma)
        self.resolution = float(resolution)
        self.rng = np.random.default_rng(seed) if self.sigma > 0.0 else None

    def read(self, q, theta):
        """(q~, theta~) from the true positions."""
        if self.rng is not None:
            noise = self.sigma * self.rng.standard_normal((2, self.n))
            theta, q = theta + noise[0], q + noise[1]
        return self._quantize(q), self._quantize(theta)

    def _quantize(self, x):
        """Q(x) = r round(x / r), halves away from zero (C's round(), not numpy's to-even)."""
        if self.resolution <= 0.0:
            return np.array(x, float)
        ratio = x / self.resolution
        return self.resolution * np.copysign(np.floor(np.abs(ratio) + 0.5), ratio)


class UpdateTrigger:
    """Step 4: when an iteration ends, judged on samples; the timer and the dwell count from
    the end of a stretched ramp, and a 1e-6 dt slack absorbs k/rate rounding."""

    def __init__(self, kind, period=None, threshold=1e-3, min_dwell=0.5):
        if kind in ("timer", "either") and (period is None or period <= 0):
            raise InputError("--period: the %s trigger needs a period T > 0" % kind)
        if kind in ("velocity", "either") and threshold <= 0:
            raise InputError("--threshold: must be > 0")
        if min_dwell < 0:
            raise InputError("--min-dwell: must be >= 0")
        self.kind = kind
        self.period = period
        self.threshold = float(threshold)
        self.min_dwell = float(min_dwell)

    def fires(self, t, t_start, stretch, velocity, dt):
        slack = 1e-6 * dt
        if self.kind != "velocity" and t >= t_start + self.period + stretch - slack:
            return True
        return self.kind != "timer" and t - t_start - stretch >= self.min_dwell - slack \
            and float(np.linalg.norm(velocity)) < self.threshold


class DigitalController:
    """Steps 2-6: the law a robot runs at every sample, from measured positions only.
    `trigger` None is the PD baseline (no updates: u = 0, theta_d = q_d throughout)."""

    def __init__(self, kp, kd, beta, qd, rate, trigger=None, ramp=0.0, ramp_speed=None,
                 torque_limit=None, velocity_filter=0.0):
        self.kp_beta = np.asarray(kp, float) / beta
        self.kd = np.asarray(kd, float)
        self.qd = np.asarray(qd, float)
        self.rate = float(rate)
        self.dt = 1.0 / self.rate
        self.trigger = trigger
        self.ramp = float(ramp)
        self.ramp_speed = None if ramp_speed is None else np.asarray(ramp_speed, float)
        self.torque_limit = None if torque_limit is None else np.asarray(torque_limit, float)
        self.gain = 1.0 - math.exp(-2.0 * math.pi * velocity_filter * self.dt) \
            if velocity_filter > 0.0 else None
        self.k = 0
        self.theta_prev = None
        self.filtered = np.zeros_like(self.qd)          # w_{-1} = 0

    def step(self, q_meas, theta_meas):
        """One sample k: (demanded c_k, saturated c^_k, whether an update happened)."""
        t = self.k / self.rate
        velocity = self._velocity(theta_meas)
        updated = False
        if self.k == 0:
            self._start(theta_meas)
        elif self.trigger is not None and self.trigger.fires(
                t, self.t_start, self.ramp_length - self.ramp, velocity, self.dt):
            self._update(t, q_meas, theta_meas)
            updated = True
        demanded = self._command(t, theta_meas, velocity)
        self.k += 1
        if self.torque_limit is None:
            return demanded, demanded, updated
        return demanded, np.clip(demanded, -self.torque_limit, self.torque_limit), updated

    def _velocity(self, theta_meas):
        """Step 2: backward difference (v_0 = 0), then the optional first-order low-pass."""
        previous = theta_meas if self.theta_prev is None else self.theta_prev
        self.theta_prev = theta_meas
        raw = (theta_meas - previous) / self.dt
        if self.gain is None:
            return raw
        self.filtered = self.filtered + self.gain * (raw - self.filtered)
        return self.filtered

    def _ramp_for(self, delta):
        """S_i = max(S, 1.5 max_j |delta_j| / V_j), S alone without a speed limit."""
        if self.ramp_speed is None:
            return self.ramp
        return max(self.ramp, 1.5 * float(np.max(np.abs(delta) / self.ramp_speed)))

    def _begin(self, t, theta_meas):
        self.t_start = t
        self.theta_start = theta_meas
        self.ramp_length = self._ramp_for(self.theta_d - theta_meas)

    def _start(self, theta_meas):
        """Step 3: u_0 = 0, theta_{d,0} = q_d, the first iteration starts at t = 0."""
        self.u_ff = np.zeros_like(self.qd)
        self.theta_d = self.qd.copy()
        self._begin(0.0, theta_meas)

    def _update(self, t, q_meas, theta_meas):
        """Step 5, on the measured values."""
        self.u_ff = self.u_ff + self.kp_beta * (self.theta_d - theta_meas)
        self.theta_d = theta_meas + (self.qd - q_meas)
        self._begin(t, theta_meas)

    def _command(self, t, theta_meas, velocity):
        """Step 6: the cubic ramp evaluated at the sample instant, then the PD plus u_{i-1}."""
        if self.ramp_length > 0.0:
            tau = min(max((t - self.t_start) / self.ramp_length, 0.0), 1.0)
            s = 3.0 * tau * tau - 2.0 * tau * tau * tau
        else:
            s = 1.0
        reference = self.theta_start + s * (self.theta_d - self.theta_start)
        return self.kp_beta * (reference - theta_meas) - self.kd * velocity + self.u_ff


def held_derivative(plant, state, u):
    n = plant.n
    qdd, thdd = plant.accelerations(state, u)
    return np.concatenate((state[2 * n:], qdd, thdd))


def fastest_rate(plant, configs):
    """Largest |eigenvalue| of the plant linearised at rest (holding torque g(q)) over a few
    configurations: between samples the torque is constant, so the controller's gains do not
    enter, and this bounds the step an explicit integrator can take."""
    n, h, rates = plant.n, 1e-6, []
    for q in configs:
        y = plant.rest_state(q)
        u = plant.arm.gravity_vector(np.asarray(q, float))
        jac = np.empty((4 * n, 4 * n))
        for j in range(4 * n):
            e = np.zeros(4 * n)
            e[j] = h
            jac[:, j] = (held_derivative(plant, y + e, u)
                         - held_derivative(plant, y - e, u)) / (2 * h)
        rates.append(float(np.max(np.abs(np.linalg.eigvals(jac)))))
    return max(rates)


class HeldTorqueIntegrator:
    """Step 8: the plant over [t_k, t_{k+1}] under a constant torque, restarted at every sample.
    'rk4': classical Runge-Kutta, `substeps` equal steps per interval (fast: no per-call set-up);
    'dop853': scipy's solve_ivp over each interval at rtol/atol (slow, the accuracy yardstick)."""

    def __init__(self, plant, method="rk4", substeps=1, rtol=1e-9, atol=1e-9):
        self.plant = plant
        self.method = method
        self.substeps = int(substeps)
        self.rtol, self.atol = rtol, atol

    @staticmethod
    def auto_substeps(plant, dt, configs, step_rate=0.25):
        """Substeps keeping |lambda|_max h <= step_rate, |lambda|_max from the linearisation over
        configs (RK4 is stable to 2.8 on the imaginary axis; its local error goes as
        (|lambda| h)^5 / 120). Against DOP853 at 1e-9 per interval, seed arm at 1 kHz: 2e-11
        relative on the update errors (high K, 2 substeps), 1e-9 (medium K, 1 substep)."""
        return max(1, int(math.ceil(fastest_rate(plant, configs) * dt / step_rate)))

    def advance(self, y, u, t0, t1):
        if self.method == "dop853":
            sol = solve_ivp(lambda t, s: held_derivative(self.plant, s, u), (t0, t1), y,
                            method="DOP853", rtol=self.rtol, atol=self.atol)
            return sol.y[:, -1] if sol.status == 0 else np.full_like(y, np.nan)
        f, plant = held_derivative, self.plant
        h = (t1 - t0) / self.substeps
        for _ in range(self.substeps):
            k1 = f(plant, y, u)
            k2 = f(plant, y + 0.5 * h * k1, u)
            k3 = f(plant, y + 0.5 * h * k2, u)
            k4 = f(plant, y + h * k3, u)
            y = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return y


def sample_count(duration, rate):
    """Samples t_k = k/rate strictly before the end of the horizon (as update_times)."""
    eps = 1e-9 * max(1.0, duration)
    count = int(math.floor(duration * rate)) + 1
    while count > 0 and (count - 1) / rate >= duration - eps:
        count -= 1
    return count


class TorquePipeline:
    """Step 7: the torque applied on [t_k, t_{k+1}) is the one computed d samples earlier; the
    pipeline starts full of the first command, so the delay acts on changes only."""

    def __init__(self, delay):
        self.delay = delay
        self.queue = None

    def push(self, command):
        if self.queue is None:
            self.queue = [command] * self.delay
        self.queue.append(command)
        return self.queue.pop(0)


def simulate_sampled(plant, law, encoders, integrator, q0, duration, delay, tol=1e-3,
                     period=None):
    """Steps 1-9 around the controller: measure, command, delay, hold, integrate, record."""
    n, qd, rate = plant.n, law.qd, law.rate
    y = plant.rest_state(q0)
    count = sample_count(duration, rate)
    times, errs_inf = np.empty(count + 1), np.empty(count + 1)
    pipeline = TorquePipeline(delay)
    peak, peak_demanded, saturated = np.zeros(n), np.zeros(n), np.zeros(n)
    updates, diverged, t_now, filled = [], False, 0.0, 0
    for k in range(count):
        t_k = k / rate
        times[k], errs_inf[k] = t_k, np.max(np.abs(y[:n] - qd))
        filled = k + 1
        demanded, applied, updated = law.step(*encoders.read(y[:n], y[n:2 * n]))
        if updated:
            updates.append(_sampled_record(t_k, y, law))
        demanded, applied = pipeline.push((demanded, applied))
        t_next = min((k + 1) / rate, duration)
        peak = np.maximum(peak, np.abs(applied))
        peak_demanded = np.maximum(peak_demanded, np.abs(demanded))
        saturated += (t_next - t_k) * (np.abs(demanded) > np.abs(applied))
        y_next = integrator.advance(y, applied, t_k, t_next)
        if not np.all(np.isfinite(y_next)) or np.max(np.abs(y_next)) > BLOWUP:
            diverged = True
            break
        y, t_now = y_next, t_next
    if not diverged:
        times[filled], errs_inf[filled] = t_now, np.max(np.abs(y[:n] - qd))
        filled += 1
    converged, t_conv = (False, None) if diverged else \
        judge_convergence(times[:filled], errs_inf[:filled], tol, duration, period)
    return {
        "updates": updates,
        "final": {"time": t_now, "q": y[:n].tolist(), "theta": y[n:2 * n].tolist(),
                  "error": float(np.linalg.norm(qd - y[:n]))},
        "converged": converged,
        "convergence_time": t_conv,
        "diverged": diverged,
        "peak_torque": peak.tolist(),
        "peak_demanded_torque": peak_demanded.tolist(),
        "saturated_time": saturated.tolist(),
    }


def _sampled_record(t_k, y, law):
    """Step 9: an update reported with the plant's true state and the new u_i, theta_{d,i}."""
    n = len(law.qd)
    return {"time": t_k, "q": y[:n].tolist(), "theta": y[n:2 * n].tolist(),
            "u": law.u_ff.tolist(), "theta_d": law.theta_d.tolist(),
            "error": float(np.linalg.norm(law.qd - y[:n]))}


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------

def build_parser():
    parser = argparse.ArgumentParser(
        description="Independent SciPy reference for `ejtune simulate` (planar arms).")
    parser.add_argument("arm", help="arm YAML file (SPEC 9, kind planar)")
    parser.add_argument("--kp", required=True)
    parser.add_argument("--kd", required=True)
    parser.add_argument("--beta", required=True)
    parser.add_argument("--q0", required=True)
    parser.add_argument("--qd", required=True)
    parser.add_argument("--period", default=None, help="timer trigger period T [s]")
    parser.add_argument("--duration", required=True)
    parser.add_argument("--model", default="reduced", choices=["reduced", "complete"])
    parser.add_argument("--controller", default="iterative", choices=["iterative", "pd"])
    parser.add_argument("--trigger", default="timer", choices=["timer", "velocity", "either"],
                        help="velocity and either: sampled mode only (continuous: timer)")
    parser.add_argument("--threshold", default=None,
                        help="velocity trigger on ||theta_dot estimate|| [rad/s] (default 1e-3)")
    parser.add_argument("--min-dwell", default=None,
                        help="shortest iteration for velocity/either [s] (default 0.5)")
    parser.add_argument("--ramp", default="0")
    parser.add_argument("--ramp-speed", default=None,
                        help="speed-limited ramp V1,..,VN [rad/s] (sampled mode only)")
    parser.add_argument("--torque-limit", default=None,
                        help="clamp the sampled command to L1,..,LN [Nm] (sampled mode only)")
    parser.add_argument("--stiffness", default=None, help="override the arm file's K")
    parser.add_argument("--tol", default="1e-3")
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--atol", type=float, default=1e-9)
    parser.add_argument("--json", action="store_true", help="accepted for symmetry; always JSON")
    digital = parser.add_argument_group(
        "digital controller (docs/digital_controller.md; flags override the arm's controller:)")
    digital.add_argument("--control-rate", default=None, help="Hz (0: the continuous law)")
    digital.add_argument("--delay", default=None, help="samples (default 1 with a rate)")
    digital.add_argument("--velocity-filter", default=None, help="low-pass cutoff Hz (0: none)")
    digital.add_argument("--position-noise", default=None, help="sigma on theta and q [rad]")
    digital.add_argument("--quantization", default=None, help="encoder resolution [rad]")
    digital.add_argument("--noise-seed", type=int, default=None, help="numpy RNG seed (1)")
    digital.add_argument("--continuous", action="store_true", help="ignore the arm's controller:")
    digital.add_argument("--sample-integrator", default=None, choices=["rk4", "dop853"],
                         help="between samples: fixed-step RK4 (default) or solve_ivp DOP853")
    digital.add_argument("--substeps", type=int, default=None,
                         help="RK4 steps per sample interval (default: from the fastest mode)")
    return parser


_SAMPLING_FLAGS = (("rate", "control_rate"), ("delay", "delay"),
                   ("velocity_filter", "velocity_filter"), ("position_noise", "position_noise"),
                   ("quantization", "quantization"), ("noise_seed", "noise_seed"))
_SAMPLED_ONLY = ("threshold", "min_dwell", "ramp_speed", "torque_limit", "sample_integrator",
                 "substeps")


def _flag(dest):
    return "--" + dest.replace("_", "-")


def _sampling_flags(args):
    """The sampling fields given as flags, each checked against its range (rate 0 allowed)."""
    given = {}
    for field, dest in _SAMPLING_FLAGS:
        raw = getattr(args, dest)
        if raw is None:
            continue
        if field == "noise_seed":
            if raw < 0:
                raise InputError("--noise-seed: must be >= 0")
            given[field] = raw
            continue
        value = parse_scalar(raw)
        given[field] = 0.0 if field == "rate" and value == 0 else \
            _check_sampling_field(field, value, _flag(dest))
    return given


def resolve_sampling(args, arm):
    """The sampling in force (None: the continuous law): the arm file's block, each flag
    overriding its field; sampled-only flags without a rate are refused, not ignored."""
    given = _sampling_flags(args)
    if args.continuous and given.get("rate", 0.0) > 0:
        raise InputError("--continuous: cannot be combined with --control-rate > 0")
    base = None if args.continuous else arm.sampling
    rate = given.get("rate", base.rate if base is not None else 0.0)
    if rate > 0:
        return (base if base is not None else Sampling(rate)).overridden(given)
    extra = [dest for field, dest in _SAMPLING_FLAGS if field != "rate" and field in given]
    extra += [dest for dest in _SAMPLED_ONLY if getattr(args, dest) is not None]
    if args.trigger != "timer":
        extra.append("trigger")
    if extra:
        raise InputError("%s: sampled mode only (give --control-rate or an arm file "
                         "controller: block); the continuous law has the timer trigger only"
                         % _flag(extra[0]))
    return None


def _optional_limits(text, n, name):
    if text is None:
        return None
    values = parse_vector(text, n, name)
    if np.any(values <= 0):
        raise InputError("--%s: values must be > 0" % name)
    return values


def run_sampled(args, plant, sampling, kp, kd, beta, q0, qd, duration, period, ramp, tol):
    """Sampled mode: the digital controller, its encoders and the held-torque integrator."""
    n = plant.n
    trigger = None
    if args.controller == "iterative":
        trigger = UpdateTrigger(args.trigger, period,
                                1e-3 if args.threshold is None else parse_scalar(args.threshold),
                                0.5 if args.min_dwell is None else parse_scalar(args.min_dwell))
    law = DigitalController(kp, kd, beta, qd, sampling.rate, trigger, ramp=ramp,
                            ramp_speed=_optional_limits(args.ramp_speed, n, "ramp-speed"),
                            torque_limit=_optional_limits(args.torque_limit, n, "torque-limit"),
                            velocity_filter=sampling.velocity_filter)
    encoders = Encoders(n, sampling.position_noise, sampling.quantization, sampling.noise_seed)
    method = args.sample_integrator or "rk4"
    substeps = args.substeps
    if substeps is not None and substeps < 1:
        raise InputError("--substeps: must be >= 1")
    if method == "rk4" and substeps is None:
        configs = [q0, qd] + list(np.random.default_rng(0).uniform(-np.pi, np.pi, (8, n)))
        substeps = HeldTorqueIntegrator.auto_substeps(plant, 1.0 / sampling.rate, configs)
    integrator = HeldTorqueIntegrator(plant, method, substeps or 1, args.rtol, args.atol)
    result = simulate_sampled(plant, law, encoders, integrator, q0, duration, sampling.delay,
                              tol=tol, period=period if trigger is not None else None)
    result["sampling"] = dict(sampling.describe(), samples=sample_count(duration, sampling.rate),
                              integrator=method, substeps=substeps if method == "rk4" else None)
    return result


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        arm = PlanarArm.from_yaml(args.arm)
        n = arm.n
        if args.stiffness is not None:
            stiffness = parse_vector(args.stiffness, n, "stiffness")
            if np.any(stiffness <= 0):
                raise InputError("--stiffness: values must be > 0")
            arm.stiffness = stiffness
        kp = parse_vector(args.kp, n, "kp")
        kd = parse_vector(args.kd, n, "kd")
        beta = parse_scalar(args.beta)
        if beta <= 0:
            raise InputError("--beta: must be > 0")
        q0 = parse_vector(args.q0, n, "q0")
        qd = parse_vector(args.qd, n, "qd")
        duration = parse_scalar(args.duration)
        if duration <= 0:
            raise InputError("--duration: must be > 0")
        period = None if args.period is None else parse_scalar(args.period)
        ramp = parse_scalar(args.ramp)
        if ramp < 0:
            raise InputError("--ramp: must be >= 0")
        tol = parse_scalar(args.tol)
        sampling = resolve_sampling(args, arm)
        plant = ElasticPlant(arm, args.model)
        if sampling is not None:
            result = run_sampled(args, plant, sampling, kp, kd, beta, q0, qd, duration, period,
                                 ramp, tol)
        else:
            cls = IterativeController if args.controller == "iterative" else PDController
            controller = cls(kp, kd, beta, qd, ramp=ramp)
            result = simulate(plant, controller, q0, duration, period=period,
                              rtol=args.rtol, atol=args.atol, tol=tol)
    except InputError as exc:
        print("elastic_arm.py: error: %s" % exc, file=sys.stderr)
        return 2
    json.dump(result, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
