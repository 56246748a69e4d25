#include "dexmpc/estimation/held_object_radius.h"

#include <algorithm>
#include <cmath>

#include "dexmpc/core/error.h"
#include "dexmpc/core/low_pass.h"

namespace dexmpc {

HeldObjectRadius::HeldObjectRadius(const mjModel* m, const Platform& platform, const HeldObjectRadiusSettings& settings)
    : m_(m),
      d_(MakeData(m)),
      shape_(m, platform.RequireObject("the held object's radius").body, platform.path()),
      settings_(settings) {
  if (!(settings.cutoff_hz > 0) || !(settings.settle >= 0) || !(settings.max_speed > 0) || !(settings.min_held >= 0) ||
      !(settings.max_change > 0) || !(settings.resolution >= 0) || !(settings.learn_time >= settings.min_held)) {
    throw InputError("", "HeldObjectRadiusSettings",
                     "cutoff_hz > 0, settle >= 0, max_speed > 0, min_held >= 0, max_change > 0, resolution >= 0, "
                     "learn_time >= min_held");
  }
  for (const ModelArm& arm : platform.arms()) {
    const int geom = arm.tip_geom;
    if (geom < 0 || m->geom_type[geom] != mjGEOM_SPHERE) {
      throw InputError(platform.path(), "<geom name=\"" + arm.name + "_tip\">", "must be a sphere (the fingertip)");
    }
    tip_geoms_.push_back(geom);
    tip_radius_.push_back(m->geom_size[3 * geom]);
  }
  if (tip_geoms_.empty()) throw InputError(platform.path(), "arms", "none to hold the object");
  readings_.reserve(tip_geoms_.size());
  const ModelObject& object = platform.RequireObject("the held object's radius");
  object_qpos_ = object.qpos_adr;
  object_dof_ = object.dof_adr;
}

void HeldObjectRadius::Update(double t, const double* qpos, const double* qvel, bool held) {
  if (!held) {
    holding_ = reading_ = false;
    return;
  }
  if (!holding_) {
    holding_ = true;
    held_since_ = t;
  }
  if (t - held_since_ < settings_.settle || mju_norm3(qvel + object_dof_) > settings_.max_speed ||
      read_ >= settings_.learn_time) {
    reading_ = false;
    return;
  }
  const mjModel* m = m_;
  mjData* d = d_.get();
  mju_copy(d->qpos, qpos, m->nq);
  mj_kinematics(m, d);
  const double* position = qpos + object_qpos_;
  double inverse[4];
  mju_negQuat(inverse, qpos + object_qpos_ + 3);
  readings_.clear();
  for (size_t i = 0; i < tip_geoms_.size(); ++i) {
    double offset[3], local[3];
    mju_sub3(offset, d->geom_xpos + 3 * tip_geoms_[i], position);
    mju_rotVecQuat(local, offset, inverse);
    const double reading = std::hypot(local[0], local[1]) - tip_radius_[i];
    if (std::abs(reading - shape_.radius()) <= settings_.max_change) readings_.push_back(reading);
  }
  // at least half of the fingertips must agree, or the update reads nothing
  if (2 * readings_.size() < tip_geoms_.size()) {
    reading_ = false;
    return;
  }
  const size_t mid = readings_.size() / 2;
  std::nth_element(readings_.begin(), readings_.begin() + mid, readings_.end());
  double median = readings_[mid];
  if (readings_.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(readings_.begin(), readings_.begin() + mid));
  }
  // the filter runs over the readings only: a reading after a pause (let go, moving, no quorum)
  // continues from where the last one left it
  if (std::isnan(radius_)) {
    first_reading_ = t;
    radius_ = median;
  } else if (reading_ && t > last_time_) {
    const double a = LowPassGain(settings_.cutoff_hz, t - last_time_);
    radius_ += a * (median - radius_);
    read_ += t - last_time_;
  }
  reading_ = true;
  last_time_ = t;
  if (t - first_reading_ < settings_.min_held) return;
  const double change = radius_ - shape_.radius();
  const double from = std::isnan(reported_) ? 0.0 : reported_;
  if (std::abs(change - from) > settings_.resolution) {
    reported_ = change;
  } else if (std::isnan(reported_)) {
    reported_ = 0;  // the model's radius, within the resolution
  }
}

}  // namespace dexmpc
