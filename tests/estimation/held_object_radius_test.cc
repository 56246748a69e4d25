// The held object's radius from where the fingertips hold it: fingertips placed on the side of a
// larger or smaller object than the model's give its radius change back within the filter's time,
// around a tilted axis too; a fingertip off the side is outvoted; nothing is read before the hold
// has settled or while the object moves; the change is kept when the object is let go, moves in
// steps of the resolution, and is fixed once learnt.
#include "dexmpc/estimation/held_object_radius.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/task/task.h"
#include "../common/input_error.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr double kModelRadius = 0.035;  // the task's object (models/phantom/planning.xml)
constexpr double kTipRadius = 0.012;

// The lift task's model at its home keyframe, with the object at `object` (tilted by `tilt` rad
// about x) and each arm's fingertip moved onto the side of a cylinder of radius `radius` (plus
// `extra[i]` for arm i), 2 cm above the object's centre, facing its axis.
class HeldObjectRadiusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    task_ = LoadTask(kLift);
    m_ = task_.model.get();
    d_ = MakeData(m_);
    arms_ = task_.platform.arms();
  }

  std::vector<double> Holding(double radius, double tilt = 0, std::vector<double> extra = {}) {
    extra.resize(arms_.size(), 0.0);
    mj_resetDataKeyframe(m_, d_.get(), mj_name2id(m_, mjOBJ_KEY, "home"));
    const int object_qpos = m_->jnt_qposadr[mj_name2id(m_, mjOBJ_JOINT, "object")];
    const Eigen::Vector3d object(0, 0, 0.08);
    const Eigen::Quaterniond rotation(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()));
    for (int k = 0; k < 3; ++k) d_->qpos[object_qpos + k] = object[k];
    d_->qpos[object_qpos + 3] = rotation.w();
    d_->qpos[object_qpos + 4] = rotation.x();
    d_->qpos[object_qpos + 5] = rotation.y();
    d_->qpos[object_qpos + 6] = rotation.z();
    mj_kinematics(m_, d_.get());
    std::vector<double> jac(3 * m_->nv);
    for (size_t i = 0; i < arms_.size(); ++i) {
      const int site = arms_[i].tip_site;
      // the direction of the arm's fingertip at home, in the object's horizontal plane
      const Eigen::Vector3d home(d_->site_xpos + 3 * site);
      Eigen::Vector3d toward = rotation.conjugate() * (home - object);
      toward.z() = 0;
      toward.normalize();
      const Eigen::Vector3d goal =
          object + rotation * ((radius + extra[i] + kTipRadius) * toward + Eigen::Vector3d(0, 0, 0.02));
      // Newton's method on the arm's three joints
      for (int step = 0; step < 200; ++step) {
        mj_kinematics(m_, d_.get());
        const Eigen::Vector3d error = goal - Eigen::Vector3d(d_->site_xpos + 3 * site);
        if (error.norm() < 1e-10) break;
        mj_comPos(m_, d_.get());  // the Jacobian needs the dofs in com frames
        mj_jacSite(m_, d_.get(), jac.data(), nullptr, site);
        Eigen::Matrix3d j;
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) j(r, c) = jac[r * m_->nv + arms_[i].dof_adr[c]];
        }
        // damped, in steps of at most 0.1 rad
        Eigen::Vector3d dq = (j.transpose() * j + 1e-8 * Eigen::Matrix3d::Identity()).ldlt().solve(j.transpose() * error);
        if (dq.norm() > 0.1) dq *= 0.1 / dq.norm();
        for (int c = 0; c < 3; ++c) d_->qpos[arms_[i].qpos_adr[c]] += dq[c];
      }
      mj_kinematics(m_, d_.get());
      EXPECT_LT((goal - Eigen::Vector3d(d_->site_xpos + 3 * site)).norm(), 1e-8) << "arm " << i;
    }
    return std::vector<double>(d_->qpos, d_->qpos + m_->nq);
  }

  // Holds for `seconds` at 1 kHz from time t0, the object moving up at `speed`; returns the time
  // after the last update.
  double Hold(HeldObjectRadius* radius, const std::vector<double>& qpos, double t0, double seconds, bool held = true,
              double speed = 0) {
    std::vector<double> qvel(m_->nv, 0.0);
    qvel[m_->jnt_dofadr[mj_name2id(m_, mjOBJ_JOINT, "object")] + 2] = speed;
    const int n = static_cast<int>(std::lround(seconds * 1000));
    for (int k = 0; k < n; ++k) radius->Update(t0 + 1e-3 * k, qpos.data(), qvel.data(), held);
    return t0 + 1e-3 * n;
  }

  Task task_;
  const mjModel* m_ = nullptr;
  DataPtr d_;
  std::vector<ModelArm> arms_;
};

TEST_F(HeldObjectRadiusTest, FindsALargerAndASmallerObjectWithinTwoSecondsOfHolding) {
  for (const double change : {0.0025, -0.002}) {
    HeldObjectRadius radius(m_, task_.platform, HeldObjectRadiusSettings{});
    const std::vector<double> qpos = Holding(kModelRadius + change);
    EXPECT_TRUE(std::isnan(radius.change()));
    // no reading before the hold has settled, nothing reported before min_held of readings
    const HeldObjectRadiusSettings s;
    double t = Hold(&radius, qpos, 1.0, s.settle - 0.01);
    EXPECT_TRUE(radius.holding());
    EXPECT_TRUE(std::isnan(radius.radius()));
    t = Hold(&radius, qpos, t, 0.02 + s.min_held - 0.02);
    EXPECT_TRUE(std::isfinite(radius.radius()));
    EXPECT_TRUE(std::isnan(radius.change()));
    t = Hold(&radius, qpos, t, 2.0 - (t - 1.0));
    EXPECT_NEAR(radius.change(), change, 1e-6);
    EXPECT_NEAR(radius.radius(), kModelRadius + change, 1e-6);
  }
}

TEST_F(HeldObjectRadiusTest, ReadsNothingWhileTheObjectMoves) {
  HeldObjectRadius radius(m_, task_.platform, HeldObjectRadiusSettings{});
  const std::vector<double> qpos = Holding(kModelRadius + 0.002);
  double t = Hold(&radius, qpos, 0, 2.0, true, 0.1);  // lifted at 10 cm/s
  EXPECT_TRUE(std::isnan(radius.radius()));
  Hold(&radius, qpos, t, 1.0, true, 0.01);
  EXPECT_NEAR(radius.change(), 0.002, 1e-6);
}

TEST_F(HeldObjectRadiusTest, MeasuresInTheObjectsFrame) {
  HeldObjectRadius radius(m_, task_.platform, HeldObjectRadiusSettings{});
  // tilted by 15 degrees: the fingertips' horizontal distance to the axis is not the radius
  Hold(&radius, Holding(kModelRadius + 0.003, 15 * std::numbers::pi / 180), 0, 2.0);
  EXPECT_NEAR(radius.change(), 0.003, 1e-6);
}

TEST_F(HeldObjectRadiusTest, AFingertipOffTheSideIsOutvoted) {
  HeldObjectRadius radius(m_, task_.platform, HeldObjectRadiusSettings{});
  // arm 0 on the lip's rim (9 mm out), arm 1 pressed 1 mm deeper than the others
  Hold(&radius, Holding(kModelRadius + 0.002, 0, {0.009, -0.001, 0, 0}), 0, 2.0);
  EXPECT_NEAR(radius.change(), 0.002, 1e-6);
}

TEST_F(HeldObjectRadiusTest, KeepsTheLastChangeWhenLetGoAndReadsNothingWithoutAQuorum) {
  HeldObjectRadius radius(m_, task_.platform, HeldObjectRadiusSettings{});
  double t = Hold(&radius, Holding(kModelRadius + 0.002), 0, 1.5);  // 1.2 s of the 2 learnt
  const double held = radius.change();
  // let go: the fingertips somewhere else, not held
  t = Hold(&radius, Holding(kModelRadius + 0.02), t, 1.0, false);
  EXPECT_FALSE(radius.holding());
  EXPECT_EQ(radius.change(), held);
  // held again, but three of four fingertips off the side: no reading, nothing changes
  t = Hold(&radius, Holding(kModelRadius, 0, {0.01, 0.012, -0.015, 0}), t, 1.0);
  EXPECT_EQ(radius.change(), held);
  // the fingertips back on the side of the model's radius, the hold settled: the filter goes on
  // from the last change, falling by e in one time constant, and the change follows it in steps
  const HeldObjectRadiusSettings s;
  const double tau = 1 / (2 * std::numbers::pi * s.cutoff_hz);
  Hold(&radius, Holding(kModelRadius), t, tau);
  EXPECT_NEAR(radius.radius() - kModelRadius, held * std::exp(-1), 2e-5);
  EXPECT_LT(radius.change(), held - s.resolution);
  EXPECT_LE(std::abs(radius.change() - (radius.radius() - kModelRadius)), s.resolution);
}

TEST_F(HeldObjectRadiusTest, ReadsForTheLearningTimeThenKeepsTheChange) {
  const HeldObjectRadiusSettings s;
  HeldObjectRadius radius(m_, task_.platform, s);
  double t = Hold(&radius, Holding(kModelRadius + 0.001), 0, s.settle + s.learn_time / 2);
  // let go and held again, now 2 mm larger: learning goes on
  t = Hold(&radius, Holding(kModelRadius + 0.001), t, 0.1, false);
  t = Hold(&radius, Holding(kModelRadius + 0.002), t, s.settle + s.learn_time / 2 + 0.01);
  const double learnt = radius.radius(), change = radius.change();
  EXPECT_GT(learnt - kModelRadius, 0.0015);
  // then nothing moves it (fingertips on a base estimated off read 2 mm less)
  t = Hold(&radius, Holding(kModelRadius), t, 0.1, false);
  Hold(&radius, Holding(kModelRadius), t, 3.0);
  EXPECT_EQ(radius.radius(), learnt);
  EXPECT_EQ(radius.change(), change);
}

TEST_F(HeldObjectRadiusTest, ReportsTheModelsRadiusWithinTheResolution) {
  HeldObjectRadius radius(m_, task_.platform, HeldObjectRadiusSettings{});
  Hold(&radius, Holding(kModelRadius + 0.0003), 0, 2.0);
  EXPECT_NEAR(radius.radius(), kModelRadius + 0.0003, 1e-6);
  EXPECT_EQ(radius.change(), 0);
}

TEST_F(HeldObjectRadiusTest, RefusesBadSettingsAndAModelWithoutTheObject) {
  HeldObjectRadiusSettings bad;
  bad.max_change = 0;
  EXPECT_THROW(HeldObjectRadius(m_, task_.platform, bad), InputError);
  bad = {};
  bad.cutoff_hz = -1;
  EXPECT_THROW(HeldObjectRadius(m_, task_.platform, bad), InputError);
  // a platform without the object
  std::string e = testing::InputErrorOf([&] { HeldObjectRadius radius(m_, Platform(), HeldObjectRadiusSettings{}); });
  EXPECT_NE(e.find("<joint name=\"object\">: not found"), std::string::npos) << e;
  // an object without a cylinder
  const std::string planning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";
  const ModelPtr without = LoadModel(planning);
  mjModel* m = without.get();
  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  for (int g = m->body_geomadr[object]; g < m->body_geomadr[object] + m->body_geomnum[object]; ++g) {
    if (m->geom_type[g] == mjGEOM_CYLINDER) m->geom_type[g] = mjGEOM_BOX;
  }
  e = testing::InputErrorOf([&] { HeldObjectRadius radius(m, Platform(m, planning), HeldObjectRadiusSettings{}); });
  EXPECT_NE(e.find(planning + ": <body name=\"object\">: has no cylinder"), std::string::npos) << e;
}

}  // namespace
}  // namespace dexmpc
