// The derivatives the planner takes at real grasps (the recorded lift of
// bench/reference/lift_states.csv, the fingertips under the object's lip): the analytic
// sphere-cylinder collision against MuJoCo's MPR, and the solver warm start of the knots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dexmpc/core/model.h"
#include "dexmpc/core/sphere_cylinder_collision.h"
#include "dexmpc/core/state.h"
#include "dexmpc/planners/ilqg/knot_derivatives.h"
#include "dexmpc/planners/ilqg/settings.h"
#include "dexmpc/planners/state_recording.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kSource = DEXMPC_SOURCE_DIR;

class GraspDerivativesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    task_ = LoadTask(kSource + "/models/phantom_lift/task.xml");
    const IlqgSettings settings = ReadIlqgSettings(task_.model.get(), task_.path);
    m_ = CopyModel(task_.model.get());  // with the task's collider: the closed form (LoadTask's default)
    m_->opt.mpr_tolerance = settings.mpr_tolerance;
    d_ = MakeData(m_.get());
    lip_ = mj_name2id(m_.get(), mjOBJ_GEOM, "object_lip");
    nx_ = TangentDim(m_.get());
    work_.Allocate(m_.get());
    const std::vector<PlannerState> lift = ReadPlannerStates(m_.get(), kSource + "/bench/reference/lift_states.csv");
    for (size_t i = 0; i < lift.size(); i += 5) {
      if (!LipContacts(lift[i], SphereCylinderCollider::kAnalytic).empty()) grasps_.push_back(lift[i]);
    }
  }

  // The fingertip-lip contacts at s with `collider`; the model's collider is the closed form
  // again after (the task's, which the derivatives take).
  std::vector<mjContact> LipContacts(const PlannerState& s, SphereCylinderCollider collider) {
    SetSphereCylinderCollider(m_.get(), collider);
    SetState(m_.get(), d_.get(), s.state.data());
    s.ApplyMocap(d_.get());
    mj_forward(m_.get(), d_.get());
    std::vector<mjContact> out;
    for (int k = 0; k < d_->ncon; ++k) {
      if (d_->contact[k].geom1 == lip_ || d_->contact[k].geom2 == lip_) out.push_back(d_->contact[k]);
    }
    SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kAnalytic);
    return out;
  }

  // The dynamics derivative A at a grasp (zero controls), the solver warm-started from
  // `warmstart` (nullptr: the state's own accelerations).
  Eigen::MatrixXd TransitionA(const PlannerState& s, double epsilon, const double* warmstart = nullptr) {
    SetState(m_.get(), d_.get(), s.state.data());
    s.ApplyMocap(d_.get());
    mju_zero(d_->ctrl, m_->nu);
    mj_forward(m_.get(), d_.get());
    const std::vector<double> qacc(d_->qacc, d_->qacc + m_->nv);
    const std::vector<double> zero(m_->nu, 0.0), residuals(task_.cost.residual_dim(), 0.0);
    KnotDerivatives out;
    out.Allocate(nx_, m_->nu);
    ComputeKnotDerivatives(m_.get(), d_.get(), task_.cost, s.time, s.state.data(), zero.data(),
                           warmstart ? warmstart : qacc.data(), residuals.data(), false, epsilon,
                           false, &work_, &out);
    return out.A;
  }

  Task task_;
  ModelPtr m_;
  DataPtr d_;
  int lip_ = -1;
  int nx_ = 0;
  KnotWorkspace work_;
  std::vector<PlannerState> grasps_;
};

// MPR and the analytic collision find the same fingertip-lip contacts at every grasp; MPR's
// depth and normal carry its centre-line bias (sphere_cylinder_collision_test.cc), measured at
// up to 0.9 mm and 0.2 rad on this lift.
TEST_F(GraspDerivativesTest, AnalyticLipContactsAreMprsWithoutItsBias) {
  ASSERT_GT(grasps_.size(), 50u);  // the recording holds a real grasp
  for (const PlannerState& s : grasps_) {
    SCOPED_TRACE("t = " + std::to_string(s.time));
    const std::vector<mjContact> mpr = LipContacts(s, SphereCylinderCollider::kMuJoCo);
    const std::vector<mjContact> exact = LipContacts(s, SphereCylinderCollider::kAnalytic);
    ASSERT_EQ(exact.size(), mpr.size());
    for (size_t k = 0; k < exact.size(); ++k) {
      EXPECT_EQ(exact[k].geom1, mpr[k].geom1);
      EXPECT_NEAR(exact[k].dist, mpr[k].dist, 1.5e-3);
      EXPECT_GT(mju_dot3(exact[k].frame, mpr[k].frame), std::cos(0.3));
    }
  }
}

// With the analytic collision, finite differences at a grasp barely depend on their step: A at
// epsilon 1e-6 and 1e-7 agree to 1e-4 on a typical grasp (median under 1e-3, each under 3%).
// With MPR they differ by 20-130% on the same states: its contact depth is not smooth at the
// scale of the nudges, whatever its tolerance. States with a contact within 20 um of touching are
// left out: a nudge there switches the contact on or off, with either collision.
TEST_F(GraspDerivativesTest, AnalyticDerivativesBarelyDependOnTheStep) {
  std::vector<double> spread;
  for (const PlannerState& s : grasps_) {
    SetState(m_.get(), d_.get(), s.state.data());
    s.ApplyMocap(d_.get());
    mj_forward(m_.get(), d_.get());
    bool touching = false;
    for (int k = 0; k < d_->ncon; ++k) touching |= std::abs(d_->contact[k].dist) < 2e-5;
    if (touching) continue;
    const Eigen::MatrixXd a6 = TransitionA(s, 1e-6);
    const Eigen::MatrixXd a7 = TransitionA(s, 1e-7);
    spread.push_back((a6 - a7).norm() / a6.norm());
    EXPECT_LT(spread.back(), 3e-2) << "t = " << s.time;
  }
  ASSERT_GT(spread.size(), 40u);
  std::sort(spread.begin(), spread.end());
  EXPECT_LT(spread[spread.size() / 2], 1e-3);
}

// The knots' solver warm start (their own accelerations, Trajectory::acceleration) makes the
// derivatives cheaper, not different: from a cold start the solver converges to the same
// accelerations, and A agrees to the solver's tolerance.
TEST_F(GraspDerivativesTest, WarmStartChangesTheCostNotTheDerivatives) {
  ASSERT_GT(grasps_.size(), 50u);
  const std::vector<double> cold(m_->nv, 0.0);
  for (const PlannerState& s : grasps_) {
    SCOPED_TRACE("t = " + std::to_string(s.time));
    const Eigen::MatrixXd warm = TransitionA(s, 1e-6);
    const Eigen::MatrixXd from_zero = TransitionA(s, 1e-6, cold.data());
    EXPECT_LT((warm - from_zero).norm(), 1e-2 * warm.norm());
  }
}

}  // namespace
}  // namespace dexmpc
