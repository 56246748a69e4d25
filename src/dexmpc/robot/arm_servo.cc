#include "dexmpc/robot/arm_servo.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dexmpc {
namespace {

PdSettings ComposedFeedforward(PdSettings pd) {
  pd.feedforward_scale = 1;  // the servo composes the feedforward torque
  return pd;
}

// The knot at or before t and the weight of the next one, over knots 0 .. last (as Policy
// locates a time: clamped to the span, the weight 0 outside it).
void Locate(const ArmPlan& plan, double t, int last, int* k, double* w) {
  const double s = (t - plan.start_time) / plan.knot_dt;
  if (!(s > 0)) {
    *k = 0;
    *w = 0;
  } else if (s >= last) {
    *k = last;
    *w = 0;
  } else {
    *k = static_cast<int>(std::floor(s));
    *w = s - *k;
  }
}

JointArray Between(const JointArray& a, const JointArray& b, double w) {
  JointArray out;
  for (int j = 0; j < kArmJoints; ++j) out[j] = (1 - w) * a[j] + w * b[j];
  return out;
}

}  // namespace

ArmPlan MakeArmPlanStorage(int max_knots) {
  if (max_knots <= 0) throw std::invalid_argument("ArmPlan: max_knots must be > 0");
  ArmPlan plan;
  plan.knot.resize(max_knots);
  return plan;
}

ArmServo::ArmServo(const PdSettings& pd, const ArmServoSettings& settings, int max_knots)
    : settings_(settings), pd_(ComposedFeedforward(pd)), blend_(settings.plan_blend), limits_(settings.limits), plan_(MakeArmPlanStorage(max_knots)) {
  if (!(settings.target_lead >= 0) || !std::isfinite(settings.target_lead)) {
    throw std::invalid_argument("ArmServoSettings: target_lead must be finite and >= 0");
  }
  if (!(settings.setpoint_timeout > 0)) throw std::invalid_argument("ArmServoSettings: setpoint_timeout must be > 0");
  for (double d : settings.damping) {
    if (!(d >= 0)) throw std::invalid_argument("ArmServoSettings: damping must be >= 0");
  }
}

bool ArmServo::SetPlan(const ArmPlan& plan, double now) {
  if (plan.knots <= 0 || plan.knots > static_cast<int>(plan_.knot.size()) ||
      plan.knots > static_cast<int>(plan.knot.size()) || !(plan.knot_dt > 0)) {
    return false;
  }
  new_plan_ = new_plan_ || !has_plan_ || plan.id != plan_.id;
  plan_.id = plan.id;
  plan_.start_time = plan.start_time;
  plan_.knot_dt = plan.knot_dt;
  plan_.knots = plan.knots;
  std::copy_n(plan.knot.begin(), plan.knots, plan_.knot.begin());
  has_plan_ = true;
  heard_ = now;
  return true;
}

void ArmServo::Confirm(double now) {
  if (has_plan_) heard_ = now;
}

JointTarget ArmServo::PlanTarget(double t) const {
  JointTarget target;
  if (!has_plan_) return target;
  const int last = plan_.knots - 1;
  int k;
  double w;
  Locate(plan_, t, last, &k, &w);
  const PlanKnot& a = plan_.knot[k];
  const PlanKnot& b = plan_.knot[std::min(k + 1, last)];
  target.position = Between(a.position, b.position, w);
  target.velocity = Between(a.velocity, b.velocity, w);
  // the torques are given on the running knots, the last knot's repeating the one before
  const int last_running = std::max(0, last - 1);
  Locate(plan_, t, last_running, &k, &w);
  const PlanKnot& c = plan_.knot[k];
  const PlanKnot& d = plan_.knot[std::min(k + 1, last_running)];
  const JointArray control = Between(c.control, d.control, w);
  const JointArray contact = Between(c.contact, d.contact, w);
  for (int j = 0; j < kArmJoints; ++j) {
    target.torque[j] = settings_.feedforward * control[j] - settings_.contact_feedforward * contact[j];
  }
  return target;
}

MotorCommand ArmServo::Update(const EncoderSample& sample) {
  const bool was_damping = damping_;
  damping_ = !has_plan_ || sample.time - heard_ > settings_.setpoint_timeout;
  MotorCommand command;
  if (!damping_) {
    const JointTarget target = PlanTarget(sample.time + settings_.target_lead);
    if (new_plan_) blend_.Switch(sample.time, plan_target_, target);
    new_plan_ = false;
    plan_target_ = target;
    target_ = blend_.Apply(sample.time, target);
    pd_.Decode(sample);  // the measured angles the target slews from
    limits_.LimitTarget(sample.time, pd_.model_angles(), &target_);
    command = pd_.Update(sample, target_);
  } else {
    pd_.Update(sample, JointTarget{});  // keeps the velocity estimate current
    blend_.Reset();                     // the next plan replaces no plan: nothing to blend from
    new_plan_ = has_plan_;
    target_ = JointTarget{};
    ++damped_ticks_;
    damping_onsets_ += !was_damping;
    limits_.NoTarget(sample.time);
    command.time = sample.time;
    for (int j = 0; j < kArmJoints; ++j) command.torque[j] = -settings_.damping[j] * pd_.velocities()[j];
  }
  limits_.LimitCommand(pd_.velocities(), &command);
  return command;
}

}  // namespace dexmpc
