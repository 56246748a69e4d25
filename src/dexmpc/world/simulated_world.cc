#include "dexmpc/world/simulated_world.h"

#include <array>
#include <stdexcept>

#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

WorldArm FindArm(const mjModel* m, const ModelArm& elements) {
  WorldArm arm;
  static_cast<ModelArm&>(arm) = elements;
  arm.nominal_tip_pos = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * arm.tip_site);
  if (arm.tip_geom >= 0) {
    arm.nominal_geom_pos = Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * arm.tip_geom);
    const mjtNum* q = m->geom_quat + 4 * arm.tip_geom;
    arm.nominal_geom_quat = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  if (arm.tip_marker >= 0) arm.nominal_marker_pos = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * arm.tip_marker);
  arm.nominal_dynamics = ReadArmDynamics(m, arm);
  return arm;
}

}  // namespace

SimulatedWorld::SimulatedWorld(const std::string& model_path, const WorldVariation& variation,
                               SphereCylinderCollider collider)
    : path_(model_path), m_(LoadModel(model_path, collider)), platform_(m_.get(), path_) {
  ApplyWorldVariation(m_.get(), platform_, variation);
  d_ = MakeData(m_.get());
  for (const ModelArm& elements : platform_.RequireArms("the world")) arms_.push_back(FindArm(m_.get(), elements));
  home_key_ = mj_name2id(m_.get(), mjOBJ_KEY, "home");
  if (home_key_ < 0 && m_->nkey > 0) home_key_ = 0;
  pushes_.resize(m_->nbody);
  Reset();
}

void SimulatedWorld::Reset() {
  // mj_resetData puts mocap bodies back at the model's body_pos; keep moved bases where they are
  std::vector<double> mocap_pos(d_->mocap_pos, d_->mocap_pos + 3 * m_->nmocap);
  std::vector<double> mocap_quat(d_->mocap_quat, d_->mocap_quat + 4 * m_->nmocap);
  if (home_key_ >= 0) {
    mj_resetDataKeyframe(m_.get(), d_.get(), home_key_);
  } else {
    mj_resetData(m_.get(), d_.get());
  }
  for (const WorldArm& arm : arms_) {
    mju_copy3(d_->mocap_pos + 3 * arm.base_mocap, mocap_pos.data() + 3 * arm.base_mocap);
    mju_copy4(d_->mocap_quat + 4 * arm.base_mocap, mocap_quat.data() + 4 * arm.base_mocap);
  }
  for (PushState& push : pushes_) push = PushState();
  active_pushes_ = 0;
  mju_zero(d_->xfrc_applied, 6 * m_->nbody);
  mj_forward(m_.get(), d_.get());
}

void SimulatedWorld::ApplyPushes() {
  if (active_pushes_ == 0) return;
  // a push acts on the steps that start before its end time
  const double now = d_->time + 0.5 * m_->opt.timestep;
  for (int b = 0; b < m_->nbody; ++b) {
    PushState& push = pushes_[b];
    if (!push.active) continue;
    if (now < push.end_time) {
      mju_copy(d_->xfrc_applied + 6 * b, push.wrench, 6);
    } else {
      mju_zero(d_->xfrc_applied + 6 * b, 6);
      push.active = false;
      --active_pushes_;
    }
  }
}

void SimulatedWorld::Step() {
  ApplyPushes();
  mj_step1(m_.get(), d_.get());
  for (const WorldArm& arm : arms_) {
    if (arm.crank_numeric < 0) continue;
    const JointArray crank = CrankGravity(m_.get(), d_.get(), arm);
    for (int j = 0; j < kArmJoints; ++j) d_->qfrc_applied[arm.dof_adr[j]] = crank[j];
  }
  mj_step2(m_.get(), d_.get());
}

void SimulatedWorld::SetArmDynamics(int arm, const ArmDynamics& dynamics) {
  WriteArmDynamics(m_.get(), arms_.at(arm), dynamics, path_);
  mj_forward(m_.get(), d_.get());
}

void SimulatedWorld::StandStill() {
  d_->time += m_->opt.timestep;
  mju_zero(d_->qvel, m_->nv);
}

std::string SimulatedWorld::TipMarkerName(int i, const std::string& needed_for) const {
  const WorldArm& a = arm(i);
  if (a.tip_marker < 0) throw InputError(path_, a.name, "has no tip marker: " + needed_for + " needs it");
  return mj_id2name(m_.get(), mjOBJ_SITE, a.tip_marker);
}

JointArray SimulatedWorld::ArmPositions(int i) const {
  const WorldArm& a = arms_.at(i);
  return {d_->qpos[a.qpos_adr[0]], d_->qpos[a.qpos_adr[1]], d_->qpos[a.qpos_adr[2]]};
}

JointArray SimulatedWorld::ArmVelocities(int i) const {
  const WorldArm& a = arms_.at(i);
  return {d_->qvel[a.dof_adr[0]], d_->qvel[a.dof_adr[1]], d_->qvel[a.dof_adr[2]]};
}

void SimulatedWorld::SetArmState(int i, const JointArray& positions, const JointArray& velocities) {
  const WorldArm& a = arms_.at(i);
  for (int j = 0; j < kArmJoints; ++j) {
    d_->qpos[a.qpos_adr[j]] = positions[j];
    d_->qvel[a.dof_adr[j]] = velocities[j];
  }
  mj_forward(m_.get(), d_.get());
}

void SimulatedWorld::SetArmTorques(int i, const JointArray& torques) {
  const WorldArm& a = arms_.at(i);
  for (int j = 0; j < kArmJoints; ++j) d_->ctrl[a.actuator[j]] = torques[j];
}

void SimulatedWorld::MoveBase(int i, const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat) {
  const WorldArm& a = arms_.at(i);
  const Eigen::Quaterniond q = quat.normalized();
  const double p[3] = {pos.x(), pos.y(), pos.z()};
  const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  mju_copy3(d_->mocap_pos + 3 * a.base_mocap, p);
  mju_copy4(d_->mocap_quat + 4 * a.base_mocap, wxyz);
  // a turntable hanging from the base follows the mocap body; one that is a child of the world
  // (at the base's pose) is placed by mj_kinematics from body_pos/body_quat on every call
  if (!a.turntable_on_base) {
    mju_copy3(m_->body_pos + 3 * a.turntable_body, p);
    mju_copy4(m_->body_quat + 4 * a.turntable_body, wxyz);
  }
  mj_forward(m_.get(), d_.get());
}

void SimulatedWorld::MountFingertip(int i, const Eigen::Vector3d& offset, const Eigen::Vector3d& rotation) {
  const WorldArm& a = arms_.at(i);
  const double angle = rotation.norm();
  const Eigen::Matrix3d r =
      angle > 0 ? Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d centre = a.nominal_tip_pos;
  const auto mount = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return centre + offset + r * (p - centre); };
  Eigen::Map<Eigen::Vector3d>(m_->site_pos + 3 * a.tip_site) = mount(a.nominal_tip_pos);
  if (a.tip_geom >= 0) {
    Eigen::Map<Eigen::Vector3d>(m_->geom_pos + 3 * a.tip_geom) = mount(a.nominal_geom_pos);
    const Eigen::Quaterniond q = (Eigen::Quaterniond(r) * a.nominal_geom_quat).normalized();
    mjtNum* out = m_->geom_quat + 4 * a.tip_geom;
    out[0] = q.w(), out[1] = q.x(), out[2] = q.y(), out[3] = q.z();
  }
  if (a.tip_marker >= 0) Eigen::Map<Eigen::Vector3d>(m_->site_pos + 3 * a.tip_marker) = mount(a.nominal_marker_pos);
  mj_forward(m_.get(), d_.get());
}

void SimulatedWorld::Push(int body, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                          double duration) {
  PushState& push = pushes_.at(body);
  if (!push.active) ++active_pushes_;
  push.active = true;
  push.end_time = d_->time + duration;
  for (int k = 0; k < 3; ++k) {
    push.wrench[k] = force[k];
    push.wrench[3 + k] = torque[k];
  }
}

}  // namespace dexmpc
