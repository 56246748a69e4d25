#include "dexmpc/estimation/held_object_identification.h"

#include <algorithm>
#include <cmath>

#include "dexmpc/core/object_radius.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {

HeldObjectIdentification::HeldObjectIdentification(const mjModel* planning, const Platform& platform,
                                                   const HeldObjectIdentificationSettings& settings)
    : m_(planning),
      object_qpos_(platform.RequireObject("the held object's identification").qpos_adr),
      min_lift_(settings.min_lift) {
  if (settings.identify_mass) mass_.emplace(m_, platform, settings.mass);
  // (an object without a cylinder has no radius to identify)
  if (settings.identify_radius && platform.object()->radius) radius_.emplace(m_, platform, settings.radius);
  arm_torques_.assign(platform.num_arms(), JointArray{});
  has_torques_.assign(platform.num_arms(), false);
}

InputStatus HeldObjectIdentification::AddArmTorques(int arm, double time, const JointArray& phantom_torques) {
  if (!std::isfinite(time) || !std::all_of(phantom_torques.begin(), phantom_torques.end(), [](double v) { return std::isfinite(v); })) {
    return InputStatus::kNonFinite;
  }
  arm_torques_[arm] = ToModelTorques(phantom_torques);
  has_torques_[arm] = true;
  return InputStatus::kAccepted;
}

void HeldObjectIdentification::Update(double now, bool tips_on_object, bool bases_settled, const PlannerState& estimate) {
  identified_ = ObjectParameters{};
  if (!enabled()) return;
  const double height = estimate.state[object_qpos_ + 2];
  if (std::isnan(rest_height_)) rest_height_ = height;
  const bool held = tips_on_object && height >= rest_height_ + min_lift_;
  if (mass_) {
    const bool all_torques = std::all_of(has_torques_.begin(), has_torques_.end(), [](bool b) { return b; });
    mass_->Update(now, estimate.state.data(), arm_torques_, held && all_torques);
    identified_.mass = mass_->mass();
  }
  if (radius_) {
    radius_->Update(now, estimate.state.data(), estimate.state.data() + m_->nq, held && bases_settled);
    identified_.radius_change = radius_->change();
  }
}

}  // namespace dexmpc
