// tune --time-budget (tuner/time_budget.hpp): stage 2's CPU guard is the budget; stage 1's and stage
// 2's wall-time guard follow in the defaults' proportions, 6 s of Ipopt and 288 s of wall time to
// 90 s of stage 2 CPU (README).
#include "tuner/time_budget.hpp"

#include <gtest/gtest.h>

namespace {

TEST(TimeBudget, TheDefaultBudgetLeavesTheDefaults) {
  ejtune::TuneOptions o;
  ejtune::setTimeBudget(o, 90.0);
  EXPECT_DOUBLE_EQ(o.stage2_cpu_seconds, 90.0);
  EXPECT_DOUBLE_EQ(o.stage1_seconds, 6.0);
  EXPECT_DOUBLE_EQ(o.stage2_wall_seconds, 288.0);
}

TEST(TimeBudget, StageOneScalesInProportion) {
  ejtune::TuneOptions o;
  ejtune::setTimeBudget(o, 900.0);  // ten times: a sanitizer build's budget
  EXPECT_DOUBLE_EQ(o.stage2_cpu_seconds, 900.0);
  EXPECT_DOUBLE_EQ(o.stage1_seconds, 60.0);
  EXPECT_DOUBLE_EQ(o.stage2_wall_seconds, 2880.0);
  ejtune::setTimeBudget(o, 22.5);  // a quarter
  EXPECT_DOUBLE_EQ(o.stage1_seconds, 1.5);
  EXPECT_FALSE(o.problem().has_value());
  ejtune::setTimeBudget(o, -1.0);  // refused by the options' own rule, naming the flag
  ASSERT_TRUE(o.problem().has_value());
  EXPECT_EQ(o.problem()->flag, "time-budget");
}

}  // namespace
