// The paper's platform as its generated planning model describes it (models/phantom/
// planning.xml), through its Platform (core/platform.h): the tests' source of each arm's
// addresses, nominal calibration and PD gains, so no test assumes which arm is which Phantom.
#pragma once

#include <string>
#include <vector>

#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/pd_controller.h"

namespace dexmpc::testing {

inline const std::vector<ModelArm>& PlatformArms() {
  static const std::vector<ModelArm> arms = [] {
    const std::string path = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";
    const ModelPtr m = LoadModel(path);
    return Platform(m.get(), path).arms();  // a copy: the Platform is a temporary
  }();
  return arms;
}

inline ArmCalibration PlatformCalibration(int arm) { return NominalCalibration(PlatformArms().at(arm).phantom); }
inline PdSettings PlatformPdSettings(int arm) { return NominalPdSettings(PlatformArms().at(arm).phantom); }

}  // namespace dexmpc::testing
