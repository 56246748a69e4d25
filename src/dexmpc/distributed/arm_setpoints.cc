#include "dexmpc/distributed/arm_setpoints.h"

#include <algorithm>

#include "dexmpc/core/state.h"

namespace dexmpc {

static_assert(kMaxPlanKnots == net::kMaxPolicyKnots, "a plan of the servo fits one setpoints message");

bool MakeArmPlan(const mjModel* m, const Policy& policy, const ModelArm& arm, ArmPlan* out) {
  const int knots = policy.horizon() + 1;
  if (policy.empty() || knots > static_cast<int>(out->knot.size())) return false;
  const int ns = StateDim(m);
  out->id = policy.update();
  out->knots = knots;
  out->start_time = policy.start_time();
  out->knot_dt = policy.timestep();
  const bool has_contact = !policy.contact_forces().empty();
  for (int k = 0; k < knots; ++k) {
    const double* x = policy.states().data() + k * ns;
    const int running = std::min(k, policy.horizon() - 1);
    const double* u = policy.controls().data() + running * m->nu;
    const double* contact = has_contact ? policy.contact_forces().data() + running * m->nv : nullptr;
    PlanKnot& knot = out->knot[k];
    for (int j = 0; j < kArmJoints; ++j) {
      const int actuator = arm.actuator[j];
      double control = u[actuator];
      if (m->actuator_ctrllimited[actuator]) {
        control = std::clamp(control, m->actuator_ctrlrange[2 * actuator], m->actuator_ctrlrange[2 * actuator + 1]);
      }
      knot.position[j] = x[arm.qpos_adr[j]];
      knot.velocity[j] = x[m->nq + arm.dof_adr[j]];
      knot.control[j] = control;
      knot.contact[j] = contact ? contact[arm.dof_adr[j]] : 0.0;
    }
  }
  return true;
}

bool ToSetpoints(const ArmPlan& plan, int arm, net::PolicySetpoints* out) {
  if (plan.knots > net::kMaxPolicyKnots) return false;
  out->arm = static_cast<uint16_t>(arm);
  out->knots = plan.knots;
  out->plan = static_cast<uint32_t>(plan.id);
  out->start_time = plan.start_time;
  out->knot_dt = plan.knot_dt;
  for (int k = 0; k < plan.knots; ++k) {
    const PlanKnot& a = plan.knot[k];
    out->knot[k] = {a.position, a.velocity, a.control, a.contact};
  }
  return true;
}

bool FromSetpoints(const net::PolicySetpoints& setpoints, ArmPlan* out) {
  if (setpoints.knots > static_cast<int>(out->knot.size())) return false;
  out->id = setpoints.plan;
  out->knots = setpoints.knots;
  out->start_time = setpoints.start_time;
  out->knot_dt = setpoints.knot_dt;
  for (int k = 0; k < setpoints.knots; ++k) {
    const net::JointSetpoint& s = setpoints.knot[k];
    out->knot[k] = {s.position, s.velocity, s.control, s.contact};
  }
  return true;
}

}  // namespace dexmpc
