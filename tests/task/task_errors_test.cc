// Bad task files give one clear error naming the file, the element and the problem.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/task/task.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

// A small valid task with one sensor, in which `cost` replaces the cost terms.
std::string WriteTask(const std::string& name, const std::string& cost, const std::string& extra = "") {
  const auto dir = testing::TestTempPath("task_errors");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (name + ".xml")).string();
  std::ofstream(path) << R"(<mujoco>
  <worldbody><body name="b"><joint name="j" type="slide"/><geom size="0.1" mass="1"/></body></worldbody>
  <actuator><motor joint="j"/></actuator>
  <sensor><jointpos name="pos" joint="j"/><framepos name="frame" objtype="body" objname="b"/></sensor>
  <custom>)" << cost << extra << R"(</custom>
</mujoco>)";
  return path;
}

// Loads the task and returns the error, failing the test if there is none.
InputError LoadError(const std::string& path) {
  try {
    LoadTask(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << path;
  return InputError(path, "", "");
}

TEST(TaskErrors, ValidTaskLoads) {
  const std::string path = WriteTask("valid", R"(<text name="cost:a" data="sensor=pos; norm=quadratic; weight=1"/>)");
  EXPECT_EQ(LoadTask(path).cost.num_terms(), 1);
}

TEST(TaskErrors, MissingSensor) {
  const std::string path = WriteTask("missing", R"(<text name="cost:a" data="sensor=velocity; weight=1"/>)");
  const InputError e = LoadError(path);
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.element(), "<text name=\"cost:a\">");
  EXPECT_NE(e.problem().find("sensor 'velocity' is not in the model"), std::string::npos) << e.what();
}

TEST(TaskErrors, UnknownNorm) {
  const InputError e = LoadError(WriteTask("norm", R"(<text name="cost:a" data="sensor=pos; norm=l7; weight=1"/>)"));
  EXPECT_NE(e.problem().find("unknown norm 'l7'"), std::string::npos) << e.what();
}

TEST(TaskErrors, ComponentOutOfRange) {
  const InputError e =
      LoadError(WriteTask("component", R"(<text name="cost:a" data="sensor=frame; components=0 3; weight=1"/>)"));
  EXPECT_NE(e.problem().find("component 3 is out of range"), std::string::npos) << e.what();
}

TEST(TaskErrors, NegativeWeight) {
  const InputError e = LoadError(WriteTask("weight", R"(<text name="cost:a" data="sensor=pos; weight=-2"/>)"));
  EXPECT_NE(e.problem().find("weight must be a finite number >= 0"), std::string::npos) << e.what();
}

TEST(TaskErrors, SmoothNormWithoutP) {
  const InputError e = LoadError(WriteTask("p", R"(<text name="cost:a" data="sensor=pos; norm=smooth_l2; weight=1"/>)"));
  EXPECT_NE(e.problem().find("needs a smoothing 'p'"), std::string::npos) << e.what();
}

TEST(TaskErrors, SensorsOfDifferentSizeCannotBeSubtracted) {
  const InputError e = LoadError(WriteTask("minus", R"(<text name="cost:a" data="sensor=frame - pos; weight=1"/>)"));
  EXPECT_NE(e.problem().find("cannot be subtracted"), std::string::npos) << e.what();
}

TEST(TaskErrors, AngleNormNeedsTwoOrThreeComponents) {
  const InputError e = LoadError(WriteTask("angle", R"(<text name="cost:a" data="sensor=pos; norm=smooth_angle; p=0.1; weight=1"/>)"));
  EXPECT_NE(e.problem().find("dimension 2 or 3, this one has 1"), std::string::npos) << e.what();
}

TEST(TaskErrors, UnknownKey) {
  const InputError e = LoadError(WriteTask("key", R"(<text name="cost:a" data="sensor=pos; wieght=1"/>)"));
  EXPECT_NE(e.problem().find("unknown key 'wieght'"), std::string::npos) << e.what();
}

TEST(TaskErrors, NoCostTerm) {
  const InputError e = LoadError(WriteTask("none", ""));
  EXPECT_NE(e.problem().find("no cost term"), std::string::npos) << e.what();
}

TEST(TaskErrors, ModelThatDoesNotParse) {
  const auto path = testing::TestTempPath("task_errors") / "broken.xml";
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << "<mujoco><worldbody><body></mujoco>";
  const InputError e = LoadError(path.string());
  EXPECT_EQ(e.file(), path.string());
  EXPECT_FALSE(e.problem().empty());
}

TEST(TaskErrors, MissingFile) {
  const InputError e = LoadError("/nonexistent/task.xml");
  EXPECT_EQ(e.file(), "/nonexistent/task.xml");
}

TEST(TaskErrors, CalibrationIsResolvedBesideTheTaskAndMustExist) {
  const std::string cost = R"(<text name="cost:a" data="sensor=pos; norm=quadratic; weight=1"/>)";
  const std::string path = WriteTask("calibrated", cost, R"(<text name="task:calibration" data="arms.toml"/>)");
  const std::string beside = (std::filesystem::path(path).parent_path() / "arms.toml").string();
  std::filesystem::remove(beside);
  const InputError e = LoadError(path);
  EXPECT_EQ(e.element(), "<text name=\"task:calibration\">");
  EXPECT_NE(e.problem().find("arms.toml' does not exist"), std::string::npos) << e.what();
  std::ofstream(beside) << "version = 1\n";
  EXPECT_EQ(LoadTask(path).calibration_path, beside);
  EXPECT_TRUE(LoadTask(WriteTask("uncalibrated", cost)).calibration_path.empty());
}

}  // namespace
}  // namespace dexmpc
