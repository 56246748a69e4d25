#include "dexmpc/planners/ilqg/rollout.h"

namespace dexmpc {

void ClampControls(const mjModel* m, double* ctrl) {
  for (int i = 0; i < m->nu; ++i) {
    if (m->actuator_ctrllimited[i]) {
      ctrl[i] = std::clamp(ctrl[i], m->actuator_ctrlrange[2 * i], m->actuator_ctrlrange[2 * i + 1]);
    }
  }
}

}  // namespace dexmpc
