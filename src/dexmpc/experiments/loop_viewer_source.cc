#include "dexmpc/experiments/loop_viewer_source.h"
#include "dexmpc/core/time_slack.h"

#include <cstdio>

namespace dexmpc {

LoopViewerSource::LoopViewerSource(std::function<LoopParts()> make, const Task& planning)
    : make_(std::move(make)), parts_(make_()), trace_(planning.model.get(), planning.platform) {
  parts_.loop->Begin();
}

void LoopViewerSource::Advance(double seconds) {
  const double end = parts_.plant->time() + seconds;
  mjData* d = parts_.loop->simulation("viewer").mutable_world_data();
  const mjModel* m = parts_.loop->simulation("viewer").world_model();
  while (parts_.plant->time() < end - kTimeSlack && !parts_.loop->done()) {
    // the mouse's push on the selected body, reapplied each step
    if (perturb_.select > 0 && perturb_.active) {
      mju_zero(d->xfrc_applied, 6 * m->nbody);
      mjv_applyPerturbPose(m, d, &perturb_, 0);
      mjv_applyPerturbForce(m, d, &perturb_);
    }
    parts_.loop->Step(nullptr);
  }
}

void LoopViewerSource::Reset() {
  parts_.loop->End();
  parts_ = LoopParts{};
  parts_ = make_();
  parts_.loop->Begin();
}

void LoopViewerSource::AddPlanTrace(mjvScene* scene) {
  const Policy* policy = parts_.loop->policy();
  if (policy && !policy->empty()) {
    trace_.Update(*policy, parts_.loop->target());
  } else {
    trace_.Clear();
  }
  trace_.AddTo(scene);
}

void LoopViewerSource::MoveTarget(double dx, double dy, double dz) {
  const double* t = parts_.loop->target();
  const double moved[3] = {t[0] + dx, t[1] + dy, t[2] + dz};
  parts_.loop->SetTarget(moved);
}

void LoopViewerSource::ApplyPerturbation(const mjvPerturb& perturb) {
  perturb_ = perturb;
  if (!(perturb_.select > 0 && perturb_.active)) {
    mjData* d = parts_.loop->simulation("viewer").mutable_world_data();
    mju_zero(d->xfrc_applied, 6 * parts_.loop->simulation("viewer").world_model()->nbody);
  }
}

std::string LoopViewerSource::Overlay() const {
  const auto& updates = parts_.loop->updates();
  char text[512];
  const double* target = parts_.loop->target();
  if (updates.empty()) {
    std::snprintf(text, sizeof text, "time\t%.2f s\ntarget\t%.3f %.3f %.3f\nplans\t0", parts_.plant->time(),
                  target[0], target[1], target[2]);
    return text;
  }
  const AgentUpdate& u = updates.back();
  const PlannerTimes& p = u.report.times;
  std::snprintf(text, sizeof text,
                "time\t%.2f s\ntarget\t%.3f %.3f %.3f\ncost\t%.4f\nplans\t%zu (one per %.0f ms)\n"
                "iteration\t%.1f ms\nrollout\t%.1f ms\nderivatives\t%.1f ms\nbackward\t%.1f ms\nforward\t%.1f ms",
                parts_.plant->time(), target[0], target[1], target[2], u.report.cost, updates.size(),
                1e3 * parts_.plant->time() / std::max<size_t>(1, updates.size()), p.total, p.rollout,
                p.derivatives, p.backward, p.forward);
  return text;
}

}  // namespace dexmpc
