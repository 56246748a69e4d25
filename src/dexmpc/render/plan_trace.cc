#include "dexmpc/render/plan_trace.h"

#include <stdexcept>
#include <string>

#include "dexmpc/core/error.h"
#include "dexmpc/core/state.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {
namespace {

void AddSphere(mjvScene* scene, const double pos[3], double radius, const float rgba[4]) {
  mjvGeom* g = scene->geoms + scene->ngeom++;
  const mjtNum size[3] = {radius, radius, radius};
  mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
  g->category = mjCAT_DECOR;
}

void AddSegment(mjvScene* scene, const double a[3], const double b[3], double width,
                const float rgba[4]) {
  mjvGeom* g = scene->geoms + scene->ngeom++;
  mjv_initGeom(g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
  mjv_makeConnector(g, mjGEOM_LINE, width, a[0], a[1], a[2], b[0], b[1], b[2]);
  g->category = mjCAT_DECOR;
}

}  // namespace

PlanTrace::PlanTrace(const mjModel* m, const Platform& platform, const PlanTraceSettings& settings)
    : model_(m), settings_(settings), data_(MakeData(m)) {
  const ModelObject& object = platform.RequireObject("the plan trace");
  if (object.center_site < 0) throw InputError(platform.path(), "<site name=\"object_center\">", "not found: the plan trace needs it");
  sites_.push_back(object.center_site);
  for (const ModelArm& arm : platform.RequireArms("the plan trace")) sites_.push_back(arm.tip_site);
  target_body_ = platform.target_body();
  if (target_body_ >= 0) {
    const int mocap = m->body_mocapid[target_body_];
    // a mocap body starts at its body_pos; other bodies: their position at qpos0
    if (mocap >= 0) {
      for (int i = 0; i < 3; ++i) target_default_[i] = m->body_pos[3 * target_body_ + i];
    } else {
      mj_kinematics(m, data_.get());
      for (int i = 0; i < 3; ++i) target_default_[i] = data_->xpos[3 * target_body_ + i];
    }
  }
  points_.reserve(static_cast<size_t>(settings.max_knots) * num_points() * 3);
}

void PlanTrace::Update(const Policy& policy, const double* target_pos) {
  if (policy.empty()) {
    Clear();
    return;
  }
  const int knots = policy.horizon() + 1;
  if (policy.states().size() != static_cast<size_t>(knots) * StateDim(model_)) {
    throw std::invalid_argument("PlanTrace: the policy's states (" +
                                std::to_string(policy.states().size()) + " values) are not " +
                                std::to_string(knots) + " states of the planning model (" +
                                std::to_string(StateDim(model_)) + " values each)");
  }
  Update(policy.states().data(), knots, target_pos);
}

void PlanTrace::Update(const double* states, int knots, const double* target_pos) {
  knots_ = knots > 0 && states ? knots : 0;
  points_.resize(static_cast<size_t>(knots_) * num_points() * 3);  // no allocation within capacity
  const int n = StateDim(model_);
  mjData* d = data_.get();
  for (int k = 0; k < knots_; ++k) {
    SetState(model_, d, states + static_cast<size_t>(k) * n);
    mj_kinematics(model_, d);
    for (int p = 0; p < num_points(); ++p) {
      const double* x = d->site_xpos + 3 * sites_[p];
      double* out = &points_[3 * (k * num_points() + p)];
      out[0] = x[0];
      out[1] = x[1];
      out[2] = x[2];
    }
  }
  has_target_ = target_pos || target_body_ >= 0;
  for (int i = 0; i < 3; ++i) target_[i] = target_pos ? target_pos[i] : target_default_[i];
}

void PlanTrace::Clear() {
  knots_ = 0;
  points_.clear();
  has_target_ = false;
}

int PlanTrace::GeomCount() const {
  int count = 0;
  if (settings_.spheres) count += knots_ * num_points();
  if (settings_.lines && knots_ > 1) count += (knots_ - 1) * num_points();
  if (has_target_ && settings_.target_radius > 0) ++count;
  return count;
}

int PlanTrace::AddTo(mjvScene* scene) const {
  const int start = scene->ngeom;
  for (int p = 0; p < num_points(); ++p) {
    const float* rgba = p == 0 ? settings_.object_rgba : settings_.tip_rgba;
    for (int k = 0; k < knots_; ++k) {
      if (settings_.spheres) {
        if (scene->ngeom >= scene->maxgeom) return scene->ngeom - start;
        AddSphere(scene, point(k, p), settings_.sphere_radius, rgba);
      }
      if (settings_.lines && k + 1 < knots_) {
        if (scene->ngeom >= scene->maxgeom) return scene->ngeom - start;
        AddSegment(scene, point(k, p), point(k + 1, p), settings_.line_width, rgba);
      }
    }
  }
  if (has_target_ && settings_.target_radius > 0 && scene->ngeom < scene->maxgeom) {
    AddSphere(scene, target_.data(), settings_.target_radius, settings_.target_rgba);
  }
  return scene->ngeom - start;
}

}  // namespace dexmpc
