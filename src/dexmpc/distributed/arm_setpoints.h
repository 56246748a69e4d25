/// \file
/// A plan as the robot-rate loop of an arm takes it (robot/arm_servo.h: ArmPlan), made from the
/// published Policy, and its wire form (net::PolicySetpoints) between the control process and the
/// drivers.
///
/// The knots are the plan's: k = 0 .. horizon at start_time + k timestep, with the planned joint
/// positions and velocities of knot k, and the plan's motor torques (clamped to the motors'
/// ranges) and contact torques J_cᵀ f_c of the running knot k (the last knot repeating the one
/// before), all on the arm's model joints. The servo composes the feedforward from them. Nothing
/// here allocates.
#pragma once

#include <mujoco/mujoco.h>

#include "dexmpc/net/messages.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/arm_servo.h"

namespace dexmpc {

/// The plan of an arm of the planning model m; its id is the policy's update counter. False (out
/// unchanged) for an empty policy or one of more knots than out has room for.
bool MakeArmPlan(const mjModel* m, const Policy& policy, const ModelArm& arm, ArmPlan* out);

/// The wire form of an arm's plan for platform arm `arm` (the id modulo 2^32); false (out
/// unchanged) for a plan of more than net::kMaxPolicyKnots knots.
bool ToSetpoints(const ArmPlan& plan, int arm, net::PolicySetpoints* out);
/// The plan of a setpoints message; false (out unchanged) when out has no room for its knots.
bool FromSetpoints(const net::PolicySetpoints& setpoints, ArmPlan* out);

}  // namespace dexmpc
