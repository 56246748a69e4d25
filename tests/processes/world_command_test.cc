// The world process carries out a script's commands on the world it has and refuses, changing
// nothing, what it cannot: a base move of an arm it lacks (arm 99 once crashed the process), a
// force on a body it lacks, values that are not finite.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/experiments/world_access.h"
#include "dexmpc/processes/world_process.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {
namespace {

const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml";

TEST(WorldCommand, TheWorldRefusesWhatItCannotCarryOut) {
  SimulatedWorld world(kWorld);
  SimulatedWorldAccess access(&world);
  const mjModel* m = world.model();
  const int base = world.platform().arm(1).base_mocap;
  const double before[3] = {world.data()->mocap_pos[3 * base], world.data()->mocap_pos[3 * base + 1],
                            world.data()->mocap_pos[3 * base + 2]};
  using net::WorldCommandCode;
  // an arm it lacks, a body it lacks, a pose that is not finite: refused
  EXPECT_FALSE(ApplyWorldCommand({WorldCommandCode::kMoveBase, 99, {0.1, 0, 0, 1, 0, 0, 0}}, &access, m, world.num_arms()));
  EXPECT_FALSE(ApplyWorldCommand({WorldCommandCode::kMoveBase, -1, {0.1, 0, 0, 1, 0, 0, 0}}, &access, m, world.num_arms()));
  EXPECT_FALSE(ApplyWorldCommand({WorldCommandCode::kApplyForce, m->nbody, {1, 0, 0}}, &access, m, world.num_arms()));
  EXPECT_FALSE(ApplyWorldCommand({WorldCommandCode::kMoveBase, 1, {NAN, 0, 0, 1, 0, 0, 0}}, &access, m, world.num_arms()));
  EXPECT_FALSE(ApplyWorldCommand({WorldCommandCode::kSetTarget, 0, {0, 0, INFINITY, 1, 0, 0, 0}}, &access, m, world.num_arms()));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(world.data()->mocap_pos[3 * base + k], before[k]) << k;
  // what it has: carried out
  EXPECT_TRUE(ApplyWorldCommand({WorldCommandCode::kMoveBase, 1, {0.01, 0.23, 0, 1, 0, 0, 0}}, &access, m, world.num_arms()));
  EXPECT_DOUBLE_EQ(world.data()->mocap_pos[3 * base], 0.01);
  EXPECT_TRUE(ApplyWorldCommand({WorldCommandCode::kSetTarget, 0, {0, 0, 0.12, 1, 0, 0, 0}}, &access, m, world.num_arms()));
  EXPECT_DOUBLE_EQ(world.data()->mocap_pos[3 * world.platform().target_mocap() + 2], 0.12);
}

}  // namespace
}  // namespace dexmpc
