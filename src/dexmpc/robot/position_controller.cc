#include "dexmpc/robot/position_controller.h"

#include <stdexcept>

namespace dexmpc {

PositionController::PositionController(std::vector<PdSettings> arms) {
  arms_.reserve(arms.size());
  for (const PdSettings& settings : arms) arms_.emplace_back(settings);
}

PositionController PositionController::ForArms(const std::vector<ModelArm>& arms) {
  return PositionController(NominalPdSettings(arms));
}

int PositionController::Step(Robot* robot, std::span<const JointTarget> targets) {
  const int n = num_arms();
  if (robot->num_arms() != n || static_cast<int>(targets.size()) != n) {
    throw std::invalid_argument("PositionController: the robot, the controller and the targets differ in arms");
  }
  int commanded = 0;
  for (int i = 0; i < n; ++i) {
    EncoderSample sample;
    if (!robot->ReadEncoders(i, &sample)) continue;
    robot->SendCommand(i, arms_[i].Update(sample, targets[i]));
    ++commanded;
  }
  return commanded;
}

}  // namespace dexmpc
