#include "dexmpc/estimation/fingertip_fusion.h"

#include <cmath>
#include <stdexcept>

#include "dexmpc/core/low_pass.h"

namespace dexmpc {

FingertipFusion::FingertipFusion(const mjModel* m, std::vector<int> tip_sites, int object_qpos,
                                 const FingertipFusionSettings& settings)
    : m_(m), settings_(settings), tip_sites_(std::move(tip_sites)), object_qpos_(object_qpos), kinematics_(MakeData(m)) {
  if (tip_sites_.empty()) throw std::invalid_argument("FingertipFusion: no fingertip sites");
  if (!(settings.cutoff_hz > 0)) throw std::invalid_argument("FingertipFusion: cutoff_hz must be > 0");
}

void FingertipFusion::Reset() {
  tips_on_object_ = false;
  offset_valid_ = false;
  offset_time_ = 0;
  offset_.setZero();
}

void FingertipFusion::Fuse(double now, PlannerState* state) {
  mjData* d = kinematics_.get();
  mju_copy(d->qpos, state->state.data(), m_->nq);
  mju_copy(d->mocap_pos, state->mocap_pos.data(), 3 * m_->nmocap);
  mju_copy(d->mocap_quat, state->mocap_quat.data(), 4 * m_->nmocap);
  mj_kinematics(m_, d);
  Eigen::Map<Eigen::Vector3d> position(state->state.data() + object_qpos_);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  bool contact = true;
  for (int site : tip_sites_) {
    const Eigen::Vector3d tip(d->site_xpos + 3 * site);
    centroid += tip;
    const Eigen::Vector3d r = tip - position;
    const double radial = std::hypot(r.x(), r.y());
    contact = contact && radial >= settings_.contact_min_radius && radial <= settings_.contact_radius &&
              std::abs(r.z()) <= settings_.contact_height;
  }
  centroid /= static_cast<double>(tip_sites_.size());
  tips_on_object_ = contact;
  const Eigen::Vector3d offset = position - centroid;
  if (!contact || (offset_valid_ && (offset - offset_).norm() > settings_.max_jump)) {
    offset_valid_ = false;
    return;
  }
  if (!offset_valid_) {
    offset_ = offset;  // (re)start from the cameras' offset
  } else if (now > offset_time_) {
    const double a = LowPassGain(settings_.cutoff_hz, now - offset_time_);
    offset_ += a * (offset - offset_);
  }
  offset_valid_ = true;
  offset_time_ = now;
  position = centroid + offset_;
}

}  // namespace dexmpc
