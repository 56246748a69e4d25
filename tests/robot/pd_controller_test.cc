// The PD position controller against hand-computed torques, its velocity estimate, and the
// multi-arm loop against a fake driver.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/phantom_kinematics.h"
#include "dexmpc/robot/position_controller.h"

namespace dexmpc {
namespace {

EncoderSample SampleAt(double time, const JointArray& phantom_angles, const ArmCalibration& c) {
  return {time, AnglesToCounts(phantom_angles, c)};
}

// What the controller reads of those angles: the middle of their counts (encoder_model.h).
JointArray Reading(const JointArray& phantom_angles, const ArmCalibration& c) {
  const CountArray counts = AnglesToCounts(phantom_angles, c);
  JointArray read;
  for (int j = 0; j < kArmJoints; ++j) read[j] = (counts[j] - c[j].zero_counts + 0.5) / c[j].CountsPerRadian();
  return read;
}

JointArray Plus(const JointArray& a, const JointArray& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

TEST(PdController, ZeroErrorGivesZeroTorque) {
  PdController pd;
  const ArmCalibration& c = pd.settings().calibration;
  const JointArray p = {100 / c[0].CountsPerRadian(), 3000 / c[1].CountsPerRadian(), 9000 / c[2].CountsPerRadian()};
  JointTarget target;
  target.position = ToModelJoints(Reading(p, c));  // the target is where the encoders say it is
  const MotorCommand command = pd.Update(SampleAt(0.5, p, c), target);
  EXPECT_DOUBLE_EQ(command.time, 0.5);
  for (int j = 0; j < kArmJoints; ++j) EXPECT_NEAR(command.torque[j], 0, 1e-12);
}

TEST(PdController, PositionErrorInPhantomJoints) {
  PdSettings settings;
  settings.kd = {0.2, 0.3, 0.05};
  PdController pd(settings);
  const JointArray p = {0, 0, 0};
  // targets relative to the reading (half a count from p)
  const JointArray here = ToModelJoints(Reading(p, settings.calibration));
  JointTarget target;
  // the model shin 0.1 rad ahead with the thigh in place: only the Phantom shin is off
  target.position = Plus(here, {0, 0, 0.1});
  MotorCommand command = pd.Update(SampleAt(0, p, settings.calibration), target);
  EXPECT_NEAR(command.torque[0], 0, 1e-12);
  EXPECT_NEAR(command.torque[1], 0, 1e-12);
  EXPECT_NEAR(command.torque[2], 10 * 0.05 * 0.1, 1e-12);
  // the model thigh 0.1 ahead, shin relative angle kept: the Phantom shin must follow it
  pd.Reset();
  target.position = Plus(here, {0, 0.1, 0.1});
  command = pd.Update(SampleAt(0, p, settings.calibration), target);
  EXPECT_NEAR(command.torque[1], 10 * 0.3 * 0.1, 1e-12);
  EXPECT_NEAR(command.torque[2], 0, 1e-12);
  // velocity target, same mapping; feedforward scaled and transformed by Tᵀ
  pd.Reset();
  target = {};
  target.position = here;
  target.velocity = {0.5, 0.0, 1.0};
  target.torque = {0.1, 0.2, 0.3};
  PdSettings ff = settings;
  ff.feedforward_scale = 0.5;
  PdController pd_ff(ff);
  command = pd_ff.Update(SampleAt(0, p, settings.calibration), target);
  EXPECT_NEAR(command.torque[0], 0.2 * 0.5 + 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(command.torque[1], 0.3 * 0.0 + 0.5 * (0.2 + 0.3), 1e-12);
  EXPECT_NEAR(command.torque[2], 0.05 * 1.0 + 0.5 * 0.3, 1e-12);
}

TEST(PdController, VelocityEstimateFollowsARamp) {
  PdSettings settings;
  settings.velocity_cutoff_hz = 50;
  PdController pd(settings);
  const JointArray rate = {0.7, -1.3, 2.0};
  const double dt = 0.001;
  JointTarget target;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * dt;
    pd.Update(SampleAt(t, {rate[0] * t, rate[1] * t, rate[2] * t}, settings.calibration), target);
  }
  for (int j = 0; j < kArmJoints; ++j) {
    // quantization: one count per sample is 0.15 rad/s of raw difference, smoothed by the filter
    EXPECT_NEAR(pd.velocities()[j], rate[j], 0.05) << j;
  }
  const JointArray model_velocity = pd.model_velocities();
  EXPECT_NEAR(model_velocity[2], rate[1] + rate[2], 0.1);
  // a repeated sample is not differentiated again
  const JointArray before = pd.velocities();
  pd.Update(SampleAt(0.2, {rate[0] * 0.2, rate[1] * 0.2, rate[2] * 0.2}, settings.calibration), target);
  EXPECT_EQ(pd.velocities(), before);
}

TEST(PdController, FilterCutoffSetsTheLag) {
  // a step in velocity: after one time constant the estimate reaches 1 - 1/e of it
  PdSettings settings;
  settings.velocity_cutoff_hz = 20;
  settings.calibration[0].lines = 1e6;  // fine encoder: no quantization
  PdController pd(settings);
  const double tau = 1 / (2 * std::numbers::pi * 20);
  const double dt = 0.0005;
  JointTarget target;
  const int steps = static_cast<int>(std::round(tau / dt));
  // at rest for two samples (the velocity starts at their difference, 0), then 1 rad/s
  pd.Update(SampleAt(0, {0, 0, 0}, settings.calibration), target);
  for (int k = 0; k <= steps; ++k) {
    pd.Update(SampleAt((k + 1) * dt, {1.0 * k * dt, 0, 0}, settings.calibration), target);
  }
  EXPECT_NEAR(pd.velocities()[0], 1 - std::exp(-steps * dt / tau), 0.01);
}

TEST(PdController, RejectsBadSettings) {
  PdSettings settings;
  settings.kd[1] = -1;
  EXPECT_THROW(PdController{settings}, std::invalid_argument);
  settings = {};
  settings.calibration[2].cable_ratio = 0;
  EXPECT_THROW(PdController{settings}, std::invalid_argument);
}

// A driver that records commands; arm 1 never has a sample.
class FakeRobot : public Robot {
 public:
  int num_arms() const override { return 3; }
  double time() const override { return 1.0; }
  double sample_period() const override { return 0.001; }
  bool ReadEncoders(int arm, EncoderSample* out) override {
    if (arm == 1) return false;
    *out = {1.0, {0, 0, 0}};
    return true;
  }
  bool ReadAppliedTorques(int, JointArray*) override { return false; }
  bool ZeroEncoders(int, const JointArray&) override { return false; }
  void SendCommand(int arm, const MotorCommand& command) override {
    sent.push_back(arm);
    last = command;
  }
  std::vector<int> sent;
  MotorCommand last;
};

TEST(PositionController, CommandsEveryArmWithASample) {
  FakeRobot robot;
  PositionController controller = PositionController::ForArms(std::vector<ModelArm>(3));
  std::vector<JointTarget> targets(3);
  targets[2].position = {0.1, 0, 0};
  EXPECT_EQ(controller.Step(&robot, targets), 2);
  EXPECT_EQ(robot.sent, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(robot.last.time, 1.0);
  // the arm reads half a count from 0
  const PdSettings premium10 = NominalPdSettings(PhantomModel::kPremium10);
  const double read = 0.5 / premium10.calibration[0].CountsPerRadian();
  EXPECT_NEAR(robot.last.torque[0], 10 * premium10.kd[0] * (0.1 - read), 1e-12);
  std::vector<JointTarget> wrong(2);
  EXPECT_THROW(controller.Step(&robot, wrong), std::invalid_argument);
}

TEST(PositionController, DefaultsByPhantomModel) {
  const PdSettings premium10 = NominalPdSettings(PhantomModel::kPremium10);
  const PdSettings premium15 = NominalPdSettings(PhantomModel::kPremium15);
  EXPECT_DOUBLE_EQ(premium15.calibration[0].cable_ratio, 13.3);
  EXPECT_GT(premium15.kd[1], premium10.kd[1]);
  EXPECT_DOUBLE_EQ(premium10.kp_ratio, 10);
  EXPECT_DOUBLE_EQ(premium10.feedforward_scale, 0);
  // by the model's arms: the platform's arm 3 is its Premium 1.5
  ModelArm arm;
  arm.phantom = PhantomModel::kPremium15;
  EXPECT_EQ(NominalPdSettings(std::vector<ModelArm>{ModelArm{}, arm})[1].kd, premium15.kd);
}

}  // namespace
}  // namespace dexmpc
