// The default horizon of `region` and its warning (reports/region_horizon.hpp). The numbers
// come from SPEC §2: a point is converged only when the horizon reaches the settle window,
// max(2 s, 2 T), past t_c; the default leaves room for 8 updates before t_c.
#include <gtest/gtest.h>

#include "reports/region_horizon.hpp"

namespace ejtune {
namespace {

UpdateTrigger timer(double period) {
  UpdateTrigger t;
  t.kind = UpdateTrigger::Kind::timer;
  t.period = period;
  return t;
}

TEST(RegionHorizon, DefaultLeavesEightUpdatesAndTheSettleWindow) {
  EXPECT_DOUBLE_EQ(defaultRegionHorizon(timer(3.0)), 30.0);   // 8·3 + 2·3
  EXPECT_DOUBLE_EQ(defaultRegionHorizon(timer(2.0)), 20.0);   // 8·2 + 2·2
  EXPECT_DOUBLE_EQ(defaultRegionHorizon(timer(1.0)), 12.0);   // 8 + 2 = 10 < 12
  EXPECT_DOUBLE_EQ(defaultRegionHorizon(timer(0.5)), 12.0);   // 4 + 2 (settle is at least 2 s)
  UpdateTrigger velocity;
  velocity.kind = UpdateTrigger::Kind::velocity;
  velocity.min_dwell = 2.0;
  EXPECT_DOUBLE_EQ(defaultRegionHorizon(velocity), 20.0);  // spacing = the dwell, settle = 2·dwell
}

TEST(RegionHorizon, UpdatesBeforeConvergence) {
  EXPECT_EQ(updatesBeforeConvergence(12.0, timer(3.0)), 2);  // t_c ≤ 6 s
  EXPECT_EQ(updatesBeforeConvergence(30.0, timer(3.0)), 8);
  EXPECT_EQ(updatesBeforeConvergence(9.0, timer(3.0)), 1);
  EXPECT_EQ(updatesBeforeConvergence(5.0, timer(3.0)), -1);  // shorter than the settle window
}

TEST(RegionHorizon, WarnsWhenConvergingIsAlmostImpossible) {
  const auto w = horizonWarning(12.0, timer(3.0));
  ASSERT_TRUE(w.has_value());
  EXPECT_NE(w->find("2 updates"), std::string::npos) << *w;
  EXPECT_NE(w->find("--duration 30 s"), std::string::npos) << *w;
  EXPECT_FALSE(horizonWarning(30.0, timer(3.0)).has_value());
  EXPECT_FALSE(horizonWarning(12.0, timer(0.5)).has_value());  // 20 updates fit
  EXPECT_NE(horizonWarning(5.0, timer(3.0))->find("no time at all"), std::string::npos);
}

}  // namespace
}  // namespace ejtune
