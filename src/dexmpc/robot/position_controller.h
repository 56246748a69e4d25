/// \file
/// The robot-rate loop body for all arms: read every arm's encoders, run its PD controller against
/// the plan's target, send the command. Independent of the planner's rate: the caller evaluates the
/// plan at the robot's time and passes the targets. No allocation after construction.
#pragma once

#include <span>
#include <vector>

#include "dexmpc/core/platform.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

class PositionController {
 public:
  /// One PdSettings per arm.
  explicit PositionController(std::vector<PdSettings> arms);

  /// NominalPdSettings of each arm's Phantom model.
  static PositionController ForArms(const std::vector<ModelArm>& arms);

  /// One tick: for every arm with an encoder sample, computes the command for targets[arm] and
  /// sends it. Arms without a sample get no command (the driver's watchdog then takes over).
  /// Throws std::invalid_argument when the robot or targets have a different number of arms.
  /// Returns the number of arms commanded.
  int Step(Robot* robot, std::span<const JointTarget> targets);

  int num_arms() const { return static_cast<int>(arms_.size()); }
  PdController& arm(int i) { return arms_.at(i); }
  const PdController& arm(int i) const { return arms_.at(i); }

 private:
  std::vector<PdController> arms_;
};

}  // namespace dexmpc
