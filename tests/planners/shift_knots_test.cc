// Values per knot shifted to a later start: knot t takes knot t + shift's, the last repeats.
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/planners/policy.h"

namespace dexmpc {
namespace {

TEST(ShiftKnotsEarlier, KnotTTakesKnotTPlusShiftsValuesAndTheLastRepeats) {
  // 5 knots of width 2: knot k holds {10 k, 10 k + 1}
  std::vector<double> v = {0, 1, 10, 11, 20, 21, 30, 31, 40, 41};
  ShiftKnotsEarlier(v.data(), 5, 2, 2);
  EXPECT_EQ(v, (std::vector<double>{20, 21, 30, 31, 40, 41, 40, 41, 40, 41}));
  ShiftKnotsEarlier(v.data(), 5, 2, 0);  // no shift: unchanged
  EXPECT_EQ(v, (std::vector<double>{20, 21, 30, 31, 40, 41, 40, 41, 40, 41}));
  std::vector<double> w = {1, 2, 3};
  ShiftKnotsEarlier(w.data(), 3, 1, 7);  // beyond the horizon: the last knot everywhere
  EXPECT_EQ(w, (std::vector<double>{3, 3, 3}));
}

}  // namespace
}  // namespace dexmpc
