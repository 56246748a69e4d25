#include "dexmpc/processes/network_plant.h"

#include <cstdio>

#include "dexmpc/processes/process_clock.h"
#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/processes/process_report.h"

namespace dexmpc {
namespace {

ControlNodeSettings NodeSettings(const Platform& platform, const NetworkPlantSettings& s, uint16_t session) {
  const ProcessConfig& c = s.config;
  const net::PeerMap peers = c.peer_map();
  CheckArms(c, platform.num_arms());
  ControlNodeSettings n;
  n.driver_peers.clear();
  for (int arm = 0; peers.DriverOf(arm) >= 0; ++arm) n.driver_peers.push_back(peers.driver(peers.DriverOf(arm)));
  n.state_timeout = c.state_timeout;
  n.sender_id = static_cast<uint16_t>(peers.control());
  n.session = session;
  n.rules = c.receive_rules();
  return n;
}

}  // namespace

NetworkPlant::NetworkPlant(const Task& task, const NetworkPlantSettings& s)
    : planning_(task.model.get()),
      settings_(s),
      hub_peer_(s.config.peer_map().hub()),
      link_(s.config.control, s.config.peers(), s.config.faults, {s.config.peer_map().world()}),
      control_(task.model.get(), task.platform, NodeSettings(task.platform, s, NewSession())),
      gate_(s.config.peer_map().control(), s.config.receive_rules()),
      buffer_(net::kMaxDatagramSize),
      applied_(task.model->nu, 0.0) {
  if (s.world) {
    RemoteWorldSettings w = *s.world;
    w.world_peer = s.config.peer_map().world();
    w.sender_id = static_cast<uint16_t>(s.config.peer_map().control());
    w.session = NewSession();
    w.rules = s.config.receive_rules();
    world_ = std::make_unique<RemoteWorld>(w, &link_);
  }
}

double NetworkPlant::PlatformNow() const { return hub_clock_.ToSender(MonotonicNow()); }

void NetworkPlant::Drain() {
  const double local = MonotonicNow();
  int source = net::kUnknownSource;
  for (size_t n; (n = link_.Receive(local, buffer_, &source)) > 0;) {
    const std::span<const uint8_t> datagram = std::span(buffer_).first(n);
    net::MessageType type;
    if (!net::PeekType(datagram, &type)) continue;
    if (type == net::MessageType::kWorldState) {
      if (world_ && hub_clock_.valid()) world_->Receive(datagram, source, hub_clock_.ToSender(local));
      continue;
    }
    if (gate_.Admissible(datagram, source, &header_, &payload_) && header_.sender == hub_peer_) {
      hub_clock_.Add(header_.timestamp, local);
    }
    if (hub_clock_.valid()) control_.Receive(datagram, source, hub_clock_.ToSender(local));
  }
  net::SessionRefused refused;
  int driver = 0;
  if (control_.status().refusals > refusals_reported_ && control_.refusal(&refused, &driver)) {
    if (refusals_reported_ == 0) {
      std::fprintf(stderr,
                   "control: peer %d refuses this controller's setpoints: the arms are another control session's "
                   "(session %u, heard %.0f ms ago); they pass to this one once it has been silent for the "
                   "drivers' setpoint timeout\n",
                   driver, static_cast<unsigned>(refused.owner_session), 1e3 * refused.owner_silent);
    }
    refusals_reported_ = control_.status().refusals;
  }
}

bool NetworkPlant::Connect(double timeout_s, StopSignal* stop) {
  const double give_up = MonotonicNow() + timeout_s;
  while (MonotonicNow() < give_up && !stop->requested()) {
    link_.Wait(0.01);
    Drain();
    if (control_.has_state() && control_.fresh(PlatformNow()) && (!world_ || world_->has_state())) {
      origin_ = PlatformNow();
      control_.set_time_origin(origin_);
      fresh_ = true;
      return true;
    }
  }
  return false;
}

void NetworkPlant::Observe(PlannerState* state) {
  Drain();
  const bool fresh = control_.fresh(PlatformNow());
  if (fresh != fresh_) {
    if (!fresh) ++stale_reports_;
    std::fprintf(stderr,
                 fresh ? "control: the state is fresh again at %.3f s: planning resumes\n"
                       : "control: no fresh state for %.0f ms at %.3f s: planning stops, no setpoints are sent\n",
                 fresh ? time() : 1e3 * settings_.config.state_timeout, time());
  }
  fresh_ = fresh;
  control_.Observe(state);
}

void NetworkPlant::Step(const Policy* policy) {
  const double now = PlatformNow();
  if (world_ && !started_) {
    world_->Start(now);
    started_ = true;
  }
  if (policy && !policy->empty()) {
    control_.Publish(*policy, now, &link_);
    policy->Action(planning_, now - origin_, nullptr, applied_.data(), nullptr);
  }
  loop_.Tick(MonotonicNow());
  ++steps_;
}

nlohmann::json NetworkPlant::Report() const {
  const ControlNodeStatus& st = control_.status();
  net::ReceiveCounters receive = control_.counters();
  if (world_) receive = Sum(receive, world_->counters());
  return {{"loop", LoopJson(loop_.Figures())},
          {"states", st.states},
          {"plans_sent", st.plans},
          {"plan_resends", st.resends},
          {"stale_periods", st.stale_periods},
          {"mismatched_states", st.mismatched_states},
          {"refusals", st.refusals},  // drivers' SessionRefused answers: the arms were another controller's
          {"hub_clock_offset_ms", 1e3 * hub_clock_.offset()},
          {"world_states", world_ ? world_->states() : 0},
          {"receive", ReceiveJson(receive)},
          {"link", LinkJson(link_)}};
}

}  // namespace dexmpc
