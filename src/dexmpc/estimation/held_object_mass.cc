#include "dexmpc/estimation/held_object_mass.h"

#include <algorithm>
#include <string>

#include <Eigen/LU>

#include "dexmpc/core/error.h"
#include "dexmpc/core/low_pass.h"
#include "dexmpc/core/model.h"

namespace dexmpc {

HeldObjectMass::HeldObjectMass(const mjModel* m, const Platform& platform, const HeldObjectMassSettings& settings)
    : m_(m),
      d_(MakeData(m)),
      settings_(settings),
      gravity_(-m->opt.gravity[2]),
      jacobian_(3 * m->nv),
      gravity_torques_(m->nv) {
  if (!(settings.cutoff_hz > 0) || !(settings.min_held >= 0) || !(settings.min_mass > 0) ||
      !(settings.max_mass > settings.min_mass)) {
    throw InputError("", "HeldObjectMassSettings", "cutoff_hz > 0, min_held >= 0, 0 < min_mass < max_mass");
  }
  if (!(gravity_ > 0)) throw InputError("", "<option gravity>", "the held object's mass needs gravity along -z");
  for (const ModelArm& arm : platform.arms()) {
    dofs_.push_back(arm.dof_adr);
    const int geom = arm.tip_geom;
    if (geom < 0 || m->geom_type[geom] != mjGEOM_SPHERE) {
      throw InputError(platform.path(), "<geom name=\"" + arm.name + "_tip\">", "must be a sphere (the fingertip)");
    }
    tip_radius_.push_back(m->geom_size[3 * geom]);
    tip_geoms_.push_back(geom);
  }
  object_qpos_ = platform.RequireObject("the held object's mass").qpos_adr;
}

void HeldObjectMass::Update(double t, const double* qpos, std::span<const JointArray> torques, bool held) {
  if (!held || torques.size() != dofs_.size()) {
    holding_ = false;
    return;
  }
  const mjModel* m = m_;
  mjData* d = d_.get();
  mju_copy(d->qpos, qpos, m->nq);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 0, gravity_torques_.data());  // at zero velocity: the gravity torques g(q)
  const Eigen::Vector3d object(qpos + object_qpos_);
  // the fingertips' upward force on the object: f = J'^-1 tau per arm
  double up = 0;
  for (size_t i = 0; i < dofs_.size(); ++i) {
    // the contact point: on the sphere, towards the object's axis
    const Eigen::Vector3d center(d->geom_xpos + 3 * tip_geoms_[i]);
    const Eigen::Vector3d toward(object.x() - center.x(), object.y() - center.y(), 0);
    if (toward.norm() < 1e-9) continue;
    const Eigen::Vector3d point = center + tip_radius_[i] * toward.normalized();
    mj_jac(m, d, jacobian_.data(), nullptr, point.data(), m->geom_bodyid[tip_geoms_[i]]);
    Eigen::Matrix3d jt;  // J' restricted to the arm's dofs: row j is dof j's column of J
    for (int j = 0; j < kArmJoints; ++j) {
      for (int k = 0; k < 3; ++k) jt(j, k) = jacobian_[k * m->nv + dofs_[i][j]];
    }
    Eigen::Vector3d tau;
    for (int j = 0; j < kArmJoints; ++j) tau[j] = torques[i][j] - gravity_torques_[dofs_[i][j]];
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(jt);
    if (std::abs(lu.determinant()) < 1e-9) continue;  // a singular arm carries no measurable load
    up += lu.solve(tau).z();
  }
  if (!std::isfinite(up)) return;
  if (!holding_) {
    holding_ = true;
    held_since_ = t;
    force_ = up;
  } else if (t > last_time_) {
    const double a = LowPassGain(settings_.cutoff_hz, t - last_time_);
    force_ += a * (up - force_);
  }
  last_time_ = t;
  if (t - held_since_ >= settings_.min_held) {
    reported_ = std::clamp(force_ / gravity_, settings_.min_mass, settings_.max_mass);
  }
}

}  // namespace dexmpc
