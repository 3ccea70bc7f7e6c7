// mujoco_elastic: an independent reference simulator of the iterative gravity-learning scheme
// (ejtune SPEC §1, §2) on spatial (URDF) arms, with MuJoCo as the rigid-body engine.
//
// Independence from ejtune: nothing of ejtune is linked or included. MuJoCo reads the URDF itself
// (mj_loadXML), its composite-rigid-body algorithm gives M(q) (mj_crb, expanded by mj_fullM) and
// its recursive Newton–Euler gives c(q, q̇) + g(q) (mj_rne with zero acceleration, i.e. qfrc_bias).
// MuJoCo's own stepping, constraints, contacts, joint limits, passive forces, armature, damping and
// friction loss are not used: the imported values are zeroed and checked. The elastic drive, the
// controller, the integrator (an adaptive Dormand–Prince 5(4) written out below, landing exactly on
// every update instant, ramp end and dwell end, and restarting there; the velocity trigger's
// crossing and every switch of the torque saturation are located on the step's Hermite
// interpolant and the step redone to them) and the bookkeeping of SPEC §2 are this file's.
//
// Model (reduced, SPEC §1), state y = [q, θ, q̇, θ̇]:
//   M(q) q̈ = −(c + g) − K(q − θ) − F_q q̇ − D(q̇ − θ̇)
//   B θ̈    = sat(u) − K(θ − q) − F_θ θ̇ − D(θ̇ − q̇),      sat(u) = clamp(u, −L, L)
// Controller (SPEC §2), iteration i:
//   u(t) = (1/β) K_P (θ_ref(t) − θ) − K_D θ̇ + u_{i−1},  θ_ref from θ at the iteration start to
//   θ_{d,i−1} along 3τ² − 2τ³ over S_i = max(S, 1.5 max_j |Δ_j| / V_j) seconds (a step if S_i = 0);
//   at its end: u_i = (1/β) K_P (θ_{d,i−1} − θ_i) + u_{i−1},  θ_{d,i} = θ_i + (q_d − q_i).
// Digital controller (--control-rate > 0; SPEC §2, the exact law in docs/digital_controller.md,
// written out here from that page): at t_k = k/rate the controller reads θ̃, q̃ (true value plus
// Gaussian noise, then rounded to the encoder resolution), estimates θ̇ as (θ̃_k − θ̃_{k−1})/Δt,
// optionally low-passed, runs the trigger and the update above on θ̃, q̃ and that estimate (the
// ramp evaluated at t_k), clamps the command to ±L there, and the interface applies the command of
// sample k − d (the first one while k < d), held constant until t_{k+1}. Between samples the plant
// sees a constant torque: the integrator lands on every sample and restarts there, with no event to
// locate inside a step. Updates are recorded with the true q(t_k), θ(t_k); convergence is judged on
// the true q. The noise is std::mt19937_64 with std::normal_distribution: reproducible for a seed
// and a standard library, not the same draws as ejtune's.
//
// Usage: mujoco_elastic --urdf FILE --stiffness K.. --rotor-inertia B.. --kp .. --kd .. --beta b
//          --q0 .. --qd .. --duration S [--period T] [--trigger timer|velocity|either]
//          [--threshold thr] [--min-dwell s] [--ramp S] [--ramp-speed V..] [--torque-limit L..]
//          [--damping D..] [--link-friction F..] [--motor-friction F..] [--gravity g] [--tol e]
//          [--rtol r (1e-11)] [--atol a (1e-11)] [--max-step h (0.01 s)] [--max-steps N]
//          [--control-rate HZ (0: continuous) [--delay N (1)] [--velocity-filter HZ (0: none)]
//           [--quantization R (0: none)] [--position-noise SIGMA (0: none)] [--noise-seed S (1)]]
//        mujoco_elastic --urdf FILE --info [--gravity g]
//        mujoco_elastic --urdf FILE --eval "q;q;..." [--eval-qdot "v;v;..."] [--gravity g]
// Vectors are comma separated, accept `pi` expressions (e.g. -pi/2), one value is broadcast.
// Defaults as ejtune: trigger timer, T 3 s, thr 1e-3 rad/s, dwell 0.5 s, ramp 0, tol 1e-3 rad,
// gravity 9.81 along −z, no torque limit. Arm and gains YAML files: bench/reference/mujoco_reference.py.
// --info: joints in MuJoCo's order, bodies after fusing, what the import set and was zeroed;
// --eval: M(q), g(q) and c + g at the given configurations and velocities.
// Sampled runs add "sampling": {rate, period, delay, velocity_filter, quantization, position_noise,
// noise_seed, samples} and, per update, "estimated_speed" (‖ŵ_k‖₂, what the velocity trigger read;
// "motor_speed" stays the true ‖θ̇‖₂). The peaks and the time saturated are those of the applied
// (held) commands; the digital-controller flags without a rate are refused, not ignored.
// Output: one JSON object on stdout; diagnostics on stderr. Exit 0 on a result (converged or not,
// diverged or not), 2 on bad input, 1 on an internal error.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Vec = std::vector<double>;
const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Numbers: a tiny recursive-descent parser for +, -, *, /, parentheses, `pi` and `e`.
// ---------------------------------------------------------------------------------------------
class Expression {
 public:
  explicit Expression(const std::string& text) : s_(text) {}
  double parse() {
    double v = sum();
    skip();
    if (p_ != s_.size()) fail();
    if (!std::isfinite(v)) throw InputError("non-finite number '" + s_ + "'");
    return v;
  }

 private:
  void skip() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  [[noreturn]] void fail() { throw InputError("cannot parse number '" + s_ + "'"); }
  double sum() {
    double v = product();
    for (;;) {
      skip();
      if (p_ < s_.size() && s_[p_] == '+') { ++p_; v += product(); }
      else if (p_ < s_.size() && s_[p_] == '-') { ++p_; v -= product(); }
      else return v;
    }
  }
  double product() {
    double v = unary();
    for (;;) {
      skip();
      if (p_ < s_.size() && s_[p_] == '*') { ++p_; v *= unary(); }
      else if (p_ < s_.size() && s_[p_] == '/') { ++p_; v /= unary(); }
      else return v;
    }
  }
  double unary() {
    skip();
    if (p_ < s_.size() && s_[p_] == '-') { ++p_; return -unary(); }
    if (p_ < s_.size() && s_[p_] == '+') { ++p_; return unary(); }
    return atom();
  }
  double atom() {
    skip();
    if (p_ >= s_.size()) fail();
    if (s_[p_] == '(') {
      ++p_;
      double v = sum();
      skip();
      if (p_ >= s_.size() || s_[p_] != ')') fail();
      ++p_;
      return v;
    }
    if (std::isalpha(static_cast<unsigned char>(s_[p_]))) {
      size_t q = p_;
      while (q < s_.size() && std::isalpha(static_cast<unsigned char>(s_[q]))) ++q;
      std::string name = s_.substr(p_, q - p_);
      for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      p_ = q;
      if (name == "pi") return M_PI;
      if (name == "e") return M_E;
      if (name == "inf") return kInf;
      fail();
    }
    const char* begin = s_.c_str() + p_;
    char* end = nullptr;
    double v = std::strtod(begin, &end);
    if (end == begin) fail();
    p_ += static_cast<size_t>(end - begin);
    return v;
  }
  std::string s_;
  size_t p_ = 0;
};

double parseScalar(const std::string& text, const std::string& flag) {
  try {
    return Expression(text).parse();
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.what());
  }
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (;;) {
    size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return parts;
}

Vec parseVector(const std::string& text, int n, const std::string& flag) {
  Vec v;
  for (const auto& item : split(text, ',')) v.push_back(parseScalar(item, flag));
  if (v.size() == 1 && n > 1) v.assign(n, v[0]);
  if (static_cast<int>(v.size()) != n)
    throw InputError(flag + ": expected " + std::to_string(n) + " values (or 1), got " + std::to_string(v.size()));
  return v;
}

// ---------------------------------------------------------------------------------------------
// JSON output
// ---------------------------------------------------------------------------------------------
std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
std::string arr(const Vec& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}
std::string str(const std::string& t) {
  std::string s = "\"";
  for (char c : t) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

// ---------------------------------------------------------------------------------------------
// The rigid arm, as MuJoCo sees it
// ---------------------------------------------------------------------------------------------
class RigidArm {
 public:
  RigidArm(const std::string& urdf, double gravity) {
    char error[1000] = "";
    m_ = mj_loadXML(urdf.c_str(), nullptr, error, sizeof error);
    if (!m_) throw InputError(urdf + ": MuJoCo cannot load it: " + error);
    if (error[0]) std::fprintf(stderr, "mujoco_elastic: MuJoCo warning: %s\n", error);
    n_ = m_->nv;
    if (m_->nq != n_ || m_->njnt != n_ || n_ == 0)
      throw InputError(urdf + ": expected only hinge joints (nq = nv = njnt > 0), got nq " +
                       std::to_string(m_->nq) + ", nv " + std::to_string(m_->nv) + ", njnt " +
                       std::to_string(m_->njnt));
    for (int j = 0; j < n_; ++j) {
      if (m_->jnt_type[j] != mjJNT_HINGE)
        throw InputError(urdf + ": joint " + jointName(j) + " is not a hinge (revolute/continuous)");
      if (m_->jnt_qposadr[j] != j || m_->jnt_dofadr[j] != j)
        throw InputError(urdf + ": unexpected qpos/dof layout at joint " + jointName(j));
    }
    // What the import brought along that the elastic model must not see: record it, zero it.
    for (int j = 0; j < n_; ++j) {
      imported_.limited += m_->jnt_limited[j] ? 1 : 0;
      imported_.stiffness = std::max(imported_.stiffness, std::abs(m_->jnt_stiffness[j]));
      imported_.damping = std::max(imported_.damping, std::abs(m_->dof_damping[j]));
      imported_.frictionloss = std::max(imported_.frictionloss, std::abs(m_->dof_frictionloss[j]));
      imported_.armature = std::max(imported_.armature, std::abs(m_->dof_armature[j]));
      imported_.qpos0 = std::max(imported_.qpos0, std::abs(m_->qpos0[j]));
      m_->jnt_limited[j] = 0;
      m_->jnt_stiffness[j] = 0;
      m_->dof_damping[j] = 0;
      m_->dof_frictionloss[j] = 0;
      m_->dof_armature[j] = 0;
    }
    if (imported_.qpos0 != 0.0) throw InputError(urdf + ": MuJoCo set a non-zero reference pose qpos0");
    m_->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT |
                            mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_ACTUATION | mjDSBL_CLAMPCTRL;
    m_->opt.gravity[0] = 0.0;
    m_->opt.gravity[1] = 0.0;
    m_->opt.gravity[2] = -gravity;
    if (m_->nu != 0 || m_->neq != 0 || m_->ntendon != 0)
      throw InputError(urdf + ": the import produced actuators, equalities or tendons");
    d_ = mj_makeData(m_);
    if (!d_) throw std::runtime_error("mj_makeData failed");
    full_.assign(static_cast<size_t>(n_) * n_, 0.0);
  }
  ~RigidArm() {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  RigidArm(const RigidArm&) = delete;
  RigidArm& operator=(const RigidArm&) = delete;

  int dof() const { return n_; }
  std::string jointName(int j) const { return m_->names + m_->name_jntadr[j]; }
  std::string bodyName(int b) const { return m_->names + m_->name_bodyadr[b]; }
  int bodies() const { return m_->nbody; }
  double bodyMass(int b) const { return m_->body_mass[b]; }

  /// M(q) (row-major n×n) and c(q, q̇) + g(q): MuJoCo's CRB and RNE (zero acceleration), nothing more.
  void evaluate(const double* q, const double* qdot, double* mass, double* bias) {
    for (int j = 0; j < n_; ++j) {
      d_->qpos[j] = q[j];
      d_->qvel[j] = qdot[j];
    }
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    mj_crb(m_, d_);
    mj_fullM(m_, mass, d_->qM);
    mj_comVel(m_, d_);
    mj_rne(m_, d_, 0, bias);
  }
  void gravity(const double* q, double* g) {
    Vec zero(n_, 0.0);
    evaluate(q, zero.data(), full_.data(), g);
  }

  /// After zeroing, nothing of the import's joint data may be left (checked, not assumed).
  std::string importReport() const {
    for (int j = 0; j < n_; ++j)
      if (m_->jnt_limited[j] || m_->jnt_stiffness[j] != 0 || m_->dof_damping[j] != 0 ||
          m_->dof_frictionloss[j] != 0 || m_->dof_armature[j] != 0)
        throw std::runtime_error("joint data still set after zeroing");
    return "{\"limited_joints\": " + std::to_string(imported_.limited) + ", \"max_stiffness\": " +
           num(imported_.stiffness) + ", \"max_damping\": " + num(imported_.damping) +
           ", \"max_frictionloss\": " + num(imported_.frictionloss) + ", \"max_armature\": " +
           num(imported_.armature) + ", \"zeroed\": true}";
  }

 private:
  struct Imported {
    int limited = 0;
    double stiffness = 0, damping = 0, frictionloss = 0, armature = 0, qpos0 = 0;
  } imported_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int n_ = 0;
  Vec full_;
};

// Cholesky solve of the SPD n×n system A x = b (A row-major, overwritten).
bool choleskySolve(int n, double* a, double* b) {
  for (int j = 0; j < n; ++j) {
    double s = a[j * n + j];
    for (int k = 0; k < j; ++k) s -= a[j * n + k] * a[j * n + k];
    if (!(s > 0.0)) return false;
    const double ljj = std::sqrt(s);
    a[j * n + j] = ljj;
    for (int i = j + 1; i < n; ++i) {
      double t = a[i * n + j];
      for (int k = 0; k < j; ++k) t -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = t / ljj;
    }
  }
  for (int i = 0; i < n; ++i) {  // L z = b
    double t = b[i];
    for (int k = 0; k < i; ++k) t -= a[i * n + k] * b[k];
    b[i] = t / a[i * n + i];
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ x = z
    double t = b[i];
    for (int k = i + 1; k < n; ++k) t -= a[k * n + i] * b[k];
    b[i] = t / a[i * n + i];
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------------------------
enum class Trigger { timer, velocity, either };

struct Options {
  std::string urdf;
  double gravity = 9.81;
  Vec K, B, D, Fq, Fth;
  Vec kp, kd;
  double beta = kNaN;
  Vec q0, qd;
  Trigger trigger = Trigger::timer;
  double period = 3.0, threshold = 1e-3, min_dwell = 0.5;
  double ramp = 0.0;
  Vec ramp_speed;    // empty: no speed limit on the ramp
  Vec torque_limit;  // empty: no saturation
  double duration = kNaN, tol = 1e-3;
  double rtol = 1e-11, atol = 1e-11, max_step = 1e-2;
  long max_steps = 50000000;
  // The digital controller (docs/digital_controller.md); rate 0: the continuous law above.
  double rate = 0.0;                  // Hz
  int delay = 1;                      // samples between a measurement and its torque
  double velocity_filter = 0.0;       // Hz, first-order low-pass on the backward difference (0: none)
  double quantization = 0.0;          // rad, encoder resolution (0: none)
  double position_noise = 0.0;        // rad, standard deviation on θ and q (0: none)
  unsigned long long noise_seed = 1;  // std::mt19937_64: reproducible, not ejtune's noise
  bool sampled() const { return rate > 0.0; }
};

// ---------------------------------------------------------------------------------------------
// The iterative controller of SPEC §2
// ---------------------------------------------------------------------------------------------
class Controller {
 public:
  Controller(const Options& o) : o_(o), n_(static_cast<int>(o.qd.size())) {
    kpb_.resize(n_);
    for (int j = 0; j < n_; ++j) kpb_[j] = o.kp[j] / o.beta;
  }
  void start(double t, const double* theta) {
    u_ff_.assign(n_, 0.0);  // u_0 = 0
    theta_d_ = o_.qd;       // θ_{d,0} = q_d
    begin(t, theta);
  }
  /// The end of an iteration at time t with link/motor positions q, θ.
  void update(double t, const double* q, const double* theta) {
    for (int j = 0; j < n_; ++j) {
      u_ff_[j] += kpb_[j] * (theta_d_[j] - theta[j]);
      theta_d_[j] = theta[j] + (o_.qd[j] - q[j]);
    }
    begin(t, theta);
  }
  void torque(double t, const double* theta, const double* thetadot, double* u) const {
    double shape = 1.0;
    if (ramp_len_ > 0.0) {
      const double tau = std::clamp((t - t_start_) / ramp_len_, 0.0, 1.0);
      shape = tau * tau * (3.0 - 2.0 * tau);
    }
    for (int j = 0; j < n_; ++j) {
      const double ref = theta_start_[j] + shape * (theta_d_[j] - theta_start_[j]);
      u[j] = kpb_[j] * (ref - theta[j]) - o_.kd[j] * thetadot[j] + u_ff_[j];
    }
  }
  double rampEnd() const { return ramp_len_ > 0.0 ? t_start_ + ramp_len_ : -kInf; }
  double rampLength() const { return ramp_len_; }
  const Vec& feedForward() const { return u_ff_; }
  const Vec& motorReference() const { return theta_d_; }

 private:
  void begin(double t, const double* theta) {
    t_start_ = t;
    theta_start_.assign(theta, theta + n_);
    ramp_len_ = o_.ramp;
    if (!o_.ramp_speed.empty())  // S_i = max(S, 1.5 max_j |θ_{d,i,j} − θ_{i,j}| / V_j)
      for (int j = 0; j < n_; ++j)
        ramp_len_ = std::max(ramp_len_, 1.5 * std::abs(theta_d_[j] - theta_start_[j]) / o_.ramp_speed[j]);
  }
  const Options& o_;
  int n_;
  Vec kpb_, u_ff_, theta_d_, theta_start_;
  double t_start_ = 0.0, ramp_len_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// The digital controller's sensors and interface (docs/digital_controller.md, steps 1, 2, 7)
// ---------------------------------------------------------------------------------------------
/// Step 1: what the encoders report, θ̃ = Q(θ + n): Gaussian noise first, then the rounding to the
/// resolution r, Q(x) = r · round(x / r). Without noise no number is drawn at all.
class Encoders {
 public:
  explicit Encoders(const Options& o) : o_(o), rng_(o.noise_seed) {}
  void read(const double* x, int n, double* out) {
    for (int j = 0; j < n; ++j) {
      double v = x[j];
      if (o_.position_noise > 0.0) v += o_.position_noise * normal_(rng_);
      if (o_.quantization > 0.0) v = o_.quantization * std::round(v / o_.quantization);
      out[j] = v;
    }
  }

 private:
  const Options& o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// Step 2: the motor velocity as the backward difference of the measured θ̃, optionally through
/// the first-order low-pass w_k = w_{k−1} + a (v_k − w_{k−1}), a = 1 − exp(−2π f_c Δt), w_{−1} = 0.
class VelocityEstimator {
 public:
  VelocityEstimator(const Options& o, int n)
      : dt_(1.0 / o.rate), filtered_(o.velocity_filter > 0.0),
        a_(filtered_ ? 1.0 - std::exp(-2.0 * M_PI * o.velocity_filter * dt_) : 1.0), prev_(n), w_(n, 0.0) {}
  /// k = 0: θ̃_{−1} = θ̃_0, so v_0 = 0 (and w_0 = 0).
  void start(const Vec& theta, Vec& estimate) {
    prev_ = theta;
    next(theta, estimate);
  }
  void next(const Vec& theta, Vec& estimate) {
    for (size_t j = 0; j < prev_.size(); ++j) {
      const double v = (theta[j] - prev_[j]) / dt_;
      w_[j] += a_ * (v - w_[j]);
      estimate[j] = filtered_ ? w_[j] : v;  // f_c = 0: v itself, not w + (v − w) rounded
    }
    prev_ = theta;
  }

 private:
  double dt_;
  bool filtered_;
  double a_;
  Vec prev_, w_;
};

/// A command as issued at a sample: demanded c_k and saturated ĉ_k = clamp(c_k, −L, L).
struct Command {
  Vec demanded, applied;
};

/// Step 7: the torque interface, d samples late. It starts full of the first command, so the
/// delay acts on changes only (there is no torque before the controller's first sample).
class Pipeline {
 public:
  Pipeline(int delay, const Command& first) : queue_(static_cast<size_t>(delay), first) {}
  /// Issue c_k; returns what is applied on [t_k, t_{k+1}): c_{k−d} (c_0 while k < d).
  Command push(const Command& c) {
    queue_.push_back(c);
    Command out = std::move(queue_.front());
    queue_.pop_front();
    return out;
  }

 private:
  std::deque<Command> queue_;
};

// ---------------------------------------------------------------------------------------------
// The closed loop: right-hand side
// ---------------------------------------------------------------------------------------------
class ClosedLoop {
 public:
  ClosedLoop(RigidArm& arm, const Options& o, Controller& c)
      : arm_(arm), o_(o), c_(c), n_(arm.dof()), mass_(static_cast<size_t>(n_) * n_), bias_(n_), rhs_(n_) {}

  int dim() const { return 4 * n_; }

  /// Demanded (unsaturated) and applied torque at (t, y).
  void torques(double t, const double* y, double* demanded, double* applied) const {
    c_.torque(t, y + n_, y + 3 * n_, demanded);
    for (int j = 0; j < n_; ++j)
      applied[j] = o_.torque_limit.empty() ? demanded[j]
                                           : std::clamp(demanded[j], -o_.torque_limit[j], o_.torque_limit[j]);
  }

  void derivative(double t, const double* y, double* dy) {
    Vec demanded(n_), applied(n_);
    torques(t, y, demanded.data(), applied.data());
    plant(y, applied.data(), dy);
  }

  /// The elastic arm alone under the motor torque `applied` (the sampled mode holds it).
  void plant(const double* y, const double* applied, double* dy) {
    ++evaluations;
    const double *q = y, *theta = y + n_, *qdot = y + 2 * n_, *thetadot = y + 3 * n_;
    arm_.evaluate(q, qdot, mass_.data(), bias_.data());
    for (int j = 0; j < n_; ++j) {
      const double spring = o_.K[j] * (q[j] - theta[j]);
      const double rel = o_.D[j] * (qdot[j] - thetadot[j]);
      rhs_[j] = -bias_[j] - spring - o_.Fq[j] * qdot[j] - rel;
      dy[j] = qdot[j];
      dy[n_ + j] = thetadot[j];
      dy[3 * n_ + j] = (applied[j] + spring - o_.Fth[j] * thetadot[j] + rel) / o_.B[j];
    }
    if (!choleskySolve(n_, mass_.data(), rhs_.data())) {
      for (int j = 0; j < n_; ++j) dy[2 * n_ + j] = kNaN;
      return;
    }
    for (int j = 0; j < n_; ++j) dy[2 * n_ + j] = rhs_[j];
  }

  long evaluations = 0;

 private:
  RigidArm& arm_;
  const Options& o_;
  Controller& c_;
  int n_;
  Vec mass_, bias_, rhs_;
};

// ---------------------------------------------------------------------------------------------
// Dormand–Prince 5(4), FSAL, written out (Dormand & Prince 1980; Hairer, Nørsett, Wanner I, II.5)
// ---------------------------------------------------------------------------------------------
class DormandPrince {
 public:
  explicit DormandPrince(int dim) : dim_(dim), k_(7, Vec(dim)), tmp_(dim), err_(dim) {}

  /// One step of size h from (t, y) with f0 = f(t, y): y1, f1 = f(t + h, y1), returns the scaled
  /// error norm (≤ 1 accepted).
  template <class F>
  double step(F&& f, double t, const Vec& y, const Vec& f0, double h, double rtol, double atol, Vec& y1, Vec& f1) {
    static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static const double a21 = 1.0 / 5;
    static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
    static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
    static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                        a65 = -5103.0 / 18656;
    static const double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
    // e = b(5th order) − b̂(4th order)
    static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                        e6 = 22.0 / 525, e7 = -1.0 / 40;
    Vec &k2 = k_[1], &k3 = k_[2], &k4 = k_[3], &k5 = k_[4], &k6 = k_[5];
    const Vec& k1 = f0;
    for (int i = 0; i < dim_; ++i) tmp_[i] = y[i] + h * a21 * k1[i];
    f(t + c2 * h, tmp_.data(), k2.data());
    for (int i = 0; i < dim_; ++i) tmp_[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    f(t + c3 * h, tmp_.data(), k3.data());
    for (int i = 0; i < dim_; ++i) tmp_[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    f(t + c4 * h, tmp_.data(), k4.data());
    for (int i = 0; i < dim_; ++i) tmp_[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    f(t + c5 * h, tmp_.data(), k5.data());
    for (int i = 0; i < dim_; ++i)
      tmp_[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    f(t + h, tmp_.data(), k6.data());
    for (int i = 0; i < dim_; ++i)
      y1[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    f(t + h, y1.data(), f1.data());
    double sum = 0.0;
    for (int i = 0; i < dim_; ++i) {
      const double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * f1[i]);
      const double scale = atol + rtol * std::max(std::abs(y[i]), std::abs(y1[i]));
      sum += (e / scale) * (e / scale);
    }
    const double norm = std::sqrt(sum / dim_);
    return std::isfinite(norm) ? norm : kInf;
  }

 private:
  int dim_;
  std::vector<Vec> k_;
  Vec tmp_, err_;
};

/// Cubic Hermite interpolation of one component over [t0, t0 + h] at fraction s.
double hermite(double y0, double f0, double y1, double f1, double h, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * f0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * h * f1;
}

/// Smallest s in (0, 1] where fn(s) ≤ 0 given fn(0) > 0 and fn(1) ≤ 0 (bisection: robust).
template <class F>
double firstRoot(F&& fn) {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (fn(mid) <= 0.0) hi = mid;
    else lo = mid;
  }
  return hi;
}

// ---------------------------------------------------------------------------------------------
// A run of the iterative scheme
// ---------------------------------------------------------------------------------------------
struct Update {
  double time, error, ramp, motor_speed;
  double estimated_speed = kNaN;  // ‖ŵ_k‖₂, the sampled mode's velocity estimate at the update
  Vec q, theta, u, theta_d;
};

struct Result {
  std::vector<Update> updates;
  double final_time = 0;
  Vec final_q, final_theta;
  double final_error = kNaN;
  bool converged = false, diverged = false;
  double convergence_time = kNaN, convergence_time_sampled = kNaN, divergence_time = kNaN;
  std::string divergence_reason, stop_reason;
  Vec peak_demanded, peak_applied, peak_speed, peak_spring, saturated_time, peak_motor_speed;
  long steps = 0, rejected = 0, evaluations = 0, samples = 0;
  double min_step = kInf, max_step_taken = 0;
};

class Simulation {
 public:
  Simulation(RigidArm& arm, const Options& o) : arm_(arm), o_(o), n_(arm.dof()), ctrl_(o), loop_(arm, o, ctrl_) {}

  Result run() { return o_.sampled() ? runSampled() : runContinuous(); }

 private:
  /// Where ‖q − q_d‖∞ ≤ tol was entered last (NaN: outside now); `sampled`: at a step end.
  struct Band {
    double since = kNaN, sampled = kNaN;
  };

  /// The continuous-time law: u(t) evaluated inside the integrator, events located in the steps.
  Result runContinuous() {
    const int n = n_, dim = 4 * n;
    Result r = fresh();
    Vec y = restState();
    double t = 0.0;
    ctrl_.start(t, y.data() + n);
    auto f = [&](double tt, const double* yy, double* dd) { loop_.derivative(tt, yy, dd); };
    Vec f0(dim), y1(dim), f1(dim);
    f(t, y.data(), f0.data());
    Vec dem(n), app(n), dem1(n), app1(n), demi(n), appi(n), yi(dim);
    loop_.torques(t, y.data(), dem.data(), app.data());
    observePeaks(r, y, dem, app);
    Band band = startBand(y);

    const bool timer = o_.trigger != Trigger::velocity, velocity = o_.trigger != Trigger::timer;
    double iteration_start = 0.0;
    // SPEC §2's speed-limited ramp: an iteration whose ramp is stretched past S lasts longer by
    // as much (the timer and the minimum dwell count from the end of the stretch).
    double stretch = std::max(0.0, ctrl_.rampLength() - o_.ramp);
    double next_timer = timer ? o_.period + stretch : kInf;
    const double eps = 1e-12 * std::max(1.0, o_.duration);
    DormandPrince dp(dim);
    double h = std::min({1e-4, o_.max_step, o_.duration});

    while (t < o_.duration - eps) {
      if (r.steps >= o_.max_steps) {
        r.stop_reason = "step budget exhausted";
        break;
      }
      // Next instant the integration must land on exactly: horizon, timer, ramp end, dwell end.
      double target = std::min(o_.duration, next_timer);
      const double ramp_end = ctrl_.rampEnd();
      if (ramp_end > t + eps) target = std::min(target, ramp_end);
      const double dwell_end = iteration_start + stretch + o_.min_dwell;
      if (velocity && dwell_end > t + eps) target = std::min(target, dwell_end);
      double step = std::min({h, o_.max_step, target - t});
      bool lands = step >= target - t - eps;
      if (!lands && target - t - step < 1e-3 * step) {  // do not leave a sliver before the target
        step = target - t;
        lands = true;
      }
      const double err = dp.step(f, t, y, f0, step, o_.rtol, o_.atol, y1, f1);
      if (!(err <= 1.0)) {
        ++r.rejected;
        h = step * std::clamp(0.9 * std::pow(std::isfinite(err) ? err : 1e10, -0.2), 0.1, 0.9);
        if (h < 1e-14 * std::max(1.0, t)) {
          fail(r, t, "step size underflow");
          break;
        }
        continue;
      }
      double t1 = lands ? target : t + step;
      // Events inside the step, located on the cubic Hermite interpolant of the step and the step
      // redone to the first of them: the velocity trigger (‖θ̇‖₂ drops below thr once the minimum
      // dwell has passed) and a switch of the torque saturation of any joint (the right-hand side
      // has a kink there; stepping over it would cost the integrator its order).
      double s_event = 1.0;
      bool velocity_event = false;
      if (velocity && t1 >= iteration_start + stretch + o_.min_dwell - eps && motorSpeed(y1.data()) < o_.threshold) {
        velocity_event = true;
        if (t >= iteration_start + stretch + o_.min_dwell - eps && motorSpeed(y.data()) >= o_.threshold)
          s_event = firstRoot([&](double frac) {
            interpolate(y, f0, y1, f1, step, frac, yi);
            return motorSpeed(yi.data()) - o_.threshold;
          });
      }
      if (!o_.torque_limit.empty()) {
        loop_.torques(t1, y1.data(), dem1.data(), app1.data());
        if (saturationPattern(dem) != saturationPattern(dem1)) {
          const auto start = saturationPattern(dem);
          const double s_sat = firstRoot([&](double frac) {
            interpolate(y, f0, y1, f1, step, frac, yi);
            loop_.torques(t + frac * step, yi.data(), demi.data(), appi.data());
            return saturationPattern(demi) != start ? -1.0 : 1.0;
          });
          if (s_sat < s_event) {
            s_event = s_sat;
            velocity_event = false;  // looked at again from the switch on
          }
        }
      }
      if (s_event < 1.0 - 1e-12 && s_event * step > 1e-12 * std::max(1.0, t)) {
        const double hs = s_event * step;
        const double err2 = dp.step(f, t, y, f0, hs, o_.rtol, o_.atol, y1, f1);
        if (!(err2 <= 1.0)) {  // a shorter step than an accepted one: not expected, be safe
          ++r.rejected;
          h = hs * 0.5;
          continue;
        }
        step = hs;
        t1 = t + hs;
        lands = true;  // shortened: keep the step size suggestion of the full step
      }
      if (velocity_event) velocity_fired_ = true;
      // Accepted step [t, t1].
      ++r.steps;
      r.min_step = std::min(r.min_step, step);
      r.max_step_taken = std::max(r.max_step_taken, step);
      if (!finiteState(y1)) {
        fail(r, t1, "non-finite state");
        break;
      }
      loop_.torques(t1, y1.data(), dem1.data(), app1.data());
      accumulateSaturation(r, dem, dem1, step);
      observePeaks(r, y1, dem1, app1);
      if (runaway(y1)) {
        y = y1;
        t = t1;
        fail(r, t1, "state beyond 1e4 (rad, rad/s)");
        break;
      }
      trackBand(band, t, step, t1, y, f0, y1, f1);
      // Step-size control for the next step (not shortened by a landing).
      const double grow = err > 0 ? std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0) : 5.0;
      const bool shortened = lands || velocity_fired_;
      h = shortened ? std::max(h, step * grow) : step * grow;
      t = t1;
      y.swap(y1);
      f0.swap(f1);
      dem.swap(dem1);
      app.swap(app1);

      if (t >= o_.duration - eps) break;
      const bool timer_fired = timer && std::abs(t - next_timer) <= eps;
      if (timer_fired || velocity_fired_) {
        velocity_fired_ = false;
        Update u = observed(t, y);
        ctrl_.update(t, y.data(), y.data() + n);
        record(r, std::move(u));
        iteration_start = t;
        stretch = std::max(0.0, ctrl_.rampLength() - o_.ramp);
        next_timer = timer ? t + o_.period + stretch : kInf;
        // Restart: the control law changed (a jump without a ramp), the FSAL derivative is stale.
        f(t, y.data(), f0.data());
        loop_.torques(t, y.data(), dem.data(), app.data());
        observePeaks(r, y, dem, app);
      }
    }
    finish(r, t, y, band);
    return r;
  }

  /// The digital controller (docs/digital_controller.md): the law runs at the samples t_k = k/rate
  /// on measured values; between samples the held torque is constant, so the plant is a smooth ODE
  /// there and the integrator restarts at every sample (no event inside a step to locate).
  Result runSampled() {
    const int n = n_;
    Result r = fresh();
    Vec y = restState();
    Encoders encoders(o_);
    VelocityEstimator estimator(o_, n);
    Vec q_m(n), theta_m(n), w(n);
    measure(encoders, y, q_m, theta_m);
    estimator.start(theta_m, w);
    ctrl_.start(0.0, theta_m.data());  // step 3: u_0 = 0, θ_{d,0} = q_d, θ_s = θ̃_0
    double iteration_start = 0.0, stretch = std::max(0.0, ctrl_.rampLength() - o_.ramp);
    Command c = command(0.0, theta_m, w);
    Pipeline pipeline(o_.delay, c);
    Command held = pipeline.push(c);
    observePeaks(r, y, held.demanded, held.applied);
    Band band = startBand(y);
    double t = 0.0, h = std::min({1e-4, o_.max_step, o_.duration, 1.0 / o_.rate});
    const double eps = 1e-12 * std::max(1.0, o_.duration);
    r.samples = 1;
    for (long k = 1;; ++k, ++r.samples) {
      // t_k = k/rate, not a sum of steps: hold() lands on it exactly.
      if (!hold(r, band, t, y, std::min(o_.duration, static_cast<double>(k) / o_.rate), held, h) ||
          t >= o_.duration - eps)
        break;
      measure(encoders, y, q_m, theta_m);
      estimator.next(theta_m, w);
      if (fires(t, iteration_start, stretch, w)) {  // steps 4, 5
        Update u = observed(t, y);
        ctrl_.update(t, q_m.data(), theta_m.data());
        u.estimated_speed = norm(w);
        record(r, std::move(u));
        iteration_start = t;
        stretch = std::max(0.0, ctrl_.rampLength() - o_.ramp);
      }
      held = pipeline.push(command(t, theta_m, w));
    }
    finish(r, t, y, band);
    return r;
  }
  /// Step 1 on the true state y: q̃ and θ̃.
  void measure(Encoders& encoders, const Vec& y, Vec& q_m, Vec& theta_m) const {
    encoders.read(y.data(), n_, q_m.data());
    encoders.read(y.data() + n_, n_, theta_m.data());
  }
  /// Step 4 at t_k (k ≥ 1): the timer and the dwell count from the end of a stretched ramp; the
  /// 10⁻⁶ Δt slack keeps a sample that is due by the arithmetic from missing it by a rounding.
  bool fires(double t, double iteration_start, double stretch, const Vec& w) const {
    const double slack = 1e-6 / o_.rate;
    const bool timer = o_.trigger != Trigger::velocity && t >= iteration_start + o_.period + stretch - slack;
    const bool velocity = o_.trigger != Trigger::timer && t - iteration_start - stretch >= o_.min_dwell - slack &&
                          norm(w) < o_.threshold;
    return timer || velocity;
  }
  /// Step 6: the law of the continuous controller evaluated on θ̃_k and ŵ_k, then the clamp.
  Command command(double t, const Vec& theta_m, const Vec& w) const {
    Command c{Vec(n_), Vec(n_)};
    ctrl_.torque(t, theta_m.data(), w.data(), c.demanded.data());
    for (int j = 0; j < n_; ++j)
      c.applied[j] = o_.torque_limit.empty() ? c.demanded[j]
                                             : std::clamp(c.demanded[j], -o_.torque_limit[j], o_.torque_limit[j]);
    return c;
  }
  /// Step 8: the plant from (t, y) to t_end under the held torque, adaptive Dormand–Prince landing
  /// on t_end. Restarts: the derivative at t is computed afresh (the torque just jumped). False if
  /// the run ended (diverged, step budget).
  bool hold(Result& r, Band& band, double& t, Vec& y, double t_end, const Command& held, double& h) {
    const int dim = 4 * n_;
    auto f = [&](double, const double* yy, double* dd) { loop_.plant(yy, held.applied.data(), dd); };
    Vec f0(dim), y1(dim), f1(dim);
    f(t, y.data(), f0.data());
    const double eps = 1e-12 * std::max(1.0, o_.duration);
    while (t < t_end - eps) {
      if (r.steps >= o_.max_steps) {
        r.stop_reason = "step budget exhausted";
        return false;
      }
      double step = std::min({h, o_.max_step, t_end - t});
      bool lands = step >= t_end - t - eps;
      if (!lands && t_end - t - step < 1e-3 * step) {  // do not leave a sliver before the sample
        step = t_end - t;
        lands = true;
      }
      const double err = dp_.step(f, t, y, f0, step, o_.rtol, o_.atol, y1, f1);
      if (!(err <= 1.0)) {
        ++r.rejected;
        h = step * std::clamp(0.9 * std::pow(std::isfinite(err) ? err : 1e10, -0.2), 0.1, 0.9);
        if (h < 1e-14 * std::max(1.0, t)) {
          fail(r, t, "step size underflow");
          return false;
        }
        continue;
      }
      const double t1 = lands ? t_end : t + step;
      ++r.steps;
      r.min_step = std::min(r.min_step, step);
      r.max_step_taken = std::max(r.max_step_taken, step);
      if (!finiteState(y1)) {
        fail(r, t1, "non-finite state");
        return false;
      }
      observePeaks(r, y1, held.demanded, held.applied);
      accumulateSaturation(r, held.demanded, held.demanded, step);
      if (runaway(y1)) {
        y = y1;
        t = t1;
        fail(r, t1, "state beyond 1e4 (rad, rad/s)");
        return false;
      }
      trackBand(band, t, step, t1, y, f0, y1, f1);
      // Step-size control: a step cut short by the sample keeps the suggestion it had.
      const double grow = err > 0 ? std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0) : 5.0;
      h = step < h ? std::max(h, step * grow) : step * grow;
      t = t1;
      y.swap(y1);
      f0.swap(f1);
    }
    return true;
  }
  static double norm(const Vec& v) {
    double s = 0.0;
    for (double x : v) s += x * x;
    return std::sqrt(s);
  }
  Result fresh() const {
    Result r;
    r.peak_demanded.assign(n_, 0);
    r.peak_applied.assign(n_, 0);
    r.peak_speed.assign(n_, 0);
    r.peak_motor_speed.assign(n_, 0);
    r.peak_spring.assign(n_, 0);
    r.saturated_time.assign(n_, 0);
    return r;
  }
  /// At rest at q0 with θ0 = q0 + K⁻¹ g(q0).
  Vec restState() {
    Vec y(4 * n_, 0.0), g(n_);
    arm_.gravity(o_.q0.data(), g.data());
    for (int j = 0; j < n_; ++j) {
      y[j] = o_.q0[j];
      y[n_ + j] = o_.q0[j] + g[j] / o_.K[j];
    }
    return y;
  }
  Band startBand(const Vec& y) const {
    Band b;
    if (errInf(y) <= o_.tol) b.since = b.sampled = 0.0;
    return b;
  }
  /// The band ‖q − q_d‖∞ ≤ tol after the step [t, t1]: entering it inside the step is located on the
  /// Hermite interpolant.
  void trackBand(Band& b, double t, double step, double t1, const Vec& y, const Vec& f0, const Vec& y1,
                 const Vec& f1) const {
    if (errInf(y1) > o_.tol) {
      b.since = b.sampled = kNaN;
    } else if (std::isnan(b.since)) {
      b.sampled = t1;
      const double s = firstRoot([&](double frac) {
        double e = 0.0;
        for (int j = 0; j < n_; ++j)
          e = std::max(e, std::abs(hermite(y[j], f0[j], y1[j], f1[j], step, frac) - o_.qd[j]));
        return e - o_.tol;
      });
      b.since = t + s * step;
    }
  }
  /// An update's record from the true state (taken before the controller learns).
  Update observed(double t, const Vec& y) const {
    Update u;
    u.time = t;
    u.q.assign(y.begin(), y.begin() + n_);
    u.theta.assign(y.begin() + n_, y.begin() + 2 * n_);
    u.error = qError(y);
    u.motor_speed = motorSpeed(y.data());
    return u;
  }
  /// ... completed with what the controller has just learned.
  void record(Result& r, Update u) const {
    u.u = ctrl_.feedForward();
    u.theta_d = ctrl_.motorReference();
    u.ramp = ctrl_.rampLength();
    r.updates.push_back(std::move(u));
  }
  double qError(const Vec& y) const {
    double e2 = 0.0;
    for (int j = 0; j < n_; ++j) e2 += (o_.qd[j] - y[j]) * (o_.qd[j] - y[j]);
    return std::sqrt(e2);
  }
  void finish(Result& r, double t, const Vec& y, const Band& band) const {
    const double eps = 1e-12 * std::max(1.0, o_.duration);
    r.final_time = t;
    r.final_q.assign(y.begin(), y.begin() + n_);
    r.final_theta.assign(y.begin() + n_, y.begin() + 2 * n_);
    r.final_error = qError(y);
    // SPEC §2: in the band from t_c to the end, the horizon reaching max(2T, 2 s) past t_c
    // (velocity trigger: the minimum dwell stands for T, as in ejtune).
    const bool timer = o_.trigger != Trigger::velocity;
    const double window = std::max(2.0, 2.0 * (timer ? o_.period : o_.min_dwell));
    if (!r.diverged && r.stop_reason.empty() && !std::isnan(band.since) && t >= o_.duration - eps &&
        o_.duration - band.since >= window - eps) {
      r.converged = true;
      r.convergence_time = band.since;
      r.convergence_time_sampled = band.sampled;
    }
    r.evaluations = loop_.evaluations;
  }
  /// The state at fraction s of the step [t, t + h] on the cubic Hermite interpolant.
  void interpolate(const Vec& y0, const Vec& f0, const Vec& y1, const Vec& f1, double h, double s, Vec& out) const {
    for (size_t i = 0; i < y0.size(); ++i) out[i] = hermite(y0[i], f0[i], y1[i], f1[i], h, s);
  }
  /// Which joints demand more than their torque limit.
  std::vector<bool> saturationPattern(const Vec& demanded) const {
    std::vector<bool> p(n_, false);
    if (!o_.torque_limit.empty())
      for (int j = 0; j < n_; ++j) p[j] = std::abs(demanded[j]) > o_.torque_limit[j];
    return p;
  }
  double errInf(const Vec& y) const {
    double e = 0.0;
    for (int j = 0; j < n_; ++j) e = std::max(e, std::abs(y[j] - o_.qd[j]));
    return e;
  }
  double motorSpeed(const double* y) const {
    double s = 0.0;
    for (int j = 3 * n_; j < 4 * n_; ++j) s += y[j] * y[j];
    return std::sqrt(s);
  }
  bool finiteState(const Vec& y) const {
    for (double v : y)
      if (!std::isfinite(v)) return false;
    return true;
  }
  bool runaway(const Vec& y) const {
    for (double v : y)
      if (std::abs(v) > 1e4) return true;
    return false;
  }
  void fail(Result& r, double t, const char* why) {
    r.diverged = true;
    r.divergence_time = t;
    r.divergence_reason = why;
  }
  void observePeaks(Result& r, const Vec& y, const Vec& dem, const Vec& app) const {
    for (int j = 0; j < n_; ++j) {
      r.peak_demanded[j] = std::max(r.peak_demanded[j], std::abs(dem[j]));
      r.peak_applied[j] = std::max(r.peak_applied[j], std::abs(app[j]));
      r.peak_speed[j] = std::max(r.peak_speed[j], std::abs(y[2 * n_ + j]));
      r.peak_motor_speed[j] = std::max(r.peak_motor_speed[j], std::abs(y[3 * n_ + j]));
      r.peak_spring[j] = std::max(r.peak_spring[j], std::abs(o_.K[j] * (y[n_ + j] - y[j])));
    }
  }
  // Time with |u_demanded| > L over a step, the excess interpolated linearly between its ends.
  void accumulateSaturation(Result& r, const Vec& dem0, const Vec& dem1, double h) const {
    if (o_.torque_limit.empty()) return;
    for (int j = 0; j < n_; ++j) {
      const double a = std::abs(dem0[j]) - o_.torque_limit[j], b = std::abs(dem1[j]) - o_.torque_limit[j];
      if (a > 0 && b > 0) r.saturated_time[j] += h;
      else if (a > 0 || b > 0) r.saturated_time[j] += h * std::max(a, b) / (std::abs(a) + std::abs(b));
    }
  }

  RigidArm& arm_;
  const Options& o_;
  int n_;
  Controller ctrl_;
  ClosedLoop loop_;
  DormandPrince dp_{4 * n_};
  bool velocity_fired_ = false;
};

// ---------------------------------------------------------------------------------------------
// Command line
// ---------------------------------------------------------------------------------------------
std::string jointsJson(const RigidArm& arm) {
  std::string s = "[";
  for (int j = 0; j < arm.dof(); ++j) s += (j ? ", " : "") + str(arm.jointName(j));
  return s + "]";
}

std::string bodiesJson(const RigidArm& arm) {
  std::string s = "[";
  for (int b = 0; b < arm.bodies(); ++b)
    s += std::string(b ? ", " : "") + "{\"name\": " + str(arm.bodyName(b)) + ", \"mass\": " + num(arm.bodyMass(b)) + "}";
  return s + "]";
}

int usage(const char* why) {
  std::fprintf(stderr, "mujoco_elastic: error: %s\n(see the comment at the top of bench/reference/mujoco_elastic.cpp)\n", why);
  return 2;
}

/// A whole number in [lo, hi] (a seed, a count of samples).
double wholeNumber(double x, double lo, double hi, const std::string& flag) {
  if (!(x >= lo && x <= hi) || x != std::floor(x))
    throw InputError(flag + ": must be a whole number in [" + num(lo) + ", " + num(hi) + "]");
  return x;
}

/// The digital controller's flags (docs/digital_controller.md; domains as ejtune's arm file).
/// Without a rate they would be ignored silently, so they are refused.
void readSampling(const std::map<std::string, std::string>& flags, Options& o) {
  auto has = [&](const char* k) { return flags.count(k) > 0; };
  auto scalar = [&](const char* k) { return parseScalar(flags.at(k), std::string("--") + k); };
  if (has("control-rate")) o.rate = scalar("control-rate");
  if (!(o.rate >= 0.0 && o.rate <= 1e6)) throw InputError("--control-rate: must be in [0, 1e6] Hz (0: continuous)");
  if (!o.sampled()) {
    for (const char* k : {"delay", "velocity-filter", "quantization", "position-noise", "noise-seed"})
      if (has(k)) throw InputError(std::string("--") + k + ": needs --control-rate > 0");
    return;
  }
  if (has("delay")) o.delay = static_cast<int>(wholeNumber(scalar("delay"), 0, 1000, "--delay"));
  if (has("velocity-filter")) o.velocity_filter = scalar("velocity-filter");
  if (has("quantization")) o.quantization = scalar("quantization");
  if (has("position-noise")) o.position_noise = scalar("position-noise");
  if (has("noise-seed"))
    o.noise_seed = static_cast<unsigned long long>(wholeNumber(scalar("noise-seed"), 0, 9007199254740992.0, "--noise-seed"));
  if (!(o.velocity_filter >= 0.0)) throw InputError("--velocity-filter: must be >= 0 Hz (0: none)");
  if (!(o.quantization >= 0.0 && o.quantization < 1.0)) throw InputError("--quantization: must be in [0, 1) rad");
  if (!(o.position_noise >= 0.0 && o.position_noise < 1.0)) throw InputError("--position-noise: must be in [0, 1) rad");
}

std::string samplingJson(const Options& o, const Result& r) {
  return "{\"rate\": " + num(o.rate) + ", \"period\": " + num(1.0 / o.rate) + ", \"delay\": " +
         std::to_string(o.delay) + ", \"velocity_filter\": " + num(o.velocity_filter) + ", \"quantization\": " +
         num(o.quantization) + ", \"position_noise\": " + num(o.position_noise) + ", \"noise_seed\": " +
         std::to_string(o.noise_seed) + ", \"samples\": " + std::to_string(r.samples) + "}";
}

int realMain(int argc, char** argv) {
  std::map<std::string, std::string> flags;
  bool info = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) throw InputError("unexpected argument '" + a + "'");
    if (a == "--info") {
      info = true;
      continue;
    }
    if (a == "--json") continue;  // always JSON
    std::string key = a, value;
    const size_t eq = a.find('=');
    if (eq != std::string::npos) {
      key = a.substr(0, eq);
      value = a.substr(eq + 1);
    } else {
      if (i + 1 >= argc) throw InputError(a + ": needs a value");
      value = argv[++i];
    }
    flags[key.substr(2)] = value;
  }
  static const char* known[] = {"urdf", "gravity", "stiffness", "rotor-inertia", "damping", "link-friction",
                                "motor-friction", "kp", "kd", "beta", "q0", "qd", "trigger", "period",
                                "threshold", "min-dwell", "ramp", "ramp-speed", "torque-limit", "duration",
                                "tol", "rtol", "atol", "max-step", "max-steps", "eval", "eval-qdot",
                                "control-rate", "delay", "velocity-filter", "quantization", "position-noise",
                                "noise-seed"};
  for (const auto& [k, v] : flags)
    if (std::find_if(std::begin(known), std::end(known), [&](const char* s) { return k == s; }) == std::end(known))
      throw InputError("unknown flag --" + k);
  auto has = [&](const char* k) { return flags.count(k) > 0; };
  auto scalar = [&](const char* k) { return parseScalar(flags.at(k), std::string("--") + k); };
  if (!has("urdf")) throw InputError("--urdf is required");

  Options o;
  o.urdf = flags["urdf"];
  if (has("gravity")) o.gravity = scalar("gravity");
  RigidArm arm(o.urdf, o.gravity);
  const int n = arm.dof();
  std::fprintf(stderr, "mujoco_elastic: %s: %d joints in MuJoCo's order:", o.urdf.c_str(), n);
  for (int j = 0; j < n; ++j) std::fprintf(stderr, " %s", arm.jointName(j).c_str());
  std::fprintf(stderr, "; %d bodies (world included)\n", arm.bodies());

  if (info) {
    std::printf("{\"joints\": %s, \"bodies\": %s, \"import\": %s}\n", jointsJson(arm).c_str(),
                bodiesJson(arm).c_str(), arm.importReport().c_str());
    return 0;
  }
  if (has("eval")) {
    const auto qs = split(flags["eval"], ';');
    std::vector<std::string> vs;
    if (has("eval-qdot")) vs = split(flags["eval-qdot"], ';');
    if (!vs.empty() && vs.size() != qs.size()) throw InputError("--eval-qdot: one velocity per configuration");
    std::string out = "{\"joints\": " + jointsJson(arm) + ", \"import\": " + arm.importReport() + ", \"evaluations\": [";
    Vec mass(static_cast<size_t>(n) * n), bias(n), g(n), zero(n, 0.0);
    for (size_t k = 0; k < qs.size(); ++k) {
      const Vec q = parseVector(qs[k], n, "--eval");
      const Vec v = vs.empty() ? zero : parseVector(vs[k], n, "--eval-qdot");
      arm.gravity(q.data(), g.data());
      arm.evaluate(q.data(), v.data(), mass.data(), bias.data());
      out += std::string(k ? ", " : "") + "{\"q\": " + arr(q) + ", \"qdot\": " + arr(v) + ", \"M\": [";
      for (int i = 0; i < n; ++i) out += (i ? ", " : "") + arr(Vec(mass.begin() + i * n, mass.begin() + (i + 1) * n));
      out += "], \"g\": " + arr(g) + ", \"bias\": " + arr(bias) + "}";
    }
    std::printf("%s]}\n", out.c_str());
    return 0;
  }

  for (const char* k : {"stiffness", "rotor-inertia", "kp", "kd", "beta", "q0", "qd", "duration"})
    if (!has(k)) throw InputError(std::string("--") + k + " is required");
  auto vec = [&](const char* k) { return parseVector(flags.at(k), n, std::string("--") + k); };
  auto vecOr = [&](const char* k, double dflt) { return has(k) ? vec(k) : Vec(n, dflt); };
  o.K = vec("stiffness");
  o.B = vec("rotor-inertia");
  o.D = vecOr("damping", 0.0);
  o.Fq = vecOr("link-friction", 0.0);
  o.Fth = vecOr("motor-friction", 0.0);
  o.kp = vec("kp");
  o.kd = vec("kd");
  o.beta = scalar("beta");
  o.q0 = vec("q0");
  o.qd = vec("qd");
  o.duration = scalar("duration");
  if (has("trigger")) {
    const std::string k = flags["trigger"];
    if (k == "timer") o.trigger = Trigger::timer;
    else if (k == "velocity") o.trigger = Trigger::velocity;
    else if (k == "either") o.trigger = Trigger::either;
    else throw InputError("--trigger: expected timer, velocity or either");
  }
  if (has("period")) o.period = scalar("period");
  if (has("threshold")) o.threshold = scalar("threshold");
  if (has("min-dwell")) o.min_dwell = scalar("min-dwell");
  if (has("ramp")) o.ramp = scalar("ramp");
  if (has("ramp-speed")) o.ramp_speed = vec("ramp-speed");
  if (has("torque-limit")) o.torque_limit = vec("torque-limit");
  if (has("tol")) o.tol = scalar("tol");
  if (has("rtol")) o.rtol = scalar("rtol");
  if (has("atol")) o.atol = scalar("atol");
  if (has("max-step")) o.max_step = scalar("max-step");
  if (has("max-steps")) o.max_steps = static_cast<long>(scalar("max-steps"));
  readSampling(flags, o);
  auto positive = [](const Vec& v, const char* what) {
    for (double x : v)
      if (!(x > 0)) throw InputError(std::string(what) + ": values must be > 0");
  };
  auto nonnegative = [](const Vec& v, const char* what) {
    for (double x : v)
      if (!(x >= 0)) throw InputError(std::string(what) + ": values must be >= 0");
  };
  positive(o.K, "--stiffness");
  positive(o.B, "--rotor-inertia");
  nonnegative(o.D, "--damping");
  nonnegative(o.Fq, "--link-friction");
  nonnegative(o.Fth, "--motor-friction");
  nonnegative(o.kd, "--kd");
  positive(o.ramp_speed, "--ramp-speed");
  positive(o.torque_limit, "--torque-limit");
  if (!(o.beta > 0)) throw InputError("--beta: must be > 0");
  if (!(o.duration > 0)) throw InputError("--duration: must be > 0");
  if (o.trigger != Trigger::velocity && !(o.period > 0)) throw InputError("--period: must be > 0");
  if (!(o.threshold > 0)) throw InputError("--threshold: must be > 0");
  if (!(o.min_dwell >= 0)) throw InputError("--min-dwell: must be >= 0");
  if (!(o.ramp >= 0)) throw InputError("--ramp: must be >= 0");
  if (!(o.tol > 0) || !(o.rtol > 0) || !(o.atol > 0) || !(o.max_step > 0))
    throw InputError("--tol, --rtol, --atol, --max-step: must be > 0");

  Simulation sim(arm, o);
  const Result r = sim.run();
  std::string out = "{\"simulator\": \"mujoco_elastic (MuJoCo " + std::to_string(mj_version()) +
                    ", Dormand-Prince 5(4))\", \"joints\": " + jointsJson(arm) + ", \"import\": " + arm.importReport() +
                    ", \"updates\": [";
  for (size_t k = 0; k < r.updates.size(); ++k) {
    const Update& u = r.updates[k];
    out += std::string(k ? ", " : "") + "{\"time\": " + num(u.time) + ", \"q\": " + arr(u.q) + ", \"theta\": " +
           arr(u.theta) + ", \"u\": " + arr(u.u) + ", \"theta_d\": " + arr(u.theta_d) + ", \"error\": " +
           num(u.error) + ", \"ramp\": " + num(u.ramp) + ", \"motor_speed\": " + num(u.motor_speed) +
           (o.sampled() ? ", \"estimated_speed\": " + num(u.estimated_speed) : std::string()) + "}";
  }
  out += "], \"final\": {\"time\": " + num(r.final_time) + ", \"q\": " + arr(r.final_q) + ", \"theta\": " +
         arr(r.final_theta) + ", \"error\": " + num(r.final_error) + "}";
  out += ", \"converged\": " + std::string(r.converged ? "true" : "false");
  out += ", \"convergence_time\": " + num(r.convergence_time);
  out += ", \"convergence_time_sampled\": " + num(r.convergence_time_sampled);
  out += ", \"diverged\": " + std::string(r.diverged ? "true" : "false");
  out += ", \"divergence_time\": " + num(r.divergence_time);
  out += ", \"divergence_reason\": " + (r.diverged ? str(r.divergence_reason) : std::string("null"));
  out += ", \"stop_reason\": " + (r.stop_reason.empty() ? std::string("null") : str(r.stop_reason));
  out += ", \"peak_demanded_torque\": " + arr(r.peak_demanded);
  out += ", \"peak_torque\": " + arr(r.peak_applied);
  out += ", \"peak_speed\": " + arr(r.peak_speed);
  out += ", \"peak_motor_speed\": " + arr(r.peak_motor_speed);
  out += ", \"peak_spring_torque\": " + arr(r.peak_spring);
  out += ", \"saturated_time\": " + arr(r.saturated_time);
  out += ", \"torque_limit\": " + (o.torque_limit.empty() ? std::string("null") : arr(o.torque_limit));
  if (o.sampled()) out += ", \"sampling\": " + samplingJson(o, r);
  out += ", \"integrator\": {\"method\": \"dopri5\", \"rtol\": " + num(o.rtol) + ", \"atol\": " + num(o.atol) +
         ", \"max_step\": " + num(o.max_step) + ", \"steps\": " + std::to_string(r.steps) + ", \"rejected\": " +
         std::to_string(r.rejected) + ", \"evaluations\": " + std::to_string(r.evaluations) + ", \"min_step\": " +
         num(r.min_step) + ", \"max_step_taken\": " + num(r.max_step_taken) + "}}";
  std::printf("%s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return realMain(argc, argv);
  } catch (const InputError& e) {
    return usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_elastic: internal error: %s\n", e.what());
    return 1;
  }
}
