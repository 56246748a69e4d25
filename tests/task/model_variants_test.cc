// The planning and world variants of the platform share their kinematics, and the committed
// models are what the generator writes.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "dexmpc/core/model.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

const std::string kDir = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/";

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ModelVariants, SameFingertipPositionsForTheSameJointAngles) {
  const ModelPtr planning = LoadModel(kDir + "planning.xml");
  const ModelPtr world = LoadModel(kDir + "world.xml");
  ASSERT_EQ(planning->nq, world->nq);
  DataPtr dp = MakeData(planning.get());
  DataPtr dw = MakeData(world.get());
  std::mt19937 rng(20);
  for (int trial = 0; trial < 20; ++trial) {
    for (int j = 0; j < planning->njnt; ++j) {
      if (planning->jnt_type[j] != mjJNT_HINGE) continue;
      std::uniform_real_distribution<double> angle(planning->jnt_range[2 * j], planning->jnt_range[2 * j + 1]);
      const double q = angle(rng);
      dp->qpos[planning->jnt_qposadr[j]] = q;
      dw->qpos[world->jnt_qposadr[j]] = q;
    }
    mj_kinematics(planning.get(), dp.get());
    mj_kinematics(world.get(), dw.get());
    for (int i = 0; i < 4; ++i) {
      const std::string name = "arm" + std::to_string(i) + "_tip";
      const int sp = mj_name2id(planning.get(), mjOBJ_SITE, name.c_str());
      const int sw = mj_name2id(world.get(), mjOBJ_SITE, name.c_str());
      ASSERT_GE(sp, 0);
      ASSERT_GE(sw, 0);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(dp->site_xpos[3 * sp + k], dw->site_xpos[3 * sw + k], 1e-9) << name;
      }
    }
  }
}

TEST(ModelVariants, PlanningLinksWeighOneKilogramAndTheWorldsAreLight) {
  const ModelPtr planning = LoadModel(kDir + "planning.xml");
  const ModelPtr world = LoadModel(kDir + "world.xml");
  for (int i = 0; i < 4; ++i) {
    const std::string shin = "arm" + std::to_string(i) + "_shin";
    EXPECT_DOUBLE_EQ(planning->body_mass[mj_name2id(planning.get(), mjOBJ_BODY, shin.c_str())], 1.0);
    EXPECT_LT(world->body_mass[mj_name2id(world.get(), mjOBJ_BODY, shin.c_str())], 0.2);
  }
  EXPECT_DOUBLE_EQ(planning->opt.timestep, 0.01);
  EXPECT_LE(world->opt.timestep, 0.001);
}

TEST(ModelVariants, CommittedModelsMatchTheGenerator) {
  const auto out = testing::TestTempPath("generated_models");
  std::filesystem::remove_all(out);
  const std::string command = "python3 " + std::string(DEXMPC_SOURCE_DIR) +
                              "/tools/models/generate_phantom.py " + out.string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* platform : {"phantom", "phantom3"}) {
    for (const char* name : {"planning.xml", "world.xml"}) {
      const std::string file = std::string(platform) + "/" + name;
      EXPECT_EQ(Read((out / file).string()), Read(std::string(DEXMPC_SOURCE_DIR) + "/models/" + file))
          << file << " differs from the generator's output: run tools/models/generate_phantom.py";
    }
  }
}

}  // namespace
}  // namespace dexmpc
