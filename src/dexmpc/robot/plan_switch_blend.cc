#include "dexmpc/robot/plan_switch_blend.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dexmpc {

PlanSwitchBlend::PlanSwitchBlend(double fraction) : fraction_(fraction) {
  if (!(fraction >= 0) || !std::isfinite(fraction)) throw std::invalid_argument("PlanSwitchBlend: fraction must be >= 0");
}

void PlanSwitchBlend::Switch(double t, const JointTarget& old_target, const JointTarget& new_target) {
  if (!has_plan_) {
    has_plan_ = true;
    last_switch_ = t;
    seconds_ = 0;
    return;
  }
  // what is left of the last switch's offset belongs to the old target too
  const JointTarget shown = Apply(t, old_target);
  seconds_ = fraction_ * std::max(0.0, t - last_switch_);
  last_switch_ = t;
  for (int j = 0; j < kArmJoints; ++j) {
    position_offset_[j] = shown.position[j] - new_target.position[j];
    velocity_offset_[j] = shown.velocity[j] - new_target.velocity[j];
  }
}

JointTarget PlanSwitchBlend::Apply(double t, const JointTarget& plan) const {
  if (!has_plan_ || seconds_ <= 0 || t >= last_switch_ + seconds_) return plan;
  const double left = 1 - std::max(0.0, t - last_switch_) / seconds_;
  JointTarget out = plan;
  for (int j = 0; j < kArmJoints; ++j) {
    out.position[j] += left * position_offset_[j];
    out.velocity[j] += left * velocity_offset_[j];
  }
  return out;
}

}  // namespace dexmpc
