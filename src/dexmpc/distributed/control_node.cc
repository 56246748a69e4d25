#include "dexmpc/distributed/control_node.h"

#include <stdexcept>

#include "dexmpc/distributed/hub_node.h"

namespace dexmpc {

ControlNode::ControlNode(const mjModel* planning, const Platform& platform, const ControlNodeSettings& settings)
    : m_(planning),
      settings_(settings),
      arms_(platform.RequireArms("the control node")),
      filter_(settings.sender_id, settings.rules),
      sender_(settings.sender_id, settings.session, settings.rules.key) {
  if (settings.driver_peers.size() != arms_.size()) {
    throw std::invalid_argument("ControlNodeSettings: driver_peers must name one peer per arm");
  }
  setpoints_.resize(arms_.size());
  plan_ = MakeArmPlanStorage(net::kMaxPolicyKnots);
}

void ControlNode::Receive(std::span<const uint8_t> datagram, int source, double now) {
  if (!filter_.Accept(datagram, source, now, &header_, &payload_)) return;
  if (const auto* refused = std::get_if<net::SessionRefused>(&payload_)) {
    if (refused->refused_session != settings_.session) return;  // another controller's
    refusal_ = *refused;
    refusing_driver_ = header_.sender;
    ++status_.refusals;
    return;
  }
  const auto* state = std::get_if<net::EstimatedState>(&payload_);
  if (!state || !(state->flags & 1u)) return;
  if (state->nq != m_->nq || state->nv != m_->nv || state->nmocap != m_->nmocap) {
    ++status_.mismatched_states;
    return;
  }
  if (has_state_ && state->time < state_.time) return;
  state_ = *state;
  state_received_ = now;
  has_state_ = true;
  ++status_.states;
}

bool ControlNode::fresh(double now) {
  // aged from its time or its receipt, whichever is earlier: a state dated ahead of the
  // receiver's clock (within the filter's bound) does not stay fresh longer for it
  const bool fresh = has_state_ && now - std::fmin(state_.time, state_received_) <= settings_.state_timeout;
  if (was_fresh_ && !fresh) ++status_.stale_periods;
  was_fresh_ = fresh;
  return fresh;
}

bool ControlNode::refusal(net::SessionRefused* refusal, int* driver) const {
  if (refusing_driver_ < 0) return false;
  *refusal = refusal_;
  *driver = refusing_driver_;
  return true;
}

ObjectParameters ControlNode::identified_object() const {
  return has_state_ ? ToObjectParameters(state_) : ObjectParameters{};
}

bool ControlNode::Observe(PlannerState* state) const {
  if (!has_state_ || !ToPlannerState(m_, state_, state)) return false;
  state->time -= origin_;
  return true;
}

void ControlNode::Publish(const Policy& policy, double now, net::DatagramSink* sink) {
  if (policy.empty() || !fresh(now)) return;
  const bool is_new = !published_ || policy.update() != last_update_;
  if (!is_new && now - last_sent_ < settings_.resend_period) return;
  if (is_new) {
    for (size_t arm = 0; arm < arms_.size(); ++arm) {
      if (!MakeArmPlan(m_, policy, arms_[arm], &plan_)) return;
      plan_.start_time += origin_;
      ToSetpoints(plan_, arms_[arm].index, &setpoints_[arm]);
    }
    published_ = true;
    last_update_ = policy.update();
    ++status_.plans;
  } else {
    ++status_.resends;
  }
  for (size_t arm = 0; arm < arms_.size(); ++arm) sender_.Send(sink, settings_.driver_peers[arm], now, setpoints_[arm]);
  last_sent_ = now;
}

}  // namespace dexmpc
