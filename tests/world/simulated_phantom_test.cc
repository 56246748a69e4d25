// The simulated Phantom drivers with the PD position controller in the world model: encoders with
// hidden errors, torque saturation, the velocity limit, soft joint limits, the watchdog, PD
// tracking, and the simulation's speed.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>
#include <string>
#include <ctime>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/robot/phantom_kinematics.h"
#include "dexmpc/robot/position_controller.h"
#include "dexmpc/world/simulated_phantom.h"
#include "dexmpc/world/simulated_world.h"
#include "../common/platform_arms.h"

// counts the C++ heap allocations of this test program (GCC cannot see that new uses malloc)
static std::atomic<long> g_allocations{0};
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace dexmpc {
namespace {

const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml";

// The driver's tests but those of the hidden errors run without them.
SimulatedPhantomSettings NoHiddenErrors() {
  SimulatedPhantomSettings settings;
  settings.random_hidden_errors = false;
  return settings;
}

// The world, the drivers and the PD loop, stepped in the order of a real robot tick.
struct Rig {
  explicit Rig(const SimulatedPhantomSettings& settings = NoHiddenErrors())
      : world(kWorld), robot(&world, settings), controller(PositionController::ForArms(world.platform().arms())),
        targets(world.num_arms()) {}

  // the object far from every fingertip
  void MoveObjectAway() {
    const int joint = mj_name2id(world.model(), mjOBJ_JOINT, "object");
    world.mutable_data()->qpos[world.model()->jnt_qposadr[joint]] = 1.0;
    mj_forward(world.model(), world.mutable_data());
  }

  void Tick(bool control) {
    robot.Sense();
    if (control) controller.Step(&robot, targets);
    robot.Actuate();
    world.Step();
  }

  // joint limit constraints active in the world now
  int ActiveJointLimits() const {
    int n = 0;
    for (int r = 0; r < world.data()->nefc; ++r) n += world.data()->efc_type[r] == mjCNSTR_LIMIT_JOINT;
    return n;
  }

  // contacts between the object and anything but the floor
  int FingerObjectContacts() const {
    const int object = mj_name2id(world.model(), mjOBJ_BODY, "object");
    int n = 0;
    for (int c = 0; c < world.data()->ncon; ++c) {
      const mjContact& con = world.data()->contact[c];
      const int b1 = world.model()->geom_bodyid[con.geom1], b2 = world.model()->geom_bodyid[con.geom2];
      n += (b1 == object && b2 != 0) || (b2 == object && b1 != 0);
    }
    return n;
  }

  JointArray PhantomVelocities(int arm) const { return ToPhantomJoints(world.ArmVelocities(arm)); }

  SimulatedWorld world;
  SimulatedPhantom robot;
  PositionController controller;
  std::vector<JointTarget> targets;
};

JointArray HomeOf(const SimulatedWorld& world, int arm) {
  const int key = mj_name2id(world.model(), mjOBJ_KEY, "home");
  const double* q = world.model()->key_qpos + key * world.model()->nq;
  const WorldArm& a = world.arm(arm);
  return {q[a.qpos_adr[0]], q[a.qpos_adr[1]], q[a.qpos_adr[2]]};
}

// ---- encoders ----------------------------------------------------------------------------

TEST(SimulatedPhantom, EncodersReadTheTrueAngleLessTheJigError) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  for (int i = 0; i < 4; ++i) {
    HiddenErrors e;
    e.jig_error = {0.023 - 0.006 * i, -0.012 + 0.0015 * i, 0.003 * i};
    settings.hidden_errors.push_back(e);
  }
  Rig rig(settings);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    for (int i = 0; i < 4; ++i) {
      const JointArray home = HomeOf(rig.world, i);
      rig.world.SetArmState(i, {home[0] + u(rng), home[1] + u(rng), home[2] + u(rng)}, {0, 0, 0});
    }
    rig.robot.Sense();
    for (int i = 0; i < 4; ++i) {
      EncoderSample sample;
      ASSERT_TRUE(rig.robot.ReadEncoders(i, &sample));
      EXPECT_DOUBLE_EQ(sample.time, rig.world.time());
      const ArmCalibration& nominal = rig.robot.nominal_calibration(i);
      const JointArray read = CountsToAngles(sample.counts, nominal);
      const JointArray truth = ToPhantomJoints(rig.world.ArmPositions(i));
      for (int j = 0; j < 3; ++j) {
        const double count = 1 / nominal[j].CountsPerRadian();
        const double expected = truth[j] - settings.hidden_errors[i].jig_error[j];
        EXPECT_LE(std::abs(read[j] - expected), 0.5 * count + 1e-9);  // the middle of the count
      }
    }
    rig.world.Step();
  }
}

TEST(SimulatedPhantom, CableRatioErrorScalesTheReading) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  settings.hidden_errors.assign(4, HiddenErrors{});
  settings.hidden_errors[3].cable_ratio_error = {0.01, -0.01, 0.005};
  Rig rig(settings);
  rig.world.SetArmState(3, {0.3, 0.9, 2.1}, {0, 0, 0});  // half a radian from the jig
  rig.robot.Sense();
  EncoderSample sample;
  ASSERT_TRUE(rig.robot.ReadEncoders(3, &sample));
  const JointArray read = CountsToAngles(sample.counts, rig.robot.nominal_calibration(3));
  const JointArray truth = ToPhantomJoints(rig.world.ArmPositions(3));
  for (int j = 0; j < 3; ++j) {
    const double count = 1 / rig.robot.nominal_calibration(3)[j].CountsPerRadian();
    const double jig = settings.jig[j];
    EXPECT_NEAR(read[j], jig + (truth[j] - jig) * (1 + settings.hidden_errors[3].cable_ratio_error[j]), 1.01 * count);
  }
  // the nominal reading of a 1 % ratio error is off by 1 % of the angle from the jig: many counts
  EXPECT_GT(std::abs(read[1] - truth[1]), 10 / rig.robot.nominal_calibration(3)[1].CountsPerRadian());
}

TEST(SimulatedPhantom, RandomHiddenErrorsAreSeededAndBounded) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  settings.random_hidden_errors = true;
  settings.seed = 5;
  SimulatedWorld world(kWorld);
  SimulatedPhantom a(&world, settings), b(&world, settings);
  settings.seed = 6;
  SimulatedPhantom c(&world, settings);
  const HiddenErrorBounds& bounds = settings.hidden_error_bounds;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.hidden_errors(i).jig_error, b.hidden_errors(i).jig_error);
    EXPECT_EQ(a.hidden_errors(i).cable_ratio_error, b.hidden_errors(i).cable_ratio_error);
    EXPECT_EQ(a.hidden_errors(i).tip_offset, b.hidden_errors(i).tip_offset);
    EXPECT_NE(a.hidden_errors(i).jig_error, c.hidden_errors(i).jig_error);
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(a.hidden_errors(i).jig_error[j]), bounds.jig_error);
      EXPECT_LE(std::abs(a.hidden_errors(i).cable_ratio_error[j]), bounds.cable_ratio_error);
    }
    EXPECT_LE(a.hidden_errors(i).tip_offset.norm(), bounds.tip_offset);
    EXPECT_LE(a.hidden_errors(i).tip_rotation.norm(), bounds.tip_rotation);
    EXPECT_GT(a.hidden_errors(i).tip_offset.norm(), 0);
  }
  EXPECT_NE(a.hidden_errors(0).jig_error, a.hidden_errors(1).jig_error);
}

TEST(SimulatedPhantom, DrawsEachArmsDynamicsAndGivesThemToTheWorld) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  settings.random_hidden_errors = true;
  settings.seed = 5;
  SimulatedWorld world(kWorld);
  const ArmDynamics nominal = world.arm(3).nominal_dynamics;
  // the kinematic errors do not depend on the dynamics' draw: they come first, every arm's
  std::mt19937 rng(5);
  const HiddenErrors arm0 = RandomHiddenErrors(&rng, settings.hidden_error_bounds);
  SimulatedPhantom robot(&world, settings);
  EXPECT_EQ(robot.hidden_errors(0).jig_error, arm0.jig_error);
  const ArmDynamicsErrorBounds& bounds = settings.hidden_error_bounds.dynamics;
  for (int i = 0; i < 4; ++i) {
    const ArmDynamicsErrors& e = robot.hidden_errors(i).dynamics;
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(e.mass[j]), bounds.mass);
      EXPECT_LE(std::abs(e.frictionloss[j]), bounds.frictionloss);
      EXPECT_GT(std::abs(e.frictionloss[j]), 0);
      EXPECT_NEAR(robot.torque_limit(i)[j], PhantomTorqueLimit(world.arm(i).phantom)[j] * (1 + e.torque_limit[j]), 1e-15);
    }
    EXPECT_NE(e.mass, robot.hidden_errors((i + 1) % 4).dynamics.mass);
  }
  const ArmDynamicsErrors& e = robot.hidden_errors(3).dynamics;
  const ArmDynamics varied = world.arm_dynamics(3);
  EXPECT_DOUBLE_EQ(varied.mass[2], nominal.mass[2] * (1 + e.mass[2]));
  EXPECT_DOUBLE_EQ(varied.com[1].x(), nominal.com[1].x() * (1 + e.com[1]));
  EXPECT_DOUBLE_EQ(varied.frictionloss[0], nominal.frictionloss[0] * (1 + e.frictionloss[0]));
  EXPECT_DOUBLE_EQ(varied.crank_moment, nominal.crank_moment * (1 + e.crank_moment));
  // a driver without errors on the same world gives it back the model's dynamics, exactly
  SimulatedPhantom clean(&world, NoHiddenErrors());
  EXPECT_TRUE(world.arm_dynamics(3) == nominal);
  EXPECT_EQ(clean.torque_limit(3), PhantomTorqueLimit(PhantomModel::kPremium15));
}

TEST(SimulatedPhantom, ZeroingOnTheJigMakesTheNominalReadingTheJigPose) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  HiddenErrors e;
  e.jig_error = {0.02, -0.015, 0.01};
  e.cable_ratio_error = {0.01, 0.01, -0.02};
  settings.hidden_errors.assign(4, e);
  Rig rig(settings);
  const JointArray jig = {0.1, 0.5, 1.4};
  ASSERT_TRUE(rig.robot.ZeroEncoders(1, jig));
  // the hand put the arm on its jig, off by the hidden jig error
  const JointArray truth = ToPhantomJoints(rig.world.ArmPositions(1));
  rig.robot.Sense();
  EncoderSample sample;
  ASSERT_TRUE(rig.robot.ReadEncoders(1, &sample));
  const JointArray read = CountsToAngles(sample.counts, rig.robot.nominal_calibration(1));
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(truth[j], jig[j] + e.jig_error[j], 1e-12) << j;
    EXPECT_NEAR(read[j], jig[j], 1.01 / rig.robot.nominal_calibration(1)[j].CountsPerRadian()) << j;
  }
  EXPECT_EQ(rig.world.ArmVelocities(1), (JointArray{0, 0, 0}));
}

TEST(SimulatedPhantom, HiddenErrorsAreOnByDefaultAndMountTheFingertipsOnTheWorld) {
  SimulatedWorld world(kWorld);
  const WorldArm& arm = world.arm(2);
  const Eigen::Vector3d marker = Eigen::Map<const Eigen::Vector3d>(world.model()->site_pos + 3 * arm.tip_marker);
  SimulatedPhantom robot(&world);  // the default settings
  const HiddenErrors& e = robot.hidden_errors(2);
  ASSERT_GT(e.tip_offset.norm(), 0);
  ASSERT_GT(std::abs(e.jig_error[0]), 0);
  const double angle = e.tip_rotation.norm();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, e.tip_rotation / angle).toRotationMatrix();
  const Eigen::Vector3d centre = arm.nominal_tip_pos;
  const mjModel* m = world.model();
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * arm.tip_marker) -
             (centre + e.tip_offset + r * (marker - centre))).norm(), 1e-15);
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * arm.tip_geom) - (centre + e.tip_offset)).norm(), 1e-15);
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * arm.tip_site) - (centre + e.tip_offset)).norm(), 1e-15);
  // a second driver on the same world mounts against the model's geometry, not on top
  SimulatedPhantomSettings none;
  none.random_hidden_errors = false;
  SimulatedPhantom clean(&world, none);
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * arm.tip_marker) - marker).norm(), 1e-15);
}

TEST(SimulatedPhantom, SamplesAtTheRobotRate) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  settings.sample_period = 0.002;
  Rig rig(settings);
  EXPECT_DOUBLE_EQ(rig.robot.sample_period(), 0.002);
  EncoderSample sample;
  EXPECT_FALSE(rig.robot.ReadEncoders(0, &sample));
  std::vector<double> times;
  for (int k = 0; k < 10; ++k) {
    rig.robot.Sense();
    ASSERT_TRUE(rig.robot.ReadEncoders(0, &sample));
    if (times.empty() || times.back() != sample.time) times.push_back(sample.time);
    rig.world.Step();
  }
  ASSERT_EQ(times.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(times[k], 0.002 * k, 1e-12);
}

// ---- commands and safety -----------------------------------------------------------------

TEST(SimulatedPhantom, SaturatesAtTheMotorLimit) {
  Rig rig;
  rig.robot.Sense();
  rig.robot.SendCommand(0, {rig.robot.time(), {10.0, -10.0, 10.0}});
  rig.robot.SendCommand(1, {rig.robot.time(), {0.3, -0.2, 0.1}});
  rig.robot.Actuate();
  const ArmDriveStatus& status = rig.robot.status(0);
  EXPECT_FALSE(status.watchdog);
  // a Premium 1.0's motors: 0.129 N m peak times the cable ratio 10
  const double limit = 1.29;
  EXPECT_EQ(rig.robot.torque_limit(0), (JointArray{limit, limit, limit}));
  EXPECT_EQ(status.torque, (JointArray{limit, -limit, limit}));
  EXPECT_EQ(status.saturated, (std::array<bool, 3>{true, true, true}));
  // the model motors get τm = T⁻ᵀ τp
  const WorldArm& arm = rig.world.arm(0);
  EXPECT_DOUBLE_EQ(rig.world.data()->ctrl[arm.actuator[0]], limit);
  EXPECT_DOUBLE_EQ(rig.world.data()->ctrl[arm.actuator[1]], -2 * limit);
  EXPECT_DOUBLE_EQ(rig.world.data()->ctrl[arm.actuator[2]], limit);
  // the Premium 1.5's, with its cable ratios 13.3 / 11.2 / 11.2
  EXPECT_NEAR(rig.robot.torque_limit(3)[0], 1.7157, 1e-12);
  EXPECT_NEAR(rig.robot.torque_limit(3)[1], 1.4448, 1e-12);
  // an unsaturated command passes unchanged
  EXPECT_EQ(rig.robot.status(1).torque, (JointArray{0.3, -0.2, 0.1}));
  const WorldArm& arm1 = rig.world.arm(1);
  EXPECT_NEAR(rig.world.data()->ctrl[arm1.actuator[1]], -0.3, 1e-15);
  // arms without a command are damped: at rest, no torque
  EXPECT_TRUE(rig.robot.status(2).watchdog);
}

TEST(SimulatedPhantom, RejectsNonFiniteCommands) {
  Rig rig;
  rig.robot.SendCommand(0, {0, {0.1, 0.1, 0.1}});
  rig.robot.SendCommand(0, {0, {0.5, std::nan(""), 0.1}});
  rig.robot.Actuate();
  EXPECT_EQ(rig.robot.status(0).rejected_commands, 1);
  EXPECT_EQ(rig.robot.status(0).torque, (JointArray{0.1, 0.1, 0.1}));
}

// The yaw joint driven at full torque across its range; returns the peak yaw speed.
double FullTorqueYawSweep(double velocity_limit, bool* hit_hard_limit) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  settings.velocity_limit = velocity_limit;
  Rig rig(settings);
  rig.MoveObjectAway();
  const JointArray home = HomeOf(rig.world, 0);
  rig.world.SetArmState(0, {-0.85, home[1], home[2]}, {0, 0, 0});
  double peak = 0;
  *hit_hard_limit = false;
  const double high = rig.world.model()->jnt_range[2 * rig.world.arm(0).joint[0] + 1];
  for (int k = 0; k < 400; ++k) {
    rig.robot.Sense();
    rig.robot.SendCommand(0, {rig.robot.time(), {1.4, 0, 0}});
    rig.robot.Actuate();
    rig.world.Step();
    peak = std::max(peak, std::abs(rig.world.ArmVelocities(0)[0]));
    if (rig.world.ArmPositions(0)[0] > high) *hit_hard_limit = true;
  }
  return peak;
}

TEST(SimulatedPhantom, VelocityLimitCapsJointSpeed) {
  bool hit = false;
  const double limited = FullTorqueYawSweep(8.0, &hit);
  EXPECT_LE(limited, 8.0 * 1.2);
  EXPECT_GT(limited, 8.0 * 0.9);
  EXPECT_FALSE(hit);
  // without the limit the same sweep is several times faster and overruns the soft zone
  const double unlimited = FullTorqueYawSweep(1e9, &hit);
  std::printf("yaw sweep at full torque: peak %.2f rad/s limited (8), %.2f rad/s unlimited\n", limited, unlimited);
  EXPECT_GT(unlimited, 3 * limited);
  EXPECT_TRUE(hit);
}

TEST(SimulatedPhantom, SoftLimitsKeepEveryJointOffItsHardLimits) {
  Rig rig;
  rig.MoveObjectAway();
  const mjModel* m = rig.world.model();
  double worst = 1e9;  // smallest distance to a hard limit seen, rad
  for (int pattern = 0; pattern < 8; ++pattern) {
    const JointArray torque = {pattern & 1 ? 1.4 : -1.4, pattern & 2 ? 1.4 : -1.4, pattern & 4 ? 1.4 : -1.4};
    for (int k = 0; k < 600; ++k) {
      rig.robot.Sense();
      for (int i = 0; i < 4; ++i) rig.robot.SendCommand(i, {rig.robot.time(), torque});
      rig.robot.Actuate();
      rig.world.Step();
      ASSERT_EQ(rig.ActiveJointLimits(), 0) << "pattern " << pattern << " step " << k;
      for (int i = 0; i < 4; ++i) {
        const JointArray q = rig.world.ArmPositions(i);
        for (int j = 0; j < 3; ++j) {
          const int joint = rig.world.arm(i).joint[j];
          worst = std::min({worst, q[j] - m->jnt_range[2 * joint], m->jnt_range[2 * joint + 1] - q[j]});
        }
      }
    }
  }
  std::printf("full-torque sweeps: closest approach to a hard limit %.4f rad\n", worst);
  EXPECT_GT(worst, 0.0);
}

// ---- watchdog ----------------------------------------------------------------------------

TEST(SimulatedPhantom, WatchdogDampsTheArmsToRest) {
  Rig rig;
  rig.MoveObjectAway();
  // swing every joint of every arm (0.25 rad at 1 Hz, ~1.6 rad/s) under PD control
  std::vector<JointArray> home(4);
  for (int i = 0; i < 4; ++i) home[i] = HomeOf(rig.world, i);
  const double w = 2 * std::numbers::pi;
  const auto set_targets = [&](double t) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 3; ++j) {
        rig.targets[i].position[j] = home[i][j] + 0.25 * std::sin(w * t + j + i);
        rig.targets[i].velocity[j] = 0.25 * w * std::cos(w * t + j + i);
      }
    }
  };
  for (int k = 0; k < 700; ++k) {
    set_targets(rig.world.time());
    rig.Tick(true);
  }
  double speed_at_stop = 0;
  for (int i = 0; i < 4; ++i) {
    for (double v : rig.PhantomVelocities(i)) speed_at_stop = std::max(speed_at_stop, std::abs(v));
  }
  EXPECT_GT(speed_at_stop, 0.5);
  // the controller stops: the last command (stamped 0.699 s) is in force for 50 ms
  const double last_command = rig.world.time() - 0.001;
  double tripped_at = -1;
  double last_fast = -1;  // the last tick at which some joint was at or above the threshold
  const double threshold = 0.05;  // rad/s
  double creep = 0;  // the largest joint speed in the last 0.5 s
  const double end = last_command + 1.5;
  while (rig.world.time() < end) {
    rig.Tick(false);
    const double now = rig.world.time() - 0.001;  // the time of this tick's Actuate
    const double age = now - last_command;
    for (int i = 0; i < 4; ++i) {
      if (age <= 0.05 - 1e-9) {
        ASSERT_FALSE(rig.robot.status(i).watchdog) << age;
      } else if (age > 0.05 + 1e-9) {
        ASSERT_TRUE(rig.robot.status(i).watchdog) << age;
      }
    }
    if (tripped_at < 0 && rig.robot.status(0).watchdog) tripped_at = now;
    double speed = 0;
    for (int i = 0; i < 4; ++i) {
      for (double v : rig.PhantomVelocities(i)) speed = std::max(speed, std::abs(v));
    }
    if (speed >= threshold) last_fast = rig.world.time();
    if (rig.world.time() > end - 0.5) creep = std::max(creep, speed);
  }
  ASSERT_GE(tripped_at, 0);
  const double settle = last_fast - tripped_at;
  std::printf("watchdog: tripped %.3f s after the last command; every joint below %.2f rad/s for good "
              "%.3f s later; creep in the last 0.5 s <= %.4f rad/s\n",
              tripped_at - last_command, threshold, settle, creep);
  EXPECT_NEAR(tripped_at - last_command, 0.051, 1.5e-3);
  EXPECT_LT(settle, 0.5);
  EXPECT_LT(creep, 0.5 * threshold);
}

TEST(SimulatedPhantom, WatchdogAgesFutureStampsFromReceipt) {
  Rig rig;
  rig.robot.SendCommand(0, {1e9, {0.01, 0, 0}});
  for (int k = 0; k < 60; ++k) {
    rig.robot.Actuate();
    rig.world.Step();
  }
  rig.robot.Actuate();
  EXPECT_TRUE(rig.robot.status(0).watchdog);
}

TEST(SimulatedPhantom, TheRobotTickDoesNotAllocate) {
  SimulatedPhantomSettings settings = NoHiddenErrors();
  settings.random_hidden_errors = true;
  Rig rig(settings);
  for (int i = 0; i < 4; ++i) rig.targets[i].position = HomeOf(rig.world, i);
  rig.world.Push(mj_name2id(rig.world.model(), mjOBJ_BODY, "object"), Eigen::Vector3d(0, 0, 0.1),
                 Eigen::Vector3d::Zero(), 0.05);
  rig.Tick(true);
  const long before = g_allocations.load();
  for (int k = 0; k < 200; ++k) rig.Tick(k < 100);
  EXPECT_EQ(g_allocations.load() - before, 0);
}

// ---- PD tracking in the world ------------------------------------------------------------

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct TrackingResult {
  double rms = 0;       // over all joints of all arms, model convention (rad)
  double max_abs = 0;   // (rad)
  double steps_per_second = 0;      // per second of wall time
  double steps_per_cpu_second = 0;  // per second of this thread's CPU time (load-independent)
  double world_step_share = 0;  // of the loop's wall time spent in SimulatedWorld::Step
};

// Sinusoids of 5 degrees at 0.5-1 Hz on every joint of every arm, around home, object away.
TrackingResult TrackSinusoids(const SimulatedPhantomSettings& settings, double seconds) {
  Rig rig(settings);
  rig.MoveObjectAway();
  const double amplitude = 5 * std::numbers::pi / 180;
  std::vector<JointArray> home(4), freq(4), phase(4);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> f(0.5, 1.0), ph(0, 2 * std::numbers::pi);
  for (int i = 0; i < 4; ++i) {
    home[i] = HomeOf(rig.world, i);
    for (int j = 0; j < 3; ++j) {
      freq[i][j] = f(rng);
      phase[i][j] = ph(rng);
    }
  }
  const auto set_targets = [&](double t) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double w = 2 * std::numbers::pi * freq[i][j];
        rig.targets[i].position[j] = home[i][j] + amplitude * std::sin(w * t + phase[i][j]);
        rig.targets[i].velocity[j] = amplitude * w * std::cos(w * t + phase[i][j]);
      }
    }
  };
  // start on the trajectory
  set_targets(0);
  for (int i = 0; i < 4; ++i) rig.world.SetArmState(i, rig.targets[i].position, rig.targets[i].velocity);

  TrackingResult result;
  double sum = 0;
  int count = 0;
  const int steps = static_cast<int>(std::lround(seconds / rig.world.timestep()));
  double in_step = 0;
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuSeconds();
  for (int k = 0; k < steps; ++k) {
    set_targets(rig.world.time());
    rig.robot.Sense();
    rig.controller.Step(&rig.robot, rig.targets);
    rig.robot.Actuate();
    const auto before_step = std::chrono::steady_clock::now();
    rig.world.Step();
    in_step += std::chrono::duration<double>(std::chrono::steady_clock::now() - before_step).count();
    EXPECT_EQ(rig.FingerObjectContacts(), 0);
    // error at the new time against the trajectory there
    set_targets(rig.world.time());
    for (int i = 0; i < 4; ++i) {
      const JointArray q = rig.world.ArmPositions(i);
      for (int j = 0; j < 3; ++j) {
        const double e = q[j] - rig.targets[i].position[j];
        sum += e * e;
        ++count;
        result.max_abs = std::max(result.max_abs, std::abs(e));
      }
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.rms = std::sqrt(sum / count);
  result.steps_per_second = steps / wall;
  result.steps_per_cpu_second = steps / (ThreadCpuSeconds() - cpu_start);
  result.world_step_share = in_step / wall;
  return result;
}

TEST(SimulatedPhantom, PdTracksSinusoidsOnEveryJoint) {
  const TrackingResult r = TrackSinusoids(NoHiddenErrors(), 4.0);
  std::printf("PD tracking of 5 deg, 0.5-1 Hz sinusoids: RMS %.5f rad (%.3f deg), max %.5f rad\n",
              r.rms, r.rms * 180 / std::numbers::pi, r.max_abs);
  std::printf("loop speed: %.0f ticks per CPU second (%.0fx real time), %.0f per wall second; "
              "%.0f %% of the wall time in the world's mj_step\n",
              r.steps_per_cpu_second, r.steps_per_cpu_second / 1000, r.steps_per_second, 100 * r.world_step_share);
  EXPECT_LT(r.rms, 0.01);
  EXPECT_LT(r.max_abs, 0.03);
  // far faster than real time, also under the sanitizers (MuJoCo itself is not instrumented);
  // CPU time, so that a loaded machine does not fail the test
  EXPECT_GT(r.steps_per_cpu_second, 3000);
}

TEST(SimulatedPhantom, HiddenJigErrorsShiftWhereThePdHolds) {
  // the controller drives the reading to the target, so the true angle is off by the jig error
  SimulatedPhantomSettings settings = NoHiddenErrors();
  settings.hidden_errors.assign(4, HiddenErrors{});
  settings.hidden_errors[0].jig_error = {0.03, -0.02, 0.01};
  const auto hold = [](const SimulatedPhantomSettings& s) {
    Rig rig(s);
    rig.MoveObjectAway();
    // without the joints' Coulomb friction, whose dead band (0.01 N m over Kp) would hide the shift
    ArmDynamics frictionless = rig.world.arm_dynamics(0);
    frictionless.frictionloss = {0, 0, 0};
    rig.world.SetArmDynamics(0, frictionless);
    for (int i = 0; i < 4; ++i) rig.targets[i].position = HomeOf(rig.world, i);
    for (int k = 0; k < 1500; ++k) rig.Tick(true);
    return ToPhantomJoints(rig.world.ArmPositions(0));
  };
  const JointArray clean = hold(NoHiddenErrors());
  const JointArray biased = hold(settings);
  const ArmCalibration nominal = testing::PlatformCalibration(0);
  for (int j = 0; j < 3; ++j) {
    const double count = 1 / nominal[j].CountsPerRadian();
    EXPECT_NEAR(biased[j] - clean[j], settings.hidden_errors[0].jig_error[j], 3 * count) << j;
  }
}

}  // namespace
}  // namespace dexmpc
