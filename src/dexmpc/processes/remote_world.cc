#include "dexmpc/processes/remote_world.h"

#include <algorithm>

#include "dexmpc/core/error.h"

namespace dexmpc {

RemoteWorld::RemoteWorld(const RemoteWorldSettings& s, net::DatagramSink* sink)
    : mirror_(s.world_path, s.variation),
      phantom_(&mirror_, s.phantom),
      access_(&mirror_),
      settings_(s),
      sink_(sink),
      filter_(s.sender_id, s.rules),
      sender_(s.sender_id, s.session, s.rules.key) {}

void RemoteWorld::Receive(std::span<const uint8_t> datagram, int source, double now) {
  now_ = now;
  if (!filter_.Accept(datagram, source, now, &header_, &payload_)) return;
  const auto* world = std::get_if<net::WorldState>(&payload_);
  const mjModel* m = mirror_.model();
  if (!world || world->state.nq != m->nq || world->state.nv != m->nv || world->state.nmocap != m->nmocap) return;
  mjData* d = mirror_.mutable_data();
  const net::EstimatedState& s = world->state;
  d->time = s.time;
  std::copy_n(s.qpos.begin(), m->nq, d->qpos);
  std::copy_n(s.qvel.begin(), m->nv, d->qvel);
  for (int b = 0; b < m->nmocap; ++b) {
    std::copy_n(s.mocap[b].begin(), 3, d->mocap_pos + 3 * b);
    std::copy_n(s.mocap[b].begin() + 3, 4, d->mocap_quat + 4 * b);
  }
  mj_kinematics(m, d);
  ++states_;
}

void RemoteWorld::Send(net::WorldCommandCode code, int index, std::span<const double> values) {
  net::WorldCommand c;
  c.code = code;
  c.index = index;
  std::copy(values.begin(), values.end(), c.values.begin());
  sender_.Send(sink_, settings_.world_peer, now_, c);
}

void RemoteWorld::Start(double now) {
  now_ = now;
  Send(net::WorldCommandCode::kStart, 0, {});
}

void RemoteWorld::SetTarget(const double pos[3], const double quat[4]) {
  access_.SetTarget(pos, quat);  // the mirror shows it at once
  const double pose[7] = {pos[0], pos[1], pos[2], quat[0], quat[1], quat[2], quat[3]};
  Send(net::WorldCommandCode::kSetTarget, 0, pose);
}

void RemoteWorld::MoveBase(int arm, const double pos[3], const double quat[4]) {
  const double pose[7] = {pos[0], pos[1], pos[2], quat[0], quat[1], quat[2], quat[3]};
  Send(net::WorldCommandCode::kMoveBase, arm, pose);
}

void RemoteWorld::VaryWorld(const WorldVariation&) {
  throw InputError("", "change-object", "the world runs in its own process: it cannot be changed mid-run over the network");
}

void RemoteWorld::ApplyForce(int body, const double force[3]) {
  Send(net::WorldCommandCode::kApplyForce, body, std::span(force, 3));
}

}  // namespace dexmpc
