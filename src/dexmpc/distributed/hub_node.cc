#include "dexmpc/distributed/hub_node.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dexmpc/core/state.h"

namespace dexmpc {
HubNode::HubNode(const mjModel* planning, const Platform& platform, const HubNodeSettings& settings)
    : m_(planning), settings_(settings), estimator_(planning, platform, settings.estimator),
      filter_(settings.sender_id, settings.rules), sender_(settings.sender_id, settings.session, settings.rules.key) {
  if (m_->nq > net::kMaxStateSize || m_->nv > net::kMaxStateSize || m_->nmocap > net::kMaxMocapBodies || m_->na > 0) {
    throw std::invalid_argument("HubNode: the planning model's state does not fit the state message");
  }
  frame_.Reserve(net::kMaxMocapPoints);
  state_.Allocate(m_);
  newest_sample_.assign(estimator_.num_arms(), -INFINITY);
}

void HubNode::Receive(std::span<const uint8_t> datagram, int source, double now) {
  if (!filter_.Accept(datagram, source, now, &header_, &payload_)) return;
  if (const auto* samples = std::get_if<net::EncoderSamples>(&payload_)) {
    for (int k = 0; k < samples->count; ++k) {
      const net::ArmEncoderSample& s = samples->arms[k];
      if (s.arm >= estimator_.num_arms()) {
        ++status_.rejected_inputs;
        continue;
      }
      const InputStatus status = estimator_.AddEncoders(s.arm, EncoderSample{s.time, s.counts});
      status_.rejected_inputs += status != InputStatus::kAccepted;
      if (status == InputStatus::kAccepted) {
        newest_sample_[s.arm] = std::max(newest_sample_[s.arm], s.time);
        // the torques the arm applied before the sample: the held object's mass
        estimator_.AddArmTorques(s.arm, s.time, s.torque);
      }
      ++status_.encoder_samples;
    }
  } else if (const auto* points = std::get_if<net::MocapPoints>(&payload_)) {
    frame_.capture_time = points->capture_time;
    frame_.arrival_time = now;
    frame_.frame_number = static_cast<int>(points->frame_number);
    frame_.points.clear();
    for (int i = 0; i < points->count; ++i) {
      frame_.points.emplace_back(points->points[i][0], points->points[i][1], points->points[i][2]);
    }
    status_.rejected_inputs += estimator_.AddMocapFrame(frame_) != InputStatus::kAccepted;
    ++status_.frames;
  }
}

void HubNode::Tick(double now, net::DatagramSink* sink) {
  double time = now;
  for (double t : newest_sample_) time = std::min(time, t);
  if (!std::isfinite(time)) time = now;  // an arm without samples yet
  const bool ready = estimator_.Estimate(time, &state_);
  message_.time = state_.time;
  const ObjectParameters& object = estimator_.identified_object();
  message_.object_mass = std::isfinite(object.mass) ? object.mass : 0.0;
  message_.object_radius_change = std::isfinite(object.radius_change) ? object.radius_change : 0.0;
  message_.flags = ready ? 1u : 0u;
  FillStateMessage(m_, state_.state.data(), state_.state.data() + m_->nq, state_.mocap_pos.data(),
                   state_.mocap_quat.data(), &message_);
  status_.states += sender_.Send(sink, settings_.control_peer, now, message_);
}

void FillStateMessage(const mjModel* m, const double* qpos, const double* qvel, const double* mocap_pos,
                      const double* mocap_quat, net::EstimatedState* message) {
  message->nq = m->nq;
  message->nv = m->nv;
  message->nmocap = m->nmocap;
  for (int i = 0; i < m->nq; ++i) message->qpos[i] = qpos[i];
  for (int i = 0; i < m->nv; ++i) message->qvel[i] = qvel[i];
  for (int b = 0; b < m->nmocap; ++b) {
    for (int k = 0; k < 3; ++k) message->mocap[b][k] = mocap_pos[3 * b + k];
    for (int k = 0; k < 4; ++k) message->mocap[b][3 + k] = mocap_quat[4 * b + k];
  }
}

bool ToPlannerState(const mjModel* m, const net::EstimatedState& message, PlannerState* state) {
  if (message.nq != m->nq || message.nv != m->nv || message.nmocap != m->nmocap || m->na > 0) return false;
  state->time = message.time;
  for (int i = 0; i < m->nq; ++i) state->state[i] = message.qpos[i];
  for (int i = 0; i < m->nv; ++i) state->state[m->nq + i] = message.qvel[i];
  for (int b = 0; b < m->nmocap; ++b) {
    for (int k = 0; k < 3; ++k) state->mocap_pos[3 * b + k] = message.mocap[b][k];
    for (int k = 0; k < 4; ++k) state->mocap_quat[4 * b + k] = message.mocap[b][3 + k];
  }
  return true;
}

ObjectParameters ToObjectParameters(const net::EstimatedState& message) {
  return ObjectParameters{.mass = message.object_mass > 0 ? message.object_mass : NAN,
                          .radius_change = message.object_radius_change};
}

}  // namespace dexmpc
