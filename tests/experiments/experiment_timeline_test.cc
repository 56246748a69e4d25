// An experiment file's timeline played on a short closed loop (the planning model as its own world,
// lockstep): ramps and Lissajous paths move the target as the format says, an object change
// reaches the world's model mid-run, and events on what the world does not have are errors naming
// the event; turns turn the target's yaw.
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "../common/temp_path.h"
#include "dexmpc/core/error.h"
#include "dexmpc/experiments/metrics.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
const std::string kFigure = "[[figure]]\nname = \"error_rms_mm\"\nmeasure = \"rms\"\n";

class ExperimentTimelineTest : public ::testing::Test {
 protected:
  // Runs the experiment `text` (a file's contents) on the planning model; the loop stays for checks.
  // `after_script`, when given, sees the loop at every step once the timeline has played.
  ScenarioResult Run(const std::string& text, const Script& after_script = nullptr) {
    const std::string path = testing::TestTempPath("timeline", ".toml").string();
    std::ofstream(path) << text;
    std::unique_ptr<Scenario> scenario = MakeScenario(path);
    ClosedLoopSettings settings;
    settings.duration = scenario->duration();
    loop_ = std::make_unique<ClosedLoop>(task_, &plant_, &agent_, settings);
    loop_->Run([&](double t, ClosedLoop& l) {
      scenario->Script(t, l);
      if (after_script) after_script(t, l);
    });
    return scenario->Summarize(*loop_);
  }
  // The logged target at the sample nearest to time t.
  const double* TargetAt(double t) const {
    const RunSample* best = &loop_->samples().front();
    for (const RunSample& s : loop_->samples()) {
      if (std::abs(s.time - t) < std::abs(best->time - t)) best = &s;
    }
    EXPECT_NEAR(best->time, t, 1e-6);
    return best->target;
  }

  const Task task_ = LoadTask(kLift);
  IlqgPlanner planner_{task_, ReadIlqgSettings(task_.model.get(), task_.path), 1};
  Agent agent_{&planner_, AgentSettings{}};
  TorquePlant plant_{task_};
  std::unique_ptr<ClosedLoop> loop_;
};

TEST_F(ExperimentTimelineTest, RampsAndPathsMoveTheTargetAsTheFormatSays) {
  Run("name = \"paths\"\nduration = 0.4\n"
      "[[event]]\nkind = \"ramp\"\nat = 0.05\nuntil = 0.15\noffset = [0, 0, -0.02]\n"
      "[[event]]\nkind = \"lissajous\"\nat = 0.2\nuntil = 0.35\noffset = [0, 0, -0.02]\n"
      "amplitude = [0.01, 0.02, 0]\nfrequency = [2, 1, 0]\nphase_deg = [0, 90, 0]\n" +
      kFigure);
  const double* origin = TargetAt(0.0);
  const double o[3] = {origin[0], origin[1], origin[2]};
  EXPECT_NEAR(TargetAt(0.10)[2], o[2] - 0.01, 1e-12);  // half way down the ramp
  EXPECT_NEAR(TargetAt(0.18)[2], o[2] - 0.02, 1e-15);  // its end, held
  // per axis: amplitude * (sin(2 pi f t + phase) - sin(phase)) from the offset
  const double t = 0.3 - 0.2;
  EXPECT_NEAR(TargetAt(0.3)[0], o[0] + 0.01 * std::sin(2 * std::numbers::pi * 2 * t), 1e-12);
  EXPECT_NEAR(TargetAt(0.3)[1], o[1] + 0.02 * (std::cos(2 * std::numbers::pi * t) - 1), 1e-12);
  EXPECT_NEAR(TargetAt(0.3)[2], o[2] - 0.02, 1e-15);
  EXPECT_NEAR(TargetAt(0.38)[0], TargetAt(0.35)[0], 1e-12);  // stays where the path ended
}

// A path's target comes with its velocity (the planner moves the target along it over its
// horizon): the derivative of the path where it is, and zero once it has ended; a step's is zero.
TEST_F(ExperimentTimelineTest, PathsGiveTheTargetsVelocityAndStepsNone) {
  struct Seen {
    double t, pos[3], vel[3];
  };
  std::vector<Seen> seen;
  Run("name = \"paths\"\nduration = 0.5\n"
      "[[event]]\nkind = \"ramp\"\nat = 0.05\nuntil = 0.15\noffset = [0, 0, -0.02]\n"
      "[[event]]\nkind = \"circle\"\nat = 0.2\nuntil = 0.3\nradius = 0.03\nfrequency = 2\n"
      "[[event]]\nkind = \"lissajous\"\nat = 0.32\nuntil = 0.42\noffset = [0, 0, -0.02]\n"
      "amplitude = [0.01, 0.02, 0.005]\nfrequency = [2, 1, 3]\nphase_deg = [0, 90, 30]\n"
      "[[event]]\nkind = \"target\"\nat = 0.46\noffset = [0, 0, 0.01]\n" +
          kFigure,
      [&](double t, ClosedLoop& l) {
        Seen s{t, {}, {}};
        mju_copy3(s.pos, l.target());
        mju_copy3(s.vel, l.target_velocity());
        seen.push_back(s);
      });
  ASSERT_GT(seen.size(), 40u);  // a step every 10 ms
  const auto moving = [](double t) {
    return (t >= 0.05 && t < 0.15) || (t >= 0.2 && t <= 0.3) || (t >= 0.32 && t <= 0.42);
  };
  int compared = 0;
  for (size_t i = 1; i + 1 < seen.size(); ++i) {
    const Seen &before = seen[i - 1], &now = seen[i], &after = seen[i + 1];
    if (!moving(before.t) || !moving(after.t) || !moving(now.t)) {
      if (!moving(now.t)) {
        for (int k = 0; k < 3; ++k) EXPECT_EQ(now.vel[k], 0.0) << "t " << now.t << " axis " << k;
      }
      continue;
    }
    // the central difference of the path's positions, to its truncation error over the two 10 ms
    // steps (at most 1e-3 m/s, the circle's; the paths' speeds are 0.1-0.4 m/s)
    for (int k = 0; k < 3; ++k) {
      const double difference = (after.pos[k] - before.pos[k]) / (after.t - before.t);
      EXPECT_NEAR(now.vel[k], difference, 2e-3) << "t " << now.t << " axis " << k;
    }
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

// A turn to a yaw ramps the target's yaw linearly from where it is, with its rate, and stands
// still at its end; a turn at a rate turns on from there until its `until`. The target's
// orientation reaches the planner's state (the target's quaternion and angular velocity) and the
// log.
TEST_F(ExperimentTimelineTest, TurnsMoveTheTargetsYawAsTheFormatSays) {
  struct Seen {
    double t, yaw, rate;
    double state_time, state_quat[4], state_angvel[3];  // the state the planner was last given
  };
  std::vector<Seen> seen;
  Run("name = \"turns\"\nduration = 0.5\n"
      "[[event]]\nkind = \"turn\"\nat = 0.05\nuntil = 0.15\nyaw_deg = 30\n"
      "[[event]]\nkind = \"turn\"\nat = 0.25\nuntil = 0.4\nrate_deg_s = -100\n" +
          kFigure,
      [&](double t, ClosedLoop& l) {
        Seen s{t, l.target_yaw(), l.target_yaw_rate(), l.state().time, {}, {}};
        const int target = task_.platform.target_mocap();
        mju_copy4(s.state_quat, l.state().mocap_quat.data() + 4 * target);
        mju_copy3(s.state_angvel, l.state().mocap_angvel.data() + 3 * target);
        seen.push_back(s);
      });
  const double degree = std::numbers::pi / 180;
  const auto at = [&](double t) -> const Seen& {
    const Seen* best = &seen.front();
    for (const Seen& s : seen) {
      if (std::abs(s.t - t) < std::abs(best->t - t)) best = &s;
    }
    EXPECT_NEAR(best->t, t, 1e-6);
    return *best;
  };
  EXPECT_EQ(at(0.03).yaw, 0.0);
  EXPECT_NEAR(at(0.10).yaw, 15 * degree, 1e-12);  // half way to 30 degrees
  EXPECT_NEAR(at(0.10).rate, 30 * degree / 0.1, 1e-12);
  EXPECT_NEAR(at(0.20).yaw, 30 * degree, 1e-12);
  EXPECT_EQ(at(0.20).rate, 0.0);
  EXPECT_NEAR(at(0.35).yaw, 30 * degree - 100 * degree * 0.1, 1e-12);  // turning at -100 deg/s
  EXPECT_NEAR(at(0.35).rate, -100 * degree, 1e-12);
  EXPECT_NEAR(at(0.45).yaw, 30 * degree - 100 * degree * 0.15, 1e-12);  // stopped at its until
  EXPECT_EQ(at(0.45).rate, 0.0);
  // the planner's state (given at the step before: the script plays first) has the turned
  // target: the task's orientation (upright) turned about z, and the turn's rate
  for (const double t : {0.10, 0.35}) {
    const Seen& given = at(t);
    const Seen& when = at(given.state_time);
    EXPECT_NEAR(given.state_quat[0], std::cos(when.yaw / 2), 1e-12) << t;
    EXPECT_NEAR(given.state_quat[3], std::sin(when.yaw / 2), 1e-12) << t;
    EXPECT_EQ(given.state_angvel[0], 0.0);
    EXPECT_EQ(given.state_angvel[2], when.rate) << t;
  }
  // the samples carry the target's orientation: an object at yaw 0 is the target's yaw behind it
  int sampled = 0;
  for (const RunSample& r : loop_->samples()) {
    if (r.time < 0.06 || r.time > 0.44) continue;
    RunSample unturned = r;
    const double identity[4] = {1, 0, 0, 0};
    mju_copy4(unturned.truth.object_quat, identity);
    EXPECT_NEAR(YawError(unturned), -at(r.time).yaw, 1e-12) << r.time;
    ++sampled;
  }
  EXPECT_GT(sampled, 30);
}

TEST_F(ExperimentTimelineTest, AnObjectChangeReachesTheWorldMidRun) {
  const int object = mj_name2id(plant_.world_model(), mjOBJ_BODY, "object");
  ASSERT_GE(object, 0);
  const double before = plant_.world_model()->body_mass[object];
  Run("name = \"heavier\"\nduration = 0.1\n"
      "[[event]]\nkind = \"change-object\"\nat = 0.05\nmass_kg = 0.35\n" + kFigure);
  EXPECT_NE(before, 0.35);
  EXPECT_DOUBLE_EQ(plant_.world_model()->body_mass[object], 0.35);
  EXPECT_DOUBLE_EQ(task_.model->body_mass[object], before);  // the planner's model keeps its own
}

TEST_F(ExperimentTimelineTest, EventsOnWhatTheWorldLacksNameTheEvent) {
  const auto expect = [&](const std::string& event, const std::string& element, const std::string& problem) {
    try {
      Run("name = \"bad\"\nduration = 0.1\n[[event]]\nat = 0.05\n" + event + kFigure);
      ADD_FAILURE() << "no error for " << event;
    } catch (const InputError& e) {
      EXPECT_EQ(e.element(), element) << e.what();
      EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
      EXPECT_NE(e.file().find("timeline"), std::string::npos) << e.what();
    }
  };
  expect("kind = \"push\"\nbody = \"anvil\"\nforce = 1\nlength = 0.01\n", "event[0].body", "no body 'anvil'");
  expect("kind = \"move-base\"\narm = 7\nuntil = 0.08\nslide = 0.01\n", "event[0].arm", "the world has 4 arms");
}

}  // namespace
}  // namespace dexmpc
