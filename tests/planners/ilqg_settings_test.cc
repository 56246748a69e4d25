// Planner settings come from the task's <custom> numeric fields, with clear errors.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/planners/ilqg/settings.h"

namespace dexmpc {
namespace {

std::string WriteModel(const std::string& name, const std::string& custom) {
  const auto path = std::filesystem::temp_directory_path() / ("dexmpc_settings_" + name + ".xml");
  std::ofstream(path) << "<mujoco><worldbody><body><joint/><geom size='0.1'/></body></worldbody><custom>"
                      << custom << "</custom></mujoco>";
  return path.string();
}

TEST(IlqgSettings, DefaultsAndOverrides) {
  const std::string path = WriteModel("ok", R"(<numeric name="planner:horizon" data="12"/><numeric name="planner:fd_centered" data="1"/>)");
  const ModelPtr m = LoadModel(path);
  const IlqgSettings s = ReadIlqgSettings(m.get(), path);
  EXPECT_EQ(s.horizon, 12);
  EXPECT_EQ(s.fd_centered, 1);
  EXPECT_EQ(s.iterations, IlqgSettings{}.iterations);
}

TEST(IlqgSettings, UnknownSettingIsNamed) {
  const std::string path = WriteModel("typo", R"(<numeric name="planner:horizn" data="3"/>)");
  const ModelPtr m = LoadModel(path);
  try {
    ReadIlqgSettings(m.get(), path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.element(), "<numeric name=\"planner:horizn\">");
    EXPECT_NE(e.problem().find("unknown setting"), std::string::npos);
  }
}

TEST(IlqgSettings, OutOfRangeValueIsNamed) {
  const std::string path = WriteModel("range", R"(<numeric name="planner:horizon" data="-4"/>)");
  const ModelPtr m = LoadModel(path);
  EXPECT_THROW(ReadIlqgSettings(m.get(), path), InputError);
}

// Every skip-th running knot and the last; a multiple of skip closer than skip/2 to the last is
// left to the interpolation (skip 4: 28 goes, skip 3: 27 stays).
TEST(DifferentiatedKnots, EverySkipthKnotAndTheLast) {
  EXPECT_EQ(DifferentiatedKnots(30, 4), (std::vector<int>{0, 4, 8, 12, 16, 20, 24, 29}));
  EXPECT_EQ(DifferentiatedKnots(30, 3), (std::vector<int>{0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 29}));
  EXPECT_EQ(DifferentiatedKnots(31, 4), (std::vector<int>{0, 4, 8, 12, 16, 20, 24, 28, 30}));
  EXPECT_EQ(DifferentiatedKnots(30, 100), (std::vector<int>{0, 29}));
  EXPECT_EQ(DifferentiatedKnots(2, 4), (std::vector<int>{0, 1}));
  EXPECT_EQ(DifferentiatedKnots(1, 4), (std::vector<int>{0}));
  const std::vector<int> every = DifferentiatedKnots(30, 1);
  ASSERT_EQ(every.size(), 30u);
  for (int t = 0; t < 30; ++t) EXPECT_EQ(every[t], t);
}

}  // namespace
}  // namespace dexmpc
