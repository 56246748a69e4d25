#include "dexmpc/experiments/torque_plant.h"

#include <string>

#include "dexmpc/core/state.h"

namespace dexmpc {

WorldTruth ReadTruth(const mjModel* m, const mjData* d, const Platform& platform) {
  WorldTruth truth;
  if (const ModelObject* object = platform.object()) {
    truth.has_object = true;
    mju_copy3(truth.object_pos, d->xpos + 3 * object->body);
    mju_copy4(truth.object_quat, d->xquat + 4 * object->body);
  }
  truth.tips.resize(platform.num_arms());
  for (const ModelArm& arm : platform.arms()) mju_copy3(truth.tips[arm.index].data(), d->site_xpos + 3 * arm.tip_site);
  truth.tip_contacts.assign(platform.num_arms(), false);
  if (const ModelObject* object = platform.object()) {
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      for (const ModelArm& arm : platform.arms()) {
        if (arm.tip_geom < 0) continue;
        const int other = contact.geom1 == arm.tip_geom ? contact.geom2 : contact.geom2 == arm.tip_geom ? contact.geom1 : -1;
        if (other >= 0 && m->geom_bodyid[other] == object->body && contact.dist <= 0) truth.tip_contacts[arm.index] = true;
      }
    }
  }
  return truth;
}

TorquePlant::TorquePlant(const Task& task)
    : m_(CopyModel(task.model.get())), d_(MakeData(m_.get())), platform_(task.platform) {
  state_.assign(StateDim(m_.get()), 0.0);
  task.InitialState(state_.data());
  const int key = task.keyframe.empty() ? (m_->nkey ? 0 : -1) : mj_name2id(m_.get(), mjOBJ_KEY, task.keyframe.c_str());
  if (key >= 0) mj_resetDataKeyframe(m_.get(), d_.get(), key);
  SetState(m_.get(), d_.get(), state_.data());
  mj_forward(m_.get(), d_.get());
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

void TorquePlant::SetTarget(const double pos[3], const double quat[4]) {
  if (platform_.target_mocap() < 0) return;
  mju_copy3(d_->mocap_pos + 3 * platform_.target_mocap(), pos);
  mju_copy4(d_->mocap_quat + 4 * platform_.target_mocap(), quat);
}

WorldTruth TorquePlant::Truth() const { return ReadTruth(m_.get(), d_.get(), platform_); }

void TorquePlant::MoveBase(int arm, const double pos[3], const double quat[4]) {
  if (arm < 0 || arm >= platform_.num_arms()) return;
  const int id = platform_.arm(arm).base_mocap;
  mju_copy3(d_->mocap_pos + 3 * id, pos);
  mju_copy4(d_->mocap_quat + 4 * id, quat);
}

void TorquePlant::ApplyForce(int body, const double force[3]) {
  if (body < 0 || body >= m_->nbody) return;
  mju_copy3(d_->xfrc_applied + 6 * body, force);
}

void TorquePlant::VaryWorld(const WorldVariation& variation) { ApplyWorldVariation(m_.get(), platform_, variation); }

}  // namespace dexmpc
