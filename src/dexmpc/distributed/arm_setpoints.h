// A plan as its arms' drivers need it: per arm, the planned joint positions and velocities and
// the feedforward torques on the plan's knots (net::PolicySetpoints), made by the control
// process from the published Policy, and evaluated by each driver at its own 1 kHz.
//
// The knots are the plan's: k = 0 .. horizon at start_time + k timestep. The torque of knot k is
//   feedforward * u_k - contact_feedforward * (J_cᵀ f_c)_k     (model joints; the running knot's
//   values, the last knot repeating the one before)
// and SetpointAt interpolates all three linearly, clamped to the horizon, which is what
// RobotPlant does with the Policy in one process: the driver follows the same targets.
#pragma once

#include <mujoco/mujoco.h>

#include "dexmpc/net/messages.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/pd_controller.h"

namespace dexmpc {

struct FeedforwardSettings {
  double feedforward = 0;          // fraction of the plan's controls
  double contact_feedforward = kDefaultContactFeedforward;  // fraction of the plan's contact torques
};

// The setpoints of an arm of the planning model m (its joints' states, its motors' controls
// clamped to their ranges). False (out unchanged) for an empty policy or one longer than
// net::kMaxPolicyKnots knots.
bool MakeArmSetpoints(const mjModel* m, const Policy& policy, const ModelArm& arm,
                      const FeedforwardSettings& feedforward, net::PolicySetpoints* out);

// The target at time t (clamped to the knots' span).
JointTarget SetpointAt(const net::PolicySetpoints& setpoints, double t);

}  // namespace dexmpc
