/// \file
/// The estimation hub's process loop (`dexmpc hub`), without its sockets: it fuses the drivers'
/// encoder streams and the motion capture's frames (estimation/state_estimator.h) and sends the
/// state to the control process at its own rate.
///
/// A frame's arrival time is when the hub received it (its clock). The state is estimated at the
/// time of the newest encoder samples of every arm (the oldest of the arms' newest), not at the
/// hub's `now`: the arms are then where their encoders say, not extrapolated across the network's
/// delay, and the object's filter is predicted to the same time. The held object's mass is
/// identified as in one process (estimator settings' identify_mass), from the torques the drivers
/// report with each arm's encoder sample (what its motors applied over the period before it).
#pragma once

#include <span>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/estimation/state_estimator.h"
#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"

namespace dexmpc {

struct HubNodeSettings {
  StateEstimatorSettings estimator;
  int control_peer = 5;  ///< where the state goes
  uint16_t sender_id = 4, session = 1;  ///< sender_id: its peer number
  net::ReceiveRules rules;  ///< the receive filter's, and the key
};

struct HubNodeStatus {
  uint64_t encoder_samples = 0, frames = 0, states = 0;
  uint64_t rejected_inputs = 0;  ///< inputs the estimator refused (InputStatus not ok)
};

class HubNode {
 public:
  /// planning: the planning model (must outlive the node). Throws like StateEstimator.
  HubNode(const mjModel* planning, const Platform& platform, const HubNodeSettings& settings = {});

  /// A datagram from a driver (encoder samples) or the mocap (a frame) that came from peer
  /// `source`, received at `now`.
  void Receive(std::span<const uint8_t> datagram, int source, double now);

  /// Estimates the state (at the arms' newest samples, at most `now`) and sends it (flag bit 0:
  /// the estimate is ready).
  void Tick(double now, net::DatagramSink* sink);

  const StateEstimator& estimator() const { return estimator_; }
  const HubNodeStatus& status() const { return status_; }
  const net::ReceiveCounters& counters() const { return filter_.counters(); }

 private:
  const mjModel* m_;
  HubNodeSettings settings_;
  StateEstimator estimator_;
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  MocapFrame frame_;
  PlannerState state_;
  net::EstimatedState message_;
  net::MessageSender sender_;
  std::vector<double> newest_sample_;  // per arm (-inf: none yet)
  HubNodeStatus status_;
};

/// A state message's sizes and values for model m: qpos (nq), qvel (nv), the mocap bodies' poses
/// (3 and 4 per body); time, mass and flags are the caller's.
void FillStateMessage(const mjModel* m, const double* qpos, const double* qvel, const double* mocap_pos,
                      const double* mocap_quat, net::EstimatedState* message);

/// The planner's state from an estimated-state message (sized by state->Allocate(m)); false when
/// the message's sizes are not the model's.
bool ToPlannerState(const mjModel* m, const net::EstimatedState& message, PlannerState* state);
/// The held object's parameters an estimated-state message carries (a mass of 0: not identified).
ObjectParameters ToObjectParameters(const net::EstimatedState& message);

}  // namespace dexmpc
