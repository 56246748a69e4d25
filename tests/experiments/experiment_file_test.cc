// Experiment files (experiment_file.h): the built-in ones load with the times and values they
// state, settings from outside the file change their events, and a bad file is an error naming
// the file, the element and the problem.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../common/temp_path.h"
#include "dexmpc/core/error.h"
#include "dexmpc/experiments/experiment_file.h"
#include "dexmpc/experiments/scenario.h"

namespace dexmpc {
namespace {

using ::testing::HasSubstr;

// A minimal valid experiment; tests add to or replace its parts.
const std::string kHeader = "name = \"t\"\nduration = 4.0\n";
const std::string kFigure = "[[figure]]\nname = \"error_rms_mm\"\nmeasure = \"rms\"\n";

std::string WriteFile(const std::string& text) {
  const std::string path = testing::TestTempPath("experiment", ".toml").string();
  std::ofstream(path) << text;
  return path;
}

// The error a file's loading throws: its element and problem.
InputError LoadError(const std::string& text, const std::vector<EventSetting>& settings = {}) {
  const std::string path = WriteFile(text);
  try {
    LoadExperimentFile(path, settings);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", "", "");
}

TEST(ExperimentFile, TheBuiltInFilesStateTheirTimesAndValues) {
  const ExperimentSpec push = LoadExperimentFile(BuiltInExperimentFile("push"));
  EXPECT_EQ(push.name, "push");
  EXPECT_EQ(push.duration, 10.0);  // 3 s past the arm push at 7 s is less than 10 s
  ASSERT_EQ(push.events.size(), 2u);
  const auto& object = std::get<Push>(push.events[0].action);
  EXPECT_EQ(object.body, "object");
  EXPECT_DOUBLE_EQ(object.force[0], 1.0);
  EXPECT_EQ(push.events[0].until, 4.2);
  const auto& arm = std::get<Push>(push.events[1].action);
  EXPECT_EQ(arm.arm, 1);
  EXPECT_NEAR(arm.force[2], -0.5, 1e-15);  // straight down
  // the figures' windows follow the pushes' ids
  EXPECT_EQ(push.figures[0].name, "object_push_recovered_after_s");
  EXPECT_EQ(push.figures[0].from, 4.2);
  EXPECT_EQ(push.figures[0].until, 7.0);
  EXPECT_EQ(push.figures[0].threshold, Threshold::kAtMost);
  EXPECT_NE(push.task.find("models/phantom_lift/task.xml"), std::string::npos) << push.task;

  const ExperimentSpec lift = LoadExperimentFile(BuiltInExperimentFile("lift-drop"));
  EXPECT_EQ(lift.duration, 12.0);
  EXPECT_EQ(std::get<TargetStep>(lift.events[1].action).offset[2], -0.05);
  ASSERT_EQ(lift.flags.size(), 1u);
  EXPECT_EQ(lift.flags[0].name, "never_dropped");
  for (const std::string& name : ScenarioNames()) EXPECT_EQ(MakeScenario(name)->name(), name);
}

TEST(ExperimentFile, SettingsMoveEventsAndTheWindowsThatNameThem) {
  // a late arm push: the run lasts 3 s past its start, the object push's window ends at it
  const ExperimentSpec late = LoadExperimentFile(BuiltInExperimentFile("push"), {{"arm-push", "at", 9.0}, {"arm-push", "arm", 2}});
  EXPECT_EQ(late.duration, 12.0);
  EXPECT_EQ(late.figures[0].until, 9.0);
  EXPECT_EQ(std::get<Push>(late.events[1].action).arm, 2);
  EXPECT_EQ(MakeScenario("push", {{{"arm-push", "at", 9.0}}})->duration(), 12.0);
}

TEST(ExperimentFile, BadFilesNameTheElementAndTheProblem) {
  const auto expect = [](const std::string& text, const std::string& element, const std::string& problem,
                         const std::vector<EventSetting>& settings = {}) {
    const InputError e = LoadError(text, settings);
    EXPECT_EQ(e.element(), element) << e.what();
    EXPECT_THAT(e.problem(), HasSubstr(problem)) << e.what();
  };
  const std::string push = "[[event]]\nid = \"p\"\nkind = \"push\"\nbody = \"object\"\nforce = 1\nat = 1\nlength = 0.2\n";
  expect(kHeader + "[[event]]\nkind = \"juggle\"\nat = 1\n" + kFigure, "event[0].kind", "unknown event 'juggle'");
  expect(kHeader + "[[event]]\nkind = \"target\"\nat = 5\n" + kFigure, "event[0]", "outside the run");
  expect(kHeader + "[[event]]\nkind = \"ramp\"\nat = 1\nuntil = 6\n" + kFigure, "event[0]", "outside the run");
  expect(kHeader + "[[event]]\nkind = \"target\"\nat = 1\nofset = [0, 0, 1]\n" + kFigure, "event[0].ofset", "unknown key");
  expect(kHeader + "[[event]]\nkind = \"target\"\n" + kFigure, "event[0].at", "missing");
  expect(kHeader + "[[event]]\nkind = \"ramp\"\nat = 1\n" + kFigure, "event[0].until", "missing");
  expect(kHeader + "[[event]]\nkind = \"push\"\nforce = 1\nat = 1\nlength = 0.2\n" + kFigure, "event[0].body", "a body or an arm");
  expect(kHeader + "[[event]]\nkind = \"push\"\nbody = \"object\"\nforce = -1\nat = 1\nlength = 0.2\n" + kFigure,
         "event[0].force", "finite number");
  expect(kHeader + push + kFigure + "from = \"q.end\"\n", "figure[0].from", "'q.end' names no time");
  expect(kHeader + push + kFigure + "from = \"p.end\"\nuntil = \"p.start\"\n", "figure[0]", "is empty");
  expect(kHeader + kFigure + "until = 5\n", "figure[0]", "ends after the run");
  expect(kHeader + kFigure + "measure2 = 1\n", "figure[0].measure2", "unknown key");
  expect(kHeader + "[[figure]]\nname = \"e\"\nmeasure = \"median\"\n", "figure[0].measure", "unknown measure");
  expect(kHeader + "[[figure]]\nname = \"x\"\nmeasure = \"rms\"\n", "figure", "error_rms_mm");
  expect(kHeader, "figure", "missing");
  expect(kHeader + "[[figure]]\nname = \"error_rms_mm\"\nmeasure = \"worst\"\nof = [\"hold\"]\n", "figure[0].of",
         "'hold' is not a figure defined before");
  expect(kHeader + kFigure + "[[flag]]\nname = \"f\"\nmet = [\"error_rms_mm\"]\n", "flag[0].met", "no threshold");
  expect(kHeader + kFigure + "below = 1\nat_most = 2\n", "figure[0].at_most", "one threshold");
  expect(kHeader + "mode = \"fast\"\n" + kFigure, "mode", "lockstep or realtime");
  expect(kHeader + push + kFigure, "event 'q'", "no event has this id", {{"q", "force", 2}});
  const std::string turn = "[[event]]\nkind = \"turn\"\nat = 1\nuntil = 2\n";
  expect(kHeader + turn + kFigure, "event[0].kind", "yaw_deg (turn to it) or rate_deg_s (turn at it), one of them");
  expect(kHeader + turn + "yaw_deg = 90\nrate_deg_s = 10\n" + kFigure, "event[0].kind", "one of them");
  expect(kHeader + turn + "rate_deg_s = 1000\n" + kFigure, "event[0].rate_deg_s", "finite number");
  expect(kHeader + "[[event]]\nkind = \"turn\"\nat = 1\nyaw_deg = 90\n" + kFigure, "event[0].until", "missing");
  expect(kHeader + kFigure + "error = \"roll\"\n", "figure[0].error", "(known: height, planar, target, tilt, yaw)");
  expect(kHeader + "[[figure]]\nname = \"error_rms_mm\"\nmeasure = \"recovery\"\nerror = \"yaw\"\ntolerance_mm = 1\n",
         "figure[0].error", "not an angle");
  // the run's length is bounded however the events ask for it (no run of 1e7 s is allocated)
  expect(kHeader + "[[event]]\nkind = \"target\"\nat = 1e7\n" + kFigure, "event[0].at", "[0, 3600]");
  expect(kHeader + "duration_after_events = 3000\n[[event]]\nkind = \"target\"\nat = 1000\n" + kFigure, "event[0].at",
         "longer than its maximum 3600");
  expect(kHeader + push + kFigure, "event[0].at", "[0, 3600]", {{"p", "at", 1e7}});
  // a setting is checked as the file's own value would be
  expect(kHeader + push + kFigure, "event[0].force", "finite number", {{"p", "force", -2}});
}

// Every experiment file of the tree loads: the built-in ones and the examples.
TEST(ExperimentFile, EveryFileInTheTreeLoads) {
  int files = 0;
  for (const char* dir : {"models/phantom_lift/experiments", "models/phantom_rotate/experiments", "examples/experiments"}) {
    for (const auto& entry : std::filesystem::directory_iterator(std::string(DEXMPC_SOURCE_DIR) + "/" + dir)) {
      if (entry.path().extension() != ".toml") continue;
      EXPECT_NO_THROW(MakeScenario(entry.path().string())) << entry.path();
      ++files;
    }
  }
  EXPECT_GE(files, 7);
}

TEST(ExperimentFile, UnknownExperimentsAreErrors) {
  EXPECT_THROW(MakeScenario("juggle"), InputError);
  try {
    LoadExperimentFile("/nonexistent/experiment.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/experiment.toml");
  }
}

}  // namespace
}  // namespace dexmpc
