#include "dexmpc/distributed/arm_setpoints.h"

#include <algorithm>
#include <cmath>

#include "dexmpc/core/state.h"

namespace dexmpc {

bool MakeArmSetpoints(const mjModel* m, const Policy& policy, const ModelArm& arm,
                      const FeedforwardSettings& f, net::PolicySetpoints* out) {
  const int knots = policy.horizon() + 1;
  if (policy.empty() || knots > net::kMaxPolicyKnots) return false;
  const int ns = StateDim(m);
  out->arm = static_cast<uint16_t>(arm.index);
  out->knots = knots;
  out->start_time = policy.start_time();
  out->knot_dt = policy.timestep();
  const bool has_contact = !policy.contact_forces().empty();
  for (int k = 0; k < knots; ++k) {
    const double* x = policy.states().data() + k * ns;
    const int running = std::min(k, policy.horizon() - 1);
    const double* u = policy.controls().data() + running * m->nu;
    const double* contact = has_contact ? policy.contact_forces().data() + running * m->nv : nullptr;
    net::JointSetpoint& s = out->knot[k];
    for (int j = 0; j < kArmJoints; ++j) {
      const int actuator = arm.actuator[j];
      double control = u[actuator];
      if (m->actuator_ctrllimited[actuator]) {
        control = std::clamp(control, m->actuator_ctrlrange[2 * actuator], m->actuator_ctrlrange[2 * actuator + 1]);
      }
      s.position[j] = x[arm.qpos_adr[j]];
      s.velocity[j] = x[m->nq + arm.dof_adr[j]];
      s.torque[j] = f.feedforward * control - (contact ? f.contact_feedforward * contact[arm.dof_adr[j]] : 0.0);
    }
  }
  return true;
}

JointTarget SetpointAt(const net::PolicySetpoints& p, double t) {
  JointTarget target;
  if (p.knots <= 0) return target;
  const double s = std::clamp((t - p.start_time) / p.knot_dt, 0.0, static_cast<double>(p.knots - 1));
  const int k = std::min(static_cast<int>(std::floor(s)), std::max(0, p.knots - 2));
  const double w = p.knots > 1 ? s - k : 0.0;
  const net::JointSetpoint& a = p.knot[k];
  const net::JointSetpoint& b = p.knot[std::min(k + 1, p.knots - 1)];
  for (int j = 0; j < kArmJoints; ++j) {
    target.position[j] = a.position[j] + w * (b.position[j] - a.position[j]);
    target.velocity[j] = a.velocity[j] + w * (b.velocity[j] - a.velocity[j]);
    target.torque[j] = a.torque[j] + w * (b.torque[j] - a.torque[j]);
  }
  return target;
}

}  // namespace dexmpc
