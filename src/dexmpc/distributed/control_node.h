/// \file
/// The control process's network side (`dexmpc control`), without its sockets and its agent: it
/// takes the hub's state and sends each new plan's setpoints to the arms' drivers (its knots:
/// distributed/arm_setpoints.h; the drivers compose the feedforward). When no new plan
/// has come for resend_period it sends the newest again: a driver then hears from a live
/// controller every resend_period even when the planner is slow, and a lost datagram is made good
/// before the driver's timeout (its 50 ms would otherwise take three losses in a row of a plan
/// every 15 ms; with resends, five).
///
/// The state is fresh while the newest accepted one is at most state_timeout old (its own time
/// against `now`). When it is not, the node sends no setpoints (the drivers then damp the arms
/// after their own timeout) and says so (fresh() turns false, stale_periods counts each start of
/// one); the caller stops planning from it. A new state makes it fresh again.
///
/// The drivers answer setpoints they refuse because another control session owns the arms
/// (net::SessionRefused): the node counts the answers that name its session (refusals()) and keeps
/// the newest.
///
/// Times: `now` and the states' are the platform's (the arms' clock, as the hub stamps them). The
/// planner may count from its own start instead: with a time origin set, Observe gives the
/// state's time less the origin and Publish adds it to the policy's times.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/distributed/arm_setpoints.h"
#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/core/planner_state.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/robot/arm_chain.h"

namespace dexmpc {

struct ControlNodeSettings {
  std::vector<int> driver_peers = {1, 1, 2, 2};  ///< per arm: where its setpoints go
  double state_timeout = 0.02;  ///< s
  double resend_period = 0.01;  ///< s
  uint16_t sender_id = 5, session = 1;  ///< sender_id: its peer number
  net::ReceiveRules rules;      ///< the receive filter's, and the key
};

struct ControlNodeStatus {
  uint64_t states = 0;          ///< accepted
  uint64_t plans = 0;           ///< plans whose setpoints were sent
  uint64_t resends = 0;         ///< times the newest plan's setpoints were sent again
  uint64_t stale_periods = 0;   ///< times the state went stale
  uint64_t mismatched_states = 0;  ///< states whose sizes are not the model's
  uint64_t refusals = 0;        ///< drivers' SessionRefused answers naming this node's session
};

class ControlNode {
 public:
  /// planning: the planning model (must outlive the node). Throws InputError for a model without
  /// the arms' chains, std::invalid_argument for a peer list that is not one per arm.
  ControlNode(const mjModel* planning, const Platform& platform, const ControlNodeSettings& settings = {});

  /// A datagram from the hub (the estimated state) or a driver (a refusal) that came from peer
  /// `source`, received at `now`.
  void Receive(std::span<const uint8_t> datagram, int source, double now);
  /// The newest refusal naming this node's session, and the driver that sent it; false before one.
  bool refusal(net::SessionRefused* refusal, int* driver) const;

  /// Whether the newest state is fresh at `now` (counts the start of a stale period).
  bool fresh(double now);
  bool has_state() const { return has_state_; }
  /// The newest state as the planner's (sized by state->Allocate(planning)); false before one.
  bool Observe(PlannerState* state) const;
  /// The held object's parameters the newest state carries (NaN before one, or not identified).
  ObjectParameters identified_object() const;

  /// Sends the policy's setpoints to the drivers if it is a new plan (or again, resend_period after
  /// the last sending) and the state is fresh.
  void Publish(const Policy& policy, double now, net::DatagramSink* sink);

  void set_time_origin(double origin) { origin_ = origin; }

  const ControlNodeStatus& status() const { return status_; }
  const net::ReceiveCounters& counters() const { return filter_.counters(); }

 private:
  const mjModel* m_;
  ControlNodeSettings settings_;
  std::vector<ModelArm> arms_;
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  net::EstimatedState state_;
  double state_received_ = 0;  // when state_ was received
  net::SessionRefused refusal_;
  int refusing_driver_ = -1;
  bool has_state_ = false, was_fresh_ = false;
  bool published_ = false;
  double origin_ = 0;
  uint64_t last_update_ = 0;
  ArmPlan plan_;  // scratch: an arm's plan before its wire form
  std::vector<net::PolicySetpoints> setpoints_;  // per arm: the newest plan's
  double last_sent_ = -INFINITY;
  net::MessageSender sender_;
  ControlNodeStatus status_;
};

}  // namespace dexmpc
