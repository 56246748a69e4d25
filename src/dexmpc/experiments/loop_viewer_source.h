/// \file
/// What the viewer shows of a closed loop: the world, the plan's trace, the targets, the
/// planner's figures; keys and the mouse change targets and push bodies.
#pragma once

#include <functional>
#include <memory>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/render/plan_trace.h"
#include "dexmpc/render/viewer_source.h"

namespace dexmpc {

/// A closed loop and the parts it borrows, made anew on Reset.
struct LoopParts {
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Planner> planner;
  std::unique_ptr<Agent> agent;
  std::unique_ptr<ClosedLoop> loop;
};

class LoopViewerSource : public ViewerSource {
 public:
  /// make builds the parts (the loop's duration bounds the session). planning: the planning model.
  LoopViewerSource(std::function<LoopParts()> make, const Task& planning);

  const mjModel* model() const override { return parts_.loop->simulation("viewer").world_model(); }
  const mjData* data() const override { return parts_.loop->simulation("viewer").world_data(); }
  void Advance(double seconds) override;
  void Reset() override;
  void AddPlanTrace(mjvScene* scene) override;
  void MoveTarget(double dx, double dy, double dz) override;
  void ApplyPerturbation(const mjvPerturb& perturb) override;
  std::string Overlay() const override;

  ClosedLoop& loop() { return *parts_.loop; }

 private:
  std::function<LoopParts()> make_;
  LoopParts parts_;
  PlanTrace trace_;
  mjvPerturb perturb_{};
};

}  // namespace dexmpc
