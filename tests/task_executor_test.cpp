// The task executor (parallel/task_executor.hpp): results in task order whatever the threads, each
// result handed to on_result once, a task's exception ends its batch, cancel stops the dealing;
// and under mpirun (the test starts itself with `mpirun -n 3`) every rank gets the same results,
// on_result runs on rank 0 alone, and a task failing on rank 2 is reported on every rank as
// "rank 2 failed", after which the next batch runs normally.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "model/arm_file.hpp"
#include "tuner/run_request.hpp"
#include "tuner/verification.hpp"
#include "parallel/task_executor.hpp"

namespace ejtune {
namespace {

// An independent truth for task k.
long squareOf(std::size_t k) { return static_cast<long>(k * k) - 3; }

const TaskCodec<long> kLongCodec{[](const long& v) { return std::to_string(v); },
                                 [](const std::string& s) { return std::stol(s); }};

TEST(TaskExecutor, ResultsInTaskOrderForAnyThreadCount) {
  for (unsigned threads : {1u, 2u, 5u}) {
    ThreadPool pool(threads);
    TaskExecutor executor(pool, nullptr);
    std::multiset<std::size_t> seen;
    bool interrupted = true;
    const auto results = executor.run<long>(
        200,
        [](std::size_t k) -> std::optional<long> {
          if (k % 7 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // out of order
          return squareOf(k);
        },
        kLongCodec, [&](std::size_t k, const long& v) {
          seen.insert(k);
          EXPECT_EQ(v, squareOf(k));
        }, &interrupted);
    ASSERT_EQ(results.size(), 200u);
    for (std::size_t k = 0; k < results.size(); ++k) {
      ASSERT_TRUE(results[k]) << k;
      EXPECT_EQ(*results[k], squareOf(k)) << k << " on " << threads << " threads";
      EXPECT_EQ(seen.count(k), 1u) << k;
    }
    EXPECT_FALSE(interrupted);
    EXPECT_EQ(executor.ranks(), 1);
  }
}

TEST(TaskExecutor, AnEmptyBatchIsNotInterrupted) {
  ThreadPool pool(2);
  TaskExecutor executor(pool, nullptr);
  bool interrupted = true;
  EXPECT_TRUE(executor.run<long>(0, [](std::size_t) { return std::optional<long>(1); }, kLongCodec, {}, &interrupted)
                  .empty());
  EXPECT_FALSE(interrupted);
}

TEST(TaskExecutor, ATaskExceptionEndsTheBatchAndIsRethrownAsItWas) {
  ThreadPool pool(2);
  TaskExecutor executor(pool, nullptr);
  std::atomic<int> started{0};
  EXPECT_THROW(executor.run<long>(
                   1000,
                   [&](std::size_t k) -> std::optional<long> {
                     ++started;
                     if (k == 3) throw std::invalid_argument("task 3");
                     std::this_thread::sleep_for(std::chrono::microseconds(100));
                     return squareOf(k);
                   },
                   kLongCodec),
               std::invalid_argument);
  EXPECT_LT(started.load(), 1000);  // no new task after the failure
}

TEST(TaskExecutor, CancelStopsTheDealingAndSaysInterrupted) {
  ThreadPool pool(2);
  TaskExecutor executor(pool, nullptr);
  std::atomic<bool> cancel{false};
  executor.cancel = &cancel;
  bool interrupted = false;
  const auto results = executor.run<long>(
      1000,
      [&](std::size_t k) -> std::optional<long> {
        if (k == 10) cancel = true;
        return squareOf(k);
      },
      kLongCodec, {}, &interrupted);
  EXPECT_TRUE(interrupted);
  int finished = 0;
  for (std::size_t k = 0; k < results.size(); ++k)
    if (results[k]) {
      ++finished;
      EXPECT_EQ(*results[k], squareOf(k));
    }
  EXPECT_GE(finished, 11);
  EXPECT_LT(finished, 1000);
}

// Scenario runs that rank 0 decides: the seed arm's medium gains on random scenarios.
struct SeedRuns {
  Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml").withStiffness(Eigen::Vector3d(2100, 4500, 1500));
  ElasticJointPlant plant{arm, DriveModel::reduced};
  std::vector<RunRequest> requests() const {
    std::vector<RunRequest> out;
    for (const Scenario& s : randomScenarios(arm, 5, 3)) {
      RunRequest r;
      r.set.gains = {Eigen::Vector3d::Constant(200), Eigen::Vector3d::Constant(150), 0.3};
      r.set.gamma = 5.0;
      r.set.trigger.period = 2.5;
      r.set.ramp = 0.4;
      r.scenario = s;
      r.settings.max_horizon = 30.0;
      r.settings.limits.torque = Eigen::Vector3d(3000, 2000, 1000);
      r.settings.integrator = Integrator::dop853;
      r.settings.absolute_tolerance = r.settings.relative_tolerance = 1e-8;
      r.held_out = out.size() % 2 == 1;
      out.push_back(r);
    }
    return out;
  }
};

TEST(RunRequest, CrossesWholeAndRunsAsTheOriginal) {
  const SeedRuns seed;
  const TaskCodec<RunRequest> codec = runRequestCodec();
  const TaskCodec<ScenarioOutcome> outcomes = scenarioOutcomeCodec();
  for (const RunRequest& r : seed.requests()) {
    const RunRequest back = codec.decode(codec.encode(r));
    EXPECT_EQ(codec.encode(back), codec.encode(r));
    const ScenarioOutcome a = runScenario(seed.plant, r.set, r.scenario, r.settings);
    const ScenarioOutcome b = runScenario(seed.plant, back.set, back.scenario, back.settings);
    EXPECT_EQ(a.toJson(), b.toJson());
    EXPECT_EQ(outcomes.decode(outcomes.encode(a)).toJson(), a.toJson());  // the outcome crosses whole too
  }
}

// ---- under mpirun ----

bool isChild() { return std::getenv("EJTUNE_EXECUTOR_TEST_CHILD") != nullptr; }

TEST(TaskExecutor, UnderMpirunEveryRankGetsTheSameResults) {
  if (isChild()) GTEST_SKIP() << "the child runs TaskExecutorRanks";
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not found";
  if (!launchedAsRankSupported()) GTEST_SKIP() << "ejtune built without MPI";
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string log = (std::filesystem::temp_directory_path() / ("executor_mpi." + std::to_string(getpid()))).string();
#if defined(__SANITIZE_ADDRESS__)
  // A sanitizer build (scripts/sanitize.sh): OpenMPI keeps its allocations, some in components it
  // has unloaded, to the end of the process; LeakSanitizer would fail every rank on them.
  const std::string leaks = "ASAN_OPTIONS=detect_leaks=0 ";
#else
  const std::string leaks;
#endif
  const std::string command =
      leaks + "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 EJTUNE_EXECUTOR_TEST_CHILD=1 "
      "mpirun --oversubscribe --mca btl self,vader -n 3 '" + self + "' --gtest_color=no --gtest_filter='TaskExecutorRanks.*' > '" + log +
      "' 2>&1";
  const int rc = std::system(command.c_str());
  std::ifstream in(log);
  const std::string output((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(log);
  EXPECT_EQ(rc, 0) << output;
  EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << output;
}

TEST(TaskExecutorRanks, Child) {
  if (!isChild()) GTEST_SKIP() << "run by TaskExecutor.UnderMpirunEveryRankGetsTheSameResults";
  int argc = 0;
  char** argv = nullptr;
  startMessagePassing(&argc, &argv);
  ThreadPool pool(2);
  TaskExecutor executor(pool);
  ASSERT_EQ(executor.ranks(), 3);

  // Every rank has every result, in order; on_result on rank 0 alone, once per task.
  std::multiset<std::size_t> seen;
  std::set<int> ran_on;
  std::mutex lock;
  const auto results = executor.run<long>(
      60,
      [&](std::size_t k) -> std::optional<long> {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        return squareOf(k);
      },
      kLongCodec, [&](std::size_t k, const long&) { seen.insert(k); });
  for (std::size_t k = 0; k < 60; ++k) {
    ASSERT_TRUE(results[k]) << k;
    EXPECT_EQ(*results[k], squareOf(k)) << "task " << k << " on rank " << executor.rank();
  }
  EXPECT_EQ(seen.size(), executor.root() ? 60u : 0u);
  for (std::size_t k = 0; k < 60 && executor.root(); ++k) EXPECT_EQ(seen.count(k), 1u) << k;

  // A task that fails on rank 2 ends the batch on every rank, naming rank 2.
  try {
    executor.run<long>(
        60,
        [&](std::size_t k) -> std::optional<long> {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          if (processRank() == 2) throw std::runtime_error("a task of rank 2 threw");
          return squareOf(k);
        },
        kLongCodec);
    ADD_FAILURE() << "no failure on rank " << executor.rank();
  } catch (const RankFailure& e) {
    EXPECT_EQ(e.rank(), 2);
    EXPECT_NE(std::string(e.what()).find("rank 2 failed on task"), std::string::npos) << e.what();
    EXPECT_EQ(e.detail(), "a task of rank 2 threw");
  }

  // The executor goes on: the next batch is whole again.
  const auto again = executor.run<long>(
      9, [](std::size_t k) -> std::optional<long> { return squareOf(k); }, kLongCodec);
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(again[k].value_or(-1), squareOf(k));
  EXPECT_EQ(executor.shareFromRoot(executor.root() ? "from rank 0" : "not this"), "from rank 0");

  // Rank 0 drives: batches of inputs only rank 0 knows, served by the others until it ends them.
  const std::function<std::optional<long>(const long&)> negate = [](const long& v) { return std::optional<long>(-v); };
  if (executor.root()) {
    for (long batch = 1; batch <= 3; ++batch) {
      std::vector<long> inputs;
      for (long k = 0; k < 10 * batch; ++k) inputs.push_back(k * batch);
      const auto out = executor.runInputs<long, long>(inputs, negate, kLongCodec, kLongCodec);
      ASSERT_EQ(out.size(), inputs.size());
      for (std::size_t k = 0; k < inputs.size(); ++k) EXPECT_EQ(out[k].value_or(1), -inputs[k]);
    }
    executor.endServing();
  } else {
    executor.serve<long, long>(negate, kLongCodec, kLongCodec);
  }

  // Scenario runs rank 0 decides, served by the others: the outcomes of running them here.
  const SeedRuns seed;
  const std::vector<const ElasticJointPlant*> plants{&seed.plant};
  if (executor.root()) {
    const std::vector<RunRequest> requests = seed.requests();
    const auto outcomes = runRequests(executor, plants, requests);
    executor.endServing();
    ASSERT_EQ(outcomes.size(), requests.size());
    for (std::size_t k = 0; k < requests.size(); ++k) {
      ScenarioOutcome here = runScenario(seed.plant, requests[k].set, requests[k].scenario, requests[k].settings);
      here.held_out = requests[k].held_out;
      ASSERT_TRUE(outcomes[k]);
      EXPECT_EQ(outcomes[k]->toJson(), here.toJson()) << k;
    }
  } else {
    serveRunRequests(executor, plants);
  }
  finishMessagePassing();
}

}  // namespace
}  // namespace ejtune
