// tune --time-budget (tuner/time_budget.hpp): stage 2's guard is the budget, stage 1's follows in
// the defaults' proportion, 3 s of Ipopt to 56 s of stage 2 (SPEC's defaults, README).
#include "tuner/time_budget.hpp"

#include <gtest/gtest.h>

namespace {

TEST(TimeBudget, TheDefaultBudgetLeavesTheDefaults) {
  ejtune::TuneOptions o;
  ejtune::setTimeBudget(o, 56.0);
  EXPECT_DOUBLE_EQ(o.stage2_cpu_seconds, 56.0);
  EXPECT_DOUBLE_EQ(o.stage1_seconds, 3.0);
}

TEST(TimeBudget, StageOneScalesInProportion) {
  ejtune::TuneOptions o;
  ejtune::setTimeBudget(o, 560.0);  // ten times: a sanitizer build's budget
  EXPECT_DOUBLE_EQ(o.stage2_cpu_seconds, 560.0);
  EXPECT_DOUBLE_EQ(o.stage1_seconds, 30.0);
  ejtune::setTimeBudget(o, 14.0);  // a quarter
  EXPECT_DOUBLE_EQ(o.stage1_seconds, 0.75);
  EXPECT_FALSE(o.problem().has_value());
  ejtune::setTimeBudget(o, -1.0);  // refused by the options' own rule, naming the flag
  ASSERT_TRUE(o.problem().has_value());
  EXPECT_EQ(o.problem()->flag, "time-budget");
}

}  // namespace
