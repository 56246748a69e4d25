// Recorded planner states: the decorator records what the planner is given, files round-trip to
// the bit, and a bad file gets an error naming the file and the line.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/planners/state_recording.h"

namespace dexmpc {
namespace {

const std::string kCartPole = std::string(DEXMPC_SOURCE_DIR) + "/models/cartpole/task.xml";

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("dexmpc_state_recording_" + name)).string();
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

InputError ReadError(const mjModel* m, const std::string& path) {
  try {
    ReadPlannerStates(m, path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << path;
  return InputError(path, "", "");
}

TEST(StateRecording, RecordsTheStatesThePlannerIsGivenAndRoundTripsThem) {
  const Task task = LoadTask(kCartPole);
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 1);
  RecordingPlanner recorder(&planner);
  PlannerState s;
  s.Allocate(task.model.get());
  for (int i = 0; i < 3; ++i) {
    s.time = 0.01 * i + 1.0 / 3.0;  // not a short decimal: the file must keep every bit
    s.state[1] = 0.1 * i - 1e-17;
    recorder.SetState(s);
    recorder.Iterate();
  }
  ASSERT_EQ(recorder.states().size(), 3u);
  EXPECT_EQ(recorder.states()[2].state[1], s.state[1]);
  // the planner behind it got the same states: its plan starts at the last one
  EXPECT_EQ(planner.nominal().start_time, s.time);

  const std::string path = TempPath("roundtrip.csv");
  WritePlannerStates(path, "three cart-pole states", recorder.states());
  const std::vector<PlannerState> back = ReadPlannerStates(task.model.get(), path);
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].time, recorder.states()[i].time);
    EXPECT_EQ(back[i].state, recorder.states()[i].state);
    EXPECT_EQ(back[i].mocap_pos, recorder.states()[i].mocap_pos);
    EXPECT_EQ(back[i].mocap_quat, recorder.states()[i].mocap_quat);
  }
}

TEST(StateRecording, BadFilesNameTheFileAndTheLine) {
  const Task task = LoadTask(kCartPole);
  const mjModel* m = task.model.get();
  PlannerState s;
  s.Allocate(m);
  const std::string good = TempPath("good.csv");
  WritePlannerStates(good, "one state", {s});
  std::string row;
  std::getline(std::ifstream(good).ignore(1 << 20, '\n'), row);  // the data row after the comment

  const std::string bad_number = WriteFile("bad_number.csv", "# c\n" + row + "\n0.5,abc" + row.substr(row.find(',')) + "\n");
  InputError e = ReadError(m, bad_number);
  EXPECT_EQ(e.file(), bad_number);
  EXPECT_EQ(e.element(), "line 3");
  EXPECT_NE(e.problem().find("not a number: 'abc"), std::string::npos) << e.what();

  // a number followed by anything else is not a number either
  e = ReadError(m, WriteFile("trailing.csv", "0.5x" + row.substr(row.find(',')) + "\n"));
  EXPECT_EQ(e.element(), "line 1");
  EXPECT_NE(e.problem().find("not a number: '0.5x'"), std::string::npos) << e.what();

  const std::string short_row = WriteFile("short.csv", row + ",1\n");
  e = ReadError(m, short_row);
  EXPECT_EQ(e.element(), "line 1");
  EXPECT_NE(e.problem().find("where the model needs"), std::string::npos) << e.what();

  e = ReadError(m, WriteFile("empty.csv", "# nothing\n\n"));
  EXPECT_EQ(e.problem(), "no states");

  e = ReadError(m, TempPath("missing.csv"));
  EXPECT_EQ(e.problem(), "cannot read the file");
}

}  // namespace
}  // namespace dexmpc
