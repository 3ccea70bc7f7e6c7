// The region journal: what is appended is read back; other settings are refused naming the key;
// a point cut short by a hard stop is skipped and the journal stays appendable.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "model/input_error.hpp"
#include "reports/region_journal.hpp"

namespace ejtune {
namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ejtune-journal-test-" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

RegionSample sample(int i, int j, bool simulated) {
  RegionSample s;
  s.index = {i, j};
  s.x = 0.1 * i, s.y = 0.2 * j;
  s.theory = TheoryVerdict{i > j, 0.5 - j, 4.5, 0.9};
  s.static_map = StaticVerdict{true, 0.25, 0.75};
  if (simulated) {
    SimulatedVerdict v;
    v.converged = true;
    v.convergence_time = 9.5;
    v.iterations = 3;
    v.updates = 9;
    v.final_error = 1e-6;
    v.tail_error = 2e-6;
    v.margin = 2.7;
    s.simulated = v;
  }
  return s;
}

const nlohmann::json kSettings = {{"beta", 0.3}, {"x", {{"name", "beta"}, {"lo", 0.1}}}};

TEST(RegionJournal, ReadsBackWhatWasAppended) {
  const std::string dir = scratch("roundtrip");
  {
    RegionJournal journal(dir, kSettings, false);
    journal.append(sample(1, 2, false));
    journal.append(sample(3, 4, true));
  }
  const auto points = loadRegionJournal(dir, kSettings);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].index.i, 1);
  EXPECT_FALSE(points[0].simulated);
  ASSERT_TRUE(points[1].simulated);
  EXPECT_EQ(*points[1].simulated->convergence_time, 9.5);
  EXPECT_EQ(points[1].simulated->iterations, 3);
  EXPECT_DOUBLE_EQ(points[1].theory->margin, -3.5);
  EXPECT_DOUBLE_EQ(points[1].static_map->rho_local, 0.25);
}

TEST(RegionJournal, RefusesOtherSettingsNamingTheKey) {
  const std::string dir = scratch("settings");
  { RegionJournal journal(dir, kSettings, false); }
  nlohmann::json other = kSettings;
  other["x"]["lo"] = 0.2;
  try {
    loadRegionJournal(dir, other);
    FAIL() << "accepted other settings";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "x.lo");
  }
  EXPECT_THROW(loadRegionJournal(scratch("empty"), kSettings), InputError);
}

TEST(RegionJournal, SkipsAPointCutShortAndStaysAppendable) {
  const std::string dir = scratch("cut");
  {
    RegionJournal journal(dir, kSettings, false);
    journal.append(sample(1, 1, true));
  }
  {  // a hard stop in the middle of writing the second point
    std::ofstream(dir + "/" + kRegionJournal, std::ios::app) << sample(2, 2, true).toJson().dump().substr(0, 25);
  }
  EXPECT_EQ(loadRegionJournal(dir, kSettings).size(), 1u);
  {
    RegionJournal journal(dir, kSettings, true);  // resume: continue the file
    journal.append(sample(5, 6, false));
  }
  const auto points = loadRegionJournal(dir, kSettings);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].index.i, 5);
}

}  // namespace
}  // namespace ejtune
