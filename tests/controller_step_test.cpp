// The deployable controller's sampled law, IterativeController::step() (SPEC §2 "A digital
// controller", §10 "The controller on the robot", docs/digital_controller.md steps 2–6):
//  - step() never allocates, over every feature a robot would switch on (counted here by
//    replacing the global operator new/new[] and, since Eigen allocates with std::malloc, malloc
//    itself);
//  - the numbers it computes against hand derivations on one- and two-joint controllers: the
//    backward-difference velocity and its low-pass, the first command, when the timer and the
//    velocity trigger fire, the update formulas, the (speed-limited) ramp and the saturation.
// Every expected number below is worked out in the comment beside it from the formulas of
// docs/digital_controller.md, not taken from a run of the code.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <vector>

#include "controller/iterative_controller.hpp"

// ---- Counting every allocation ------------------------------------------------------------------
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void noteAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// Eigen's dynamic vectors allocate through std::malloc (Eigen/src/Core/util/Memory.h), not
// operator new: replace malloc and friends too (glibc supports interposing them; these forward to
// glibc's own allocator). Not under AddressSanitizer, which interposes them itself.
#if defined(__SANITIZE_ADDRESS__)
#define EJTUNE_TEST_COUNTS_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EJTUNE_TEST_COUNTS_MALLOC 0
#endif
#endif
#if !defined(EJTUNE_TEST_COUNTS_MALLOC) && defined(__GLIBC__)
#define EJTUNE_TEST_COUNTS_MALLOC 1
#endif
#ifndef EJTUNE_TEST_COUNTS_MALLOC
#define EJTUNE_TEST_COUNTS_MALLOC 0
#endif

#if EJTUNE_TEST_COUNTS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  noteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  noteAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  noteAllocation();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  noteAllocation();
  void* p = __libc_memalign(alignment, size);
  if (!p && size) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

namespace {
void* countedNew(std::size_t size) {
  noteAllocation();
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* countedAlignedNew(std::size_t size, std::align_val_t alignment) {
  noteAllocation();
  const std::size_t a = std::max(static_cast<std::size_t>(alignment), sizeof(void*));
  void* p = nullptr;
  if (posix_memalign(&p, a, size ? size : 1) != 0 || !p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return countedNew(size); }
void* operator new[](std::size_t size) { return countedNew(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedNew(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedNew(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) { return countedAlignedNew(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return countedAlignedNew(size, a); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return countedAlignedNew(size, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return countedAlignedNew(size, a);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace ejtune {
namespace {

/// Counts the allocations made while it lives (single-threaded: the test's own thread).
class AllocationCount {
 public:
  AllocationCount() {
    g_allocations.store(0);
    g_counting.store(true);
  }
  ~AllocationCount() { g_counting.store(false); }
  long stop() {
    g_counting.store(false);
    return g_allocations.load();
  }
};

using Eigen::VectorXd;

UpdateTrigger timer(double period) {
  UpdateTrigger trigger;
  trigger.kind = UpdateTrigger::Kind::timer;
  trigger.period = period;
  return trigger;
}

Sampling at(double rate, double velocity_filter = 0.0) {
  Sampling s;
  s.rate = rate;
  s.velocity_filter = velocity_filter;
  return s;
}

VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

constexpr double kTight = 1e-12;

// ---- (a) no allocation ---------------------------------------------------------------------------

// The counter sees what it must: an Eigen vector (std::malloc underneath) and a new-expression.
TEST(ControllerStep, AllocationCounterSeesEigenAndNew) {
  AllocationCount count;
  {
    VectorXd v = VectorXd::Zero(7);
    volatile double sink = v.sum();
    (void)sink;
    int* volatile p = new int(3);
    delete p;
    int* volatile a = new (std::nothrow) int[4];
    delete[] a;
  }
  const long seen = count.stop();
#if EJTUNE_TEST_COUNTS_MALLOC
  EXPECT_GE(seen, 3);
#else
  EXPECT_GE(seen, 2);  // under ASan only operator new is counted
#endif
}

// 5000 samples at 1 kHz of a 7-joint controller with every feature on: either trigger (timer
// updates while the arm moves, velocity updates once it is still), a 0.2-s ramp stretched by a
// speed limit, a torque limit that saturates, a 40-Hz velocity filter, a reset() half-way, and
// measurements passed both as VectorXd and as a Map over a driver's raw array. Zero allocations.
TEST(ControllerStep, StepNeverAllocates) {
  constexpr int n = 7;
  const IterativeGains gains{VectorXd::LinSpaced(n, 800.0, 200.0), VectorXd::Constant(n, 30.0), 0.4};
  const VectorXd qd = VectorXd::LinSpaced(n, 0.8, -0.6);
  IterativeController controller(gains, qd, 0.2, VectorXd::Constant(n, 3.0));
  UpdateTrigger trigger;
  trigger.kind = UpdateTrigger::Kind::either;
  trigger.period = 0.4;
  trigger.threshold = 0.05;
  trigger.min_dwell = 0.1;
  controller.setSampled(trigger, at(1000.0, 40.0), VectorXd::Constant(n, 20.0));

  VectorXd theta(n), q(n);
  double raw_theta[n], raw_q[n];
  long updates = 0, early_updates = 0, saturated = 0, resets = 0;
  double longest_ramp = 0.0, last_update = 0.0, speed_sum = 0.0;
  long allocations = -1;
  {
    AllocationCount count;
    for (long k = 0; k < 5000; ++k) {
      const double t = static_cast<double>(k) / 1000.0;
      if (k == 2500) {
        controller.reset();  // sample 2500 starts a new run
        last_update = t;
        ++resets;
      }
      // Moving (about 1 rad/s per joint) for 3 s, then still with the links at q_d.
      const bool moving = t < 3.0;
      for (int j = 0; j < n; ++j) {
        theta[j] = moving ? 0.3 * std::sin(std::numbers::pi * t + j) : 0.1 * j;
        q[j] = moving ? theta[j] - 0.01 * j : qd[j];
        raw_theta[j] = theta[j];
        raw_q[j] = q[j];
      }
      const VectorXd& u = k % 2 ? controller.step(t, Eigen::Map<const VectorXd>(raw_theta, n),
                                                  Eigen::Map<const VectorXd>(raw_q, n))
                                : controller.step(t, theta, q);
      if (controller.updated()) {
        ++updates;
        if (t - last_update < trigger.period - 1e-9) ++early_updates;  // only the velocity test
        last_update = t;
      }
      for (int j = 0; j < n; ++j)
        if (u[j] != controller.demanded()[j]) {
          ++saturated;
          break;
        }
      longest_ramp = std::max(longest_ramp, controller.currentRamp());
      speed_sum += controller.velocity().norm();
    }
    allocations = count.stop();
  }
  EXPECT_EQ(allocations, 0) << "step() allocated";
  // ... and it ran through what it was meant to exercise.
  EXPECT_EQ(resets, 1);
  EXPECT_GE(updates, 8);
  EXPECT_GE(early_updates, 3);   // velocity-triggered, after the arm stopped
  EXPECT_GT(saturated, 100);     // the torque limit acted
  EXPECT_GT(longest_ramp, 0.2);  // the speed limit stretched a ramp
  EXPECT_GT(speed_sum, 0.0);
}

// ---- (b) closed forms ----------------------------------------------------------------------------

// Δt = 0.01 s. θ̃ = 0, 0.03, 0.05, 0.02 (joint 1) and 1.0, 1.0, 0.9, 0.9 (joint 2):
// v_k = (θ̃_k − θ̃_{k−1})/Δt, v_0 = 0 ⇒ joint 1: 0, 3, 2, −3; joint 2: 0, 0, −10, 0.
TEST(ControllerStep, VelocityIsTheBackwardDifference) {
  IterativeController c({vec({2.0, 2.0}), vec({0.2, 0.2}), 0.5}, vec({0.1, 1.0}));
  c.setSampled(timer(10.0), at(100.0));
  const double theta1[] = {0.0, 0.03, 0.05, 0.02}, theta2[] = {1.0, 1.0, 0.9, 0.9};
  const double v1[] = {0.0, 3.0, 2.0, -3.0}, v2[] = {0.0, 0.0, -10.0, 0.0};
  for (int k = 0; k < 4; ++k) {
    c.step(k / 100.0, vec({theta1[k], theta2[k]}), vec({0.0, 0.0}));
    EXPECT_NEAR(c.velocity()[0], v1[k], 1e-12) << "sample " << k;
    EXPECT_NEAR(c.velocity()[1], v2[k], 1e-12) << "sample " << k;
    EXPECT_FALSE(c.updated());
  }
  // The command uses it: c_3 = K_P'(q_d − θ̃_3) − K_D ŵ_3 with K_P' = 2/0.5 = 4:
  // joint 1: 4(0.1 − 0.02) − 0.2(−3) = 0.32 + 0.6 = 0.92; joint 2: 4(1.0 − 0.9) − 0 = 0.4.
  EXPECT_NEAR(c.demanded()[0], 0.92, kTight);
  EXPECT_NEAR(c.demanded()[1], 0.4, kTight);
}

// The same θ̃ through the low-pass with f_c = rate·ln 2/(2π), so that a = 1 − exp(−2π f_c Δt) =
// 1 − exp(−ln 2) = 1/2: w_k = w_{k−1} + (v_k − w_{k−1})/2, w_{−1} = 0 ⇒
// w_0 = 0, w_1 = 3/2, w_2 = 3/2 + (2 − 3/2)/2 = 7/4, w_3 = 7/4 + (−3 − 7/4)/2 = −5/8.
// A second cutoff, f_c = 10 Hz at 100 Hz: a = 1 − e^{−π/5} = 0.46651190890889675 (the exponential
// series to 30 digits), so w_1 = 3a, w_2 = w_1 + a(2 − w_1).
TEST(ControllerStep, VelocityFilterIsTheFirstOrderRecursion) {
  const double rate = 100.0, half = rate * std::numbers::ln2 / (2.0 * std::numbers::pi);
  IterativeController c({vec({2.0}), vec({0.2}), 0.5}, vec({0.1}));
  c.setSampled(timer(10.0), at(rate, half));
  const double theta[] = {0.0, 0.03, 0.05, 0.02}, w[] = {0.0, 1.5, 1.75, -0.625};
  for (int k = 0; k < 4; ++k) {
    c.step(k / rate, vec({theta[k]}), vec({0.0}));
    EXPECT_NEAR(c.velocity()[0], w[k], 1e-12) << "sample " << k;
  }
  // c_3 = 4(0.1 − 0.02) − 0.2(−5/8) = 0.32 + 0.125 = 0.445.
  EXPECT_NEAR(c.demanded()[0], 0.445, kTight);

  const double a = 0.46651190890889675;  // 1 − exp(−π/5), from the series (see above)
  IterativeController d({vec({2.0}), vec({0.2}), 0.5}, vec({0.1}));
  d.setSampled(timer(10.0), at(rate, 10.0));
  d.step(0.0, vec({0.0}), vec({0.0}));
  d.step(0.01, vec({0.03}), vec({0.0}));
  EXPECT_NEAR(d.velocity()[0], 3.0 * a, 1e-12);
  d.step(0.02, vec({0.05}), vec({0.0}));
  EXPECT_NEAR(d.velocity()[0], 3.0 * a + a * (2.0 - 3.0 * a), 1e-12);
}

// Sample 0, step reference: u_0 = 0, θ_{d,0} = q_d, v_0 = 0 ⇒ c_0 = K_P/β (q_d − θ̃_0).
// K_P = (30, 8), β = 0.5 ⇒ K_P' = (60, 16); q_d = (0.4, −0.2), θ̃_0 = (0.1, 0.3):
// c_0 = (60·0.3, 16·(−0.5)) = (18, −8), whatever K_D.
TEST(ControllerStep, FirstCommandIsTheProportionalTermOfQd) {
  IterativeController c({vec({30.0, 8.0}), vec({5.0, 7.0}), 0.5}, vec({0.4, -0.2}));
  c.setSampled(timer(1.0), at(1000.0));
  const VectorXd& u = c.step(0.0, vec({0.1, 0.3}), vec({0.05, 0.2}));
  EXPECT_NEAR(u[0], 18.0, kTight);
  EXPECT_NEAR(u[1], -8.0, kTight);
  EXPECT_FALSE(c.updated());
  EXPECT_EQ(c.feedForward(), VectorXd::Zero(2));
  EXPECT_EQ(c.motorReference(), vec({0.4, -0.2}));
}

// A 1-s ramp from θ_s = θ̃_0 = (0.1, 0.3) to θ_{d,0} = q_d = (0.4, −0.2), θ̃ held at θ_s (so ŵ = 0):
// c = K_P' s (q_d − θ_s) = s·(18, −8) with s = 3τ² − 2τ³, τ = t/S.
//   t = 0:   s = 0                                  ⇒ (0, 0)
//   t = 0.2: s = 3·0.04 − 2·0.008 = 0.104           ⇒ (1.872, −0.832)
//   t = 0.5: s = 3/4 − 2/8 = 1/2                    ⇒ (9, −4)
//   t ≥ 1:   s = 1                                  ⇒ (18, −8)
TEST(ControllerStep, RampFollowsTheCubic) {
  IterativeController c({vec({30.0, 8.0}), vec({5.0, 7.0}), 0.5}, vec({0.4, -0.2}), 1.0);
  c.setSampled(timer(3.0), at(100.0));
  const VectorXd theta = vec({0.1, 0.3}), q = vec({0.0, 0.0});
  for (int k = 0; k <= 120; ++k) {
    const VectorXd& u = c.step(k / 100.0, theta, q);
    if (k == 0) {
      EXPECT_NEAR(u.norm(), 0.0, kTight);
    }
    if (k == 20) {
      EXPECT_NEAR(u[0], 1.872, kTight);
      EXPECT_NEAR(u[1], -0.832, kTight);
    }
    if (k == 50) {
      EXPECT_NEAR(u[0], 9.0, kTight);
      EXPECT_NEAR(u[1], -4.0, kTight);
    }
    if (k >= 100) {
      EXPECT_NEAR(u[0], 18.0, kTight) << "sample " << k;
      EXPECT_NEAR(u[1], -8.0, kTight) << "sample " << k;
    }
  }
  EXPECT_DOUBLE_EQ(c.currentRamp(), 1.0);
}

// Speed-limited ramp, S = 1 s, V = (10, 0.5) rad/s, Δ = q_d − θ̃_0 = (0.3, −0.5):
// S_1 = max(1, 1.5·0.3/10 = 0.045, 1.5·0.5/0.5 = 1.5) = 1.5 s, a stretch of 0.5 s.
//   t = 0.3:  τ = 0.2, s = 0.104 ⇒ c = (1.872, −0.832); t = 0.75: τ = 1/2 ⇒ (9, −4);
//   t ≥ 1.5:  s = 1 ⇒ (18, −8).
// Timer T = 1.2 s counts from the end of the stretch: it fires at the first sample with
// t ≥ 1.2 + 0.5 = 1.7, sample 170 (not 120). There, with q̃ = (0.35, −0.1):
//   u_1 = K_P'(θ_{d,0} − θ̃) = (60·0.3, 16·(−0.5)) = (18, −8),
//   θ_{d,1} = θ̃ + q_d − q̃ = (0.1 + 0.4 − 0.35, 0.3 − 0.2 + 0.1) = (0.15, 0.2),
//   Δ = θ_{d,1} − θ̃ = (0.05, −0.1) ⇒ S_2 = max(1, 0.0075, 0.3) = 1: no stretch, so the next
//   update is at t ≥ 1.7 + 1.2 = 2.9, sample 290; and at the update sample τ = 0 ⇒ c = u_1 =
//   (18, −8), the command of the samples before (u continuous across the update).
TEST(ControllerStep, SpeedLimitedRampStretchesTheIteration) {
  IterativeController c({vec({30.0, 8.0}), vec({5.0, 7.0}), 0.5}, vec({0.4, -0.2}), 1.0, vec({10.0, 0.5}));
  c.setSampled(timer(1.2), at(100.0));
  const VectorXd theta = vec({0.1, 0.3}), q = vec({0.35, -0.1});
  std::vector<int> fired;
  for (int k = 0; k <= 300; ++k) {
    const VectorXd& u = c.step(k / 100.0, theta, q);
    if (c.updated()) fired.push_back(k);
    if (k == 0) {
      EXPECT_DOUBLE_EQ(c.currentRamp(), 1.5);
      EXPECT_DOUBLE_EQ(c.iterationStretch(), 0.5);
    }
    if (k == 30) {
      EXPECT_NEAR(u[0], 1.872, kTight);
      EXPECT_NEAR(u[1], -0.832, kTight);
    }
    if (k == 75) {
      EXPECT_NEAR(u[0], 9.0, kTight);
      EXPECT_NEAR(u[1], -4.0, kTight);
    }
    if (k >= 150 && k <= 170) {
      EXPECT_NEAR(u[0], 18.0, kTight) << "sample " << k;
      EXPECT_NEAR(u[1], -8.0, kTight) << "sample " << k;
    }
    if (k == 170) {
      EXPECT_NEAR(c.feedForward()[0], 18.0, kTight);
      EXPECT_NEAR(c.feedForward()[1], -8.0, kTight);
      EXPECT_NEAR(c.motorReference()[0], 0.15, kTight);
      EXPECT_NEAR(c.motorReference()[1], 0.2, kTight);
      EXPECT_DOUBLE_EQ(c.currentRamp(), 1.0);
      EXPECT_DOUBLE_EQ(c.iterationStretch(), 0.0);
    }
  }
  EXPECT_EQ(fired, (std::vector<int>{170, 290}));
}

// Rate 1000 Hz, T = 0.5205 s: t_k = k/1000; 0.520 < 0.5205 ≤ 0.521 ⇒ sample 521. The next
// iteration starts at t_s = 0.521: 0.521 + 0.5205 = 1.0415, 1.041 < 1.0415 ≤ 1.042 ⇒ sample 1042;
// the third would be at 1.5625 (sample 1563), past the run.
TEST(ControllerStep, TimerFiresOnTheFirstSampleAtOrAfterT) {
  IterativeController c({vec({10.0}), vec({1.0}), 0.5}, vec({0.0}));
  c.setSampled(timer(0.5205), at(1000.0));
  std::vector<int> fired;
  for (int k = 0; k <= 1100; ++k) {
    c.step(k / 1000.0, vec({0.0}), vec({0.0}));
    if (c.updated()) fired.push_back(k);
  }
  EXPECT_EQ(fired, (std::vector<int>{521, 1042}));
}

// T = 0.1 s at 1000 Hz over 1 s: a period on a sample instant fires on it, every time, despite
// the rounding of k/1000 and t_s + T: samples 100, 200, ..., 1000.
TEST(ControllerStep, TimerOnSampleInstantsDoesNotDrift) {
  IterativeController c({vec({10.0}), vec({1.0}), 0.5}, vec({0.0}));
  c.setSampled(timer(0.1), at(1000.0));
  std::vector<int> fired, expected;
  for (int k = 0; k <= 1000; ++k) {
    c.step(k / 1000.0, vec({0.0}), vec({0.0}));
    if (c.updated()) fired.push_back(k);
  }
  for (int k = 100; k <= 1000; k += 100) expected.push_back(k);
  EXPECT_EQ(fired, expected);
}

// One joint, K_P = 6, β = 0.5 ⇒ K_P' = 12, K_D = 0.5, q_d = 1, rate 10 Hz (Δt = 0.1), T = 0.2 s
// (updates at samples 2, 4), step reference. By hand, sample by sample:
//   k  θ̃     q̃     v = Δθ̃/Δt  update                                         c_k
//   0  0     0     0          start: u_0 = 0, θ_d = 1                        12(1 − 0) = 12
//   1  0.5   0.4   5                                                         12(1 − 0.5) − 2.5 = 3.5
//   2  0.8   0.7   3          u_1 = 0 + 12(1 − 0.8) = 2.4, θ_d = 0.8 + 0.3 = 1.1   12(0.3) − 1.5 + 2.4 = 4.5
//   3  1.0   0.9   2                                                         12(0.1) − 1 + 2.4 = 2.6
//   4  1.05  0.95  0.5        u_2 = 2.4 + 12(1.1 − 1.05) = 3, θ_d = 1.05 + 0.05 = 1.1
//                                                                            12(0.05) − 0.25 + 3 = 3.35
// After reset(), sample 0 again: θ̃ = 0.2 ⇒ c = 12(1 − 0.2) = 9.6, u = 0, θ_d = q_d, ŵ = 0.
TEST(ControllerStep, UpdatesFollowTheLawByHand) {
  IterativeController c({vec({6.0}), vec({0.5}), 0.5}, vec({1.0}));
  c.setSampled(timer(0.2), at(10.0));
  const double theta[] = {0.0, 0.5, 0.8, 1.0, 1.05}, q[] = {0.0, 0.4, 0.7, 0.9, 0.95};
  const double command[] = {12.0, 3.5, 4.5, 2.6, 3.35}, velocity[] = {0.0, 5.0, 3.0, 2.0, 0.5};
  const double u[] = {0.0, 0.0, 2.4, 2.4, 3.0}, theta_d[] = {1.0, 1.0, 1.1, 1.1, 1.1};
  const bool updated[] = {false, false, true, false, true};
  for (int k = 0; k < 5; ++k) {
    const VectorXd& out = c.step(k / 10.0, vec({theta[k]}), vec({q[k]}));
    EXPECT_EQ(c.updated(), updated[k]) << "sample " << k;
    EXPECT_NEAR(c.velocity()[0], velocity[k], 1e-12) << "sample " << k;
    EXPECT_NEAR(c.feedForward()[0], u[k], kTight) << "sample " << k;
    EXPECT_NEAR(c.motorReference()[0], theta_d[k], kTight) << "sample " << k;
    EXPECT_NEAR(out[0], command[k], 1e-11) << "sample " << k;
    EXPECT_EQ(out[0], c.demanded()[0]);  // no limit: the command is the demand
  }
  c.reset();
  const VectorXd& out = c.step(0.0, vec({0.2}), vec({0.1}));
  EXPECT_NEAR(out[0], 9.6, kTight);
  EXPECT_FALSE(c.updated());
  EXPECT_EQ(c.feedForward()[0], 0.0);
  EXPECT_EQ(c.motorReference()[0], 1.0);
  EXPECT_EQ(c.velocity()[0], 0.0);
}

// Limit L = (5, 2). Sample 0 (as above): demanded (18, −8) ⇒ commanded (5, −2), demanded()
// keeps (18, −8). Sample 1 at 100 Hz, θ̃ = (0.35, −0.15), K_D = (0.1, 0.02):
// v = ((0.35 − 0.1)/0.01, (−0.15 − 0.3)/0.01) = (25, −45),
// c = (60(0.4 − 0.35) − 0.1·25, 16(−0.2 + 0.15) − 0.02·(−45)) = (3 − 2.5, −0.8 + 0.9) = (0.5, 0.1):
// inside the limit, commanded as demanded.
TEST(ControllerStep, SaturationClampsTheCommandNotTheDemand) {
  IterativeController c({vec({30.0, 8.0}), vec({0.1, 0.02}), 0.5}, vec({0.4, -0.2}));
  c.setSampled(timer(1.0), at(100.0), vec({5.0, 2.0}));
  const VectorXd& u0 = c.step(0.0, vec({0.1, 0.3}), vec({0.0, 0.0}));
  EXPECT_EQ(u0[0], 5.0);
  EXPECT_EQ(u0[1], -2.0);
  EXPECT_NEAR(c.demanded()[0], 18.0, kTight);
  EXPECT_NEAR(c.demanded()[1], -8.0, kTight);
  const VectorXd& u1 = c.step(0.01, vec({0.35, -0.15}), vec({0.0, 0.0}));
  EXPECT_NEAR(u1[0], 0.5, 1e-11);
  EXPECT_NEAR(u1[1], 0.1, 1e-11);
  EXPECT_EQ(u1, c.demanded());
}

// Velocity trigger, thr = 0.5 rad/s, min_dwell = 0.05 s, 100 Hz, no filter:
//  - θ̃ = 0 for k = 0..5: ŵ = 0 < thr from the start, but the dwell holds it until
//    t_k − 0 ≥ 0.05: it fires at sample 5, not before;
//  - then θ̃ rises 0.01 per sample (k = 6..12, θ̃_12 = 0.07): ŵ = 1 > thr, no update although the
//    dwell (t_k − 0.05 ≥ 0.05, k ≥ 10) has passed;
//  - k = 13: θ̃ = 0.074, ŵ = 0.4 < thr ⇒ fires at sample 13.
// With the a = 1/2 filter the trigger reads w: w_6..w_12 = 1 − 2^{−(k−5)} (w_12 = 0.9921875), then
// with v = 0.4 (θ̃ rising 0.004 per sample): w_13 = 0.69609375, w_14 = 0.548046875 (> thr),
// w_15 = 0.4740234375 < thr ⇒ fires at sample 15 instead.
TEST(ControllerStep, VelocityTriggerWaitsForDwellAndSlowMotor) {
  auto run = [](double filter, int samples) {
    UpdateTrigger trigger;
    trigger.kind = UpdateTrigger::Kind::velocity;
    trigger.threshold = 0.5;
    trigger.min_dwell = 0.05;
    IterativeController c({vec({10.0}), vec({1.0}), 0.5}, vec({0.0}));
    c.setSampled(trigger, at(100.0, filter));
    std::vector<int> fired;
    std::vector<double> w;
    for (int k = 0; k < samples; ++k) {
      const double theta = k <= 5 ? 0.0 : k <= 12 ? 0.01 * (k - 5) : 0.07 + 0.004 * (k - 12);
      c.step(k / 100.0, vec({theta}), vec({0.0}));
      if (c.updated()) fired.push_back(k);
      w.push_back(c.velocity()[0]);
    }
    return std::make_pair(fired, w);
  };
  const auto [plain, v] = run(0.0, 14);
  EXPECT_EQ(plain, (std::vector<int>{5, 13}));
  EXPECT_NEAR(v[12], 1.0, 1e-9);
  EXPECT_NEAR(v[13], 0.4, 1e-9);

  const auto [filtered, w] = run(100.0 * std::numbers::ln2 / (2.0 * std::numbers::pi), 16);
  EXPECT_EQ(filtered, (std::vector<int>{5, 15}));
  EXPECT_NEAR(w[12], 0.9921875, 1e-9);
  EXPECT_NEAR(w[13], 0.69609375, 1e-9);
  EXPECT_NEAR(w[14], 0.548046875, 1e-9);
  EXPECT_NEAR(w[15], 0.4740234375, 1e-9);
}

// Either, T = 0.1 s, thr = 0.5, min_dwell = 0.05, 100 Hz: θ̃ rising 0.01 per sample (ŵ = 1 > thr)
// for k ≤ 15, then still. The velocity test cannot fire while it moves, so the timer does at
// t = 0.1 (sample 10); from t_s = 0.1 the motor stops at k = 16 (ŵ = 0), which passes the dwell
// (0.16 − 0.1 ≥ 0.05): velocity fires at sample 16, before the timer's 20; then again at
// 16 + 5 = 21 (the dwell), and so on every 5 samples.
TEST(ControllerStep, EitherTakesWhicheverComesFirst) {
  UpdateTrigger trigger;
  trigger.kind = UpdateTrigger::Kind::either;
  trigger.period = 0.1;
  trigger.threshold = 0.5;
  trigger.min_dwell = 0.05;
  IterativeController c({vec({10.0}), vec({1.0}), 0.5}, vec({0.0}));
  c.setSampled(trigger, at(100.0));
  std::vector<int> fired;
  for (int k = 0; k <= 31; ++k) {
    c.step(k / 100.0, vec({0.01 * std::min(k, 15)}), vec({0.0}));
    if (c.updated()) fired.push_back(k);
  }
  EXPECT_EQ(fired, (std::vector<int>{10, 16, 21, 26, 31}));
}

}  // namespace
}  // namespace ejtune
