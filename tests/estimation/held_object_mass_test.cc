// The held object's mass from the arms' torques: fingertip forces that carry a known weight give
// it back within the filter's time, and nothing is reported before the object has been held.
#include "dexmpc/estimation/held_object_mass.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/task/task.h"
#include "../common/input_error.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr double kG = 9.81;

// The lift task's arms at their home angles, the object between the fingertips, and
// the torques with which each fingertip pushes a force f_i on it: tau = J_c' f + g(q), J_c the
// Jacobian of the sphere's point facing the object, g the arm's gravity torques.
class HeldObjectMassTest : public ::testing::Test {
 protected:
  void SetUp() override {
    task_ = LoadTask(kLift);
    m_ = task_.model.get();
    d_ = MakeData(m_);
    mj_resetDataKeyframe(m_, d_.get(), mj_name2id(m_, mjOBJ_KEY, "home"));
    mj_kinematics(m_, d_.get());
    mj_comPos(m_, d_.get());
    object_ = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) object_ += Eigen::Vector3d(d_->site_xpos + 3 * Site(i));
    object_ /= 4;
    // the object between the fingertips, out of their reach (no contact: each takes the point
    // facing the object's axis)
    const int object_qpos = m_->jnt_qposadr[mj_name2id(m_, mjOBJ_JOINT, "object")];
    for (int k = 0; k < 3; ++k) d_->qpos[object_qpos + k] = object_[k];
    mj_kinematics(m_, d_.get());
    mj_comPos(m_, d_.get());
  }
  int Site(int arm) const { return mj_name2id(m_, mjOBJ_SITE, ("arm" + std::to_string(arm) + "_tip").c_str()); }
  int Dof(int arm, const char* joint) const {
    return m_->jnt_dofadr[mj_name2id(m_, mjOBJ_JOINT, ("arm" + std::to_string(arm) + "_" + joint).c_str())];
  }
  // torques for fingertip forces carrying `mass` (a quarter each) and squeezing inwards with 2 N
  std::vector<JointArray> Torques(double mass) {
    std::vector<double> jac(3 * m_->nv), gravity(m_->nv);
    mj_comVel(m_, d_.get());
    mj_rne(m_, d_.get(), 0, gravity.data());
    std::vector<JointArray> torques(4);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d center(d_->site_xpos + 3 * Site(i));
      const Eigen::Vector3d inward = Eigen::Vector3d(object_.x() - center.x(), object_.y() - center.y(), 0).normalized();
      const int geom = mj_name2id(m_, mjOBJ_GEOM, ("arm" + std::to_string(i) + "_tip").c_str());
      const Eigen::Vector3d point = center + m_->geom_size[3 * geom] * inward;
      mj_jac(m_, d_.get(), jac.data(), nullptr, point.data(), m_->site_bodyid[Site(i)]);
      const Eigen::Vector3d f = Eigen::Vector3d(0, 0, mass * kG / 4) + 2.0 * inward;
      const char* joints[3] = {"yaw", "thigh", "shin"};
      for (int j = 0; j < 3; ++j) {
        const int dof = Dof(i, joints[j]);
        torques[i][j] = jac[dof] * f.x() + jac[m_->nv + dof] * f.y() + jac[2 * m_->nv + dof] * f.z() + gravity[dof];
      }
    }
    return torques;
  }
  Task task_;
  const mjModel* m_ = nullptr;
  DataPtr d_;
  Eigen::Vector3d object_;
};

TEST_F(HeldObjectMassTest, FindsTheCarriedMassAfterTheHoldingTime) {
  HeldObjectMassSettings settings;
  HeldObjectMass mass(m_, task_.platform, settings);
  EXPECT_TRUE(std::isnan(mass.mass()));
  // a world object of 0.35 kg against the model's 0.2; the torques carry a 1 kHz ripple
  const std::vector<JointArray> torques = Torques(0.35);
  double converged_at = NAN;
  for (int k = 0; k <= 2000; ++k) {
    const double t = 1.0 + 0.001 * k;
    std::vector<JointArray> noisy = torques;
    for (auto& arm : noisy) {
      for (double& tau : arm) tau *= 1 + 0.05 * std::sin(2 * std::numbers::pi * 37 * t + tau);
    }
    mass.Update(t, d_->qpos, noisy, true);
    if (k < 500) {
      EXPECT_TRUE(std::isnan(mass.mass())) << "reported after " << 0.001 * k << " s of holding";
    }
    if (std::isnan(converged_at) && std::abs(mass.mass() - 0.35) < 0.035) converged_at = t - 1.0;
  }
  EXPECT_LT(converged_at, 2.0);
  EXPECT_NEAR(mass.mass(), 0.35, 0.01);
  EXPECT_NEAR(mass.upward_force(), 0.35 * kG, 0.1);
  EXPECT_TRUE(mass.holding());
  // let go: the estimate stays; held again, it follows the new load
  mass.Update(3.1, d_->qpos, torques, false);
  EXPECT_FALSE(mass.holding());
  EXPECT_NEAR(mass.mass(), 0.35, 0.01);
  const std::vector<JointArray> lighter = Torques(0.15);
  for (int k = 0; k <= 3000; ++k) mass.Update(4.0 + 0.001 * k, d_->qpos, lighter, true);
  EXPECT_NEAR(mass.mass(), 0.15, 0.01);
}

TEST_F(HeldObjectMassTest, ClampsAndRejectsBadSettings) {
  HeldObjectMass mass(m_, task_.platform, {});
  // pulling down instead of carrying: clamped at min_mass
  for (int k = 0; k <= 1000; ++k) mass.Update(0.001 * k, d_->qpos, Torques(-1.0), true);
  EXPECT_EQ(mass.mass(), HeldObjectMassSettings{}.min_mass);
  HeldObjectMassSettings bad;
  bad.cutoff_hz = 0;
  EXPECT_THROW(HeldObjectMass(m_, task_.platform, bad), InputError);
  // a model whose arm 2 ends in a box, not a fingertip sphere
  const ModelPtr boxed = CopyModel(m_);
  boxed->geom_type[task_.platform.arm(2).tip_geom] = mjGEOM_BOX;
  const std::string e = testing::InputErrorOf([&] { HeldObjectMass mass(boxed.get(), Platform(boxed.get(), kLift), {}); });
  EXPECT_NE(e.find("<geom name=\"arm2_tip\">: must be a sphere"), std::string::npos) << e;
}

}  // namespace
}  // namespace dexmpc
