// Clock offsets from timestamps: the smallest delay wins, and a drifting clock is followed within
// the window.
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/processes/clock_sync.h"
#include "dexmpc/processes/loop_stats.h"

namespace dexmpc {
namespace {

TEST(ClockSync, TheOffsetIsTheSmallestDelayOverTheWindow) {
  ClockSync sync(2.0);
  EXPECT_FALSE(sync.valid());
  EXPECT_TRUE(std::isnan(sync.offset()));
  // the sender's clock is 100 s behind; delays 0.2 to 5 ms
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> delay(0.0002, 0.005);
  for (int k = 0; k < 1000; ++k) {
    const double sent = 10 + 0.001 * k;
    sync.Add(sent, sent + 100 + delay(rng));
  }
  ASSERT_TRUE(sync.valid());
  EXPECT_NEAR(sync.offset(), 100.0002, 5e-5);
  EXPECT_NEAR(sync.ToSender(200.0), 100.0 - 0.0002, 5e-5);
  sync.Add(NAN, 1.0);  // ignored
  EXPECT_EQ(sync.samples(), 1000u);
}

TEST(ClockSync, ADriftingClockIsFollowedWithinTheWindow) {
  ClockSync sync(1.0);
  // the offset steps from 5 s to 5.01 s at local time 10 s (e.g. the sender restarted its clock)
  for (int k = 0; k < 20000; ++k) {
    const double local = 0.001 * k;
    sync.Add(local - (local < 10 ? 5.0 : 5.01) - 0.0001, local);
    if (local > 9.0 && local < 10.0) {
      EXPECT_NEAR(sync.offset(), 5.0001, 1e-9);
    }
  }
  EXPECT_NEAR(sync.offset(), 5.0101, 1e-9);
}

TEST(LoopStats, RateAndPeriodQuantiles) {
  LoopStats stats;
  EXPECT_EQ(stats.Figures().ticks, 0u);
  // 1000 periods: 989 of 1 ms, 10 of 3 ms, one of 20 ms
  double t = 0;
  stats.Tick(t);
  for (int k = 0; k < 1000; ++k) {
    t += k < 989 ? 0.001 : (k < 999 ? 0.003 : 0.020);
    stats.Tick(t);
  }
  const LoopFigures f = stats.Figures();
  EXPECT_EQ(f.ticks, 1001u);
  EXPECT_NEAR(f.rate_hz, 1000 / t, 1e-9);
  EXPECT_NEAR(f.p50_ms, 1.0, 0.011);
  EXPECT_NEAR(f.p99_ms, 3.0, 0.011);
  EXPECT_NEAR(f.max_ms, 20.0, 1e-9);
}

}  // namespace
}  // namespace dexmpc
