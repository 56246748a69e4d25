#include "dexmpc/experiments/torque_plant.h"

#include <string>

#include "dexmpc/core/state.h"

namespace dexmpc {

int FindObjectBody(const mjModel* m) { return mj_name2id(m, mjOBJ_BODY, "object"); }

int FindTargetMocap(const mjModel* m) {
  const int body = mj_name2id(m, mjOBJ_BODY, "target");
  return body >= 0 ? m->body_mocapid[body] : -1;
}

std::vector<ModelArm> FindArmsIfAny(const mjModel* m, const std::string& path) {
  return CountArms(m) > 0 ? FindArms(m, path) : std::vector<ModelArm>{};
}

std::vector<int> TipSites(const std::vector<ModelArm>& arms) {
  std::vector<int> tips;
  for (const ModelArm& arm : arms) tips.push_back(arm.tip_site);
  return tips;
}

WorldTruth ReadTruth(const mjData* d, int object_body, const std::vector<int>& tips) {
  WorldTruth truth;
  if (object_body >= 0) {
    truth.has_object = true;
    mju_copy3(truth.object_pos, d->xpos + 3 * object_body);
    mju_copy4(truth.object_quat, d->xquat + 4 * object_body);
  }
  truth.tips.resize(tips.size());
  for (size_t i = 0; i < tips.size(); ++i) mju_copy3(truth.tips[i].data(), d->site_xpos + 3 * tips[i]);
  return truth;
}

TorquePlant::TorquePlant(const Task& task)
    : m_(CopyModel(task.model.get())), d_(MakeData(m_.get())), path_(task.path) {
  state_.assign(StateDim(m_.get()), 0.0);
  task.InitialState(state_.data());
  const int key = task.keyframe.empty() ? (m_->nkey ? 0 : -1) : mj_name2id(m_.get(), mjOBJ_KEY, task.keyframe.c_str());
  if (key >= 0) mj_resetDataKeyframe(m_.get(), d_.get(), key);
  SetState(m_.get(), d_.get(), state_.data());
  mj_forward(m_.get(), d_.get());
  object_body_ = FindObjectBody(m_.get());
  target_mocap_ = FindTargetMocap(m_.get());
  arms_ = FindArmsIfAny(m_.get(), task.path);
  tip_sites_ = TipSites(arms_);
  Policy sizing;
  sizing.Allocate(m_.get(), 1);
  work_.assign(sizing.WorkSize(), 0.0);
}

void TorquePlant::Observe(PlannerState* state) {
  state->time = d_->time;
  GetState(m_.get(), d_.get(), state->state.data());
  mju_copy(state->mocap_pos.data(), d_->mocap_pos, 3 * m_->nmocap);
  mju_copy(state->mocap_quat.data(), d_->mocap_quat, 4 * m_->nmocap);
}

void TorquePlant::Step(const Policy* policy) {
  if (policy) {
    GetState(m_.get(), d_.get(), state_.data());
    policy->Action(m_.get(), d_->time, state_.data(), d_->ctrl, work_.data());
  } else {
    mju_zero(d_->ctrl, m_->nu);
  }
  mj_step(m_.get(), d_.get());
  // positions of bodies and sites for the new state (mj_step leaves those of the old one)
  mj_kinematics(m_.get(), d_.get());
}

void TorquePlant::SetTarget(const double pos[3]) {
  if (target_mocap_ >= 0) mju_copy3(d_->mocap_pos + 3 * target_mocap_, pos);
}

WorldTruth TorquePlant::Truth() const { return ReadTruth(d_.get(), object_body_, tip_sites_); }

void TorquePlant::MoveBase(int arm, const double pos[3], const double quat[4]) {
  if (arm < 0 || arm >= static_cast<int>(arms_.size())) return;
  const int id = arms_[arm].base_mocap;
  mju_copy3(d_->mocap_pos + 3 * id, pos);
  mju_copy4(d_->mocap_quat + 4 * id, quat);
}

void TorquePlant::ApplyForce(int body, const double force[3]) {
  if (body < 0 || body >= m_->nbody) return;
  mju_copy3(d_->xfrc_applied + 6 * body, force);
}

void TorquePlant::VaryWorld(const WorldVariation& variation) { ApplyWorldVariation(m_.get(), path_, variation); }

}  // namespace dexmpc
