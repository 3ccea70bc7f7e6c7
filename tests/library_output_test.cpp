// The library never writes to a stream (STYLE: the library calls back, the command line decides
// what reaches a terminal; issue 23 item 4): α's progress, stage 1 and 2, the verification on one
// plant and on a plant set, and the thread notes reach the options' callbacks, and stderr stays
// empty; without a callback the library is silent. (The command line's stderr lines are checked by
// tests/cli/alpha_progress.sh.) The suite's name holds "Tuner" so that `ctest -R Tuner` runs it.
#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

#include "analysis/alpha.hpp"
#include "model/arm_file.hpp"
#include "tuner/plant_verification.hpp"
#include "parallel/thread_pool.hpp"
#include "tuner/tuner.hpp"
#include "tuner/verification.hpp"

namespace ejtune {
namespace {

using testing::internal::CaptureStderr;
using testing::internal::GetCapturedStderr;

/// Every line a callback receives, from any thread.
struct Lines {
  std::mutex mutex;
  std::vector<std::string> lines;
  ProgressLine sink() {
    return [this](const std::string& line) {
      std::lock_guard lock(mutex);
      lines.push_back(line);
    };
  }
  int startingWith(const std::string& prefix) const {
    int n = 0;
    for (const std::string& l : lines) n += l.rfind(prefix, 0) == 0;
    return n;
  }
};

Arm seedArm() { return loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml").withStiffness(Eigen::Vector3d(2100, 4500, 1500)); }

GainSet seedGains() {
  GainSet s;
  s.gains = {Eigen::Vector3d::Constant(200), Eigen::Vector3d::Constant(150), 0.3};
  s.trigger.period = 3.0;
  return s;
}

// A run of 2.5 s: the certified search reports at 1 s and 2 s (it cannot close a gap of 0).
AlphaOptions longCertified() {
  AlphaOptions o;
  o.method = AlphaOptions::Method::certified;
  o.relative_gap = 0.0;
  o.max_boxes = 1'000'000'000;
  o.max_seconds = 2.5;
  o.progress = true;
  return o;
}

TEST(TunerAndAlphaOutput, AlphaCertifiedProgressGoesToTheCallbackOnly) {
  Lines got;
  AlphaOptions o = longCertified();
  o.on_progress = got.sink();
  CaptureStderr();
  const AlphaResult r = computeAlpha(seedArm(), o);
  EXPECT_EQ(GetCapturedStderr(), "");
  EXPECT_GT(r.seconds, 1.0);
  ASSERT_GE(got.startingWith("alpha: certified: "), 1) << "no progress line in " << r.seconds << " s";
  EXPECT_EQ(got.lines.front().find('\n'), std::string::npos);  // a line, without its newline
}

TEST(TunerAndAlphaOutput, AlphaSamplingProgressGoesToTheCallbackOnly) {
  Lines got;
  AlphaOptions o;
  o.method = AlphaOptions::Method::sampling;
  o.samples = 4'000'000'000L;
  o.max_seconds = 1.6;
  o.progress = true;
  o.on_progress = got.sink();
  CaptureStderr();
  (void)computeAlpha(seedArm(), o);
  EXPECT_EQ(GetCapturedStderr(), "");
  EXPECT_GE(got.startingWith("alpha: sampling: "), 1);
}

TEST(TunerAndAlphaOutput, WithoutACallbackTheLibraryIsSilent) {
  const AlphaOptions o = longCertified();  // progress asked for, nowhere to go
  CaptureStderr();
  (void)computeAlpha(seedArm(), o);
  EXPECT_EQ(GetCapturedStderr(), "");
}

TEST(TunerAndAlphaOutput, VerificationLinesGoToTheCallbackOnly) {
  const Arm arm = seedArm();
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  Lines got;
  VerificationOptions o;
  o.run.max_horizon = 60.0;
  o.progress = true;
  o.on_progress = got.sink();
  ThreadPool pool(2);
  CaptureStderr();
  const VerificationResult r = verifyGains(plant, seedGains(), {seedScenario()}, randomScenarios(arm, 2, 5), o, pool);
  EXPECT_EQ(GetCapturedStderr(), "");
  EXPECT_EQ(got.startingWith("verify: "), static_cast<int>(r.outcomes.size()));
  EXPECT_EQ(r.outcomes.size(), 3u);
}

TEST(TunerAndAlphaOutput, PlantVerificationLinesGoToTheCallbackOnly) {
  Arm arm = seedArm();
  arm.uncertainty.payload = PayloadUncertainty{0.0, 1.0, {}};
  const std::vector<NamedPlant> plants = plantSet(arm, 2, 1);
  Lines got;
  VerificationOptions o;
  o.run.max_horizon = 60.0;
  o.progress = true;
  o.on_progress = got.sink();
  ThreadPool pool(2);
  CaptureStderr();
  (void)verifyOnPlants(arm, DriveModel::reduced, seedGains(), {seedScenario()}, plants, o, pool);
  EXPECT_EQ(GetCapturedStderr(), "");
  ASSERT_EQ(got.lines.size(), 2u);  // one plant × one scenario each
  for (const NamedPlant& p : plants) EXPECT_EQ(got.startingWith("verify: " + p.name + ": "), 1) << p.name;
}

TEST(TunerAndAlphaOutput, ThreadNotesGoToTheCallbackOnly) {
  Lines got;
  CaptureStderr();
  const unsigned most = clampThreads(1'000'000, "--threads", got.sink());
  const unsigned quiet = clampThreads(1'000'000, "--threads");
  EXPECT_EQ(GetCapturedStderr(), "");
  EXPECT_EQ(most, quiet);
  EXPECT_LT(most, 1'000'000u);
  ASSERT_EQ(got.lines.size(), 1u);
  EXPECT_EQ(got.lines[0].rfind("ejtune: note: --threads 1000000 clamped to " + std::to_string(most), 0), 0u);
}

TEST(TunerAndAlphaOutput, TuneStagesReportThroughTuneOptions) {
  TuneOptions o;
  o.stage1_starts = 1;
  o.stage1_seconds = 0.5;
  o.stage2_evaluations = 20;
  o.scan_periods = 3;
  o.scan_ramps = 2;
  o.global = false;
  o.threads = 2;
  o.adversarial.rounds = 0;
  o.progress = true;
  Lines got;
  o.on_progress = got.sink();
  CaptureStderr();
  const TuneResult r = tune(seedArm(), {seedScenario()}, {}, o);
  EXPECT_EQ(GetCapturedStderr(), "");
  EXPECT_TRUE(r.feasible) << r.reason;
  EXPECT_GE(got.startingWith("tune: stage 1 run "), 1);
  EXPECT_GE(got.startingWith("tune: stage 2 "), 1);
  EXPECT_GE(got.startingWith("verify: "), 1);
  EXPECT_GE(got.startingWith("tune: α"), 1);  // tune's own lines carry "tune: " as printed
}

}  // namespace
}  // namespace ejtune
