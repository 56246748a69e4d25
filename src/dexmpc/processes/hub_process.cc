#include "dexmpc/processes/hub_process.h"

#include <array>
#include <cstdio>
#include <vector>

#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/processes/clock_sync.h"
#include "dexmpc/processes/loop_stats.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/process_report.h"
#include "dexmpc/processes/udp_link.h"

namespace dexmpc {

int RunHubProcess(const Task& task, const HubProcessSettings& s, StopSignal* stop) {
  const ProcessConfig& c = s.config;
  const net::PeerMap peers = c.peer_map();
  CheckArms(c, task.platform.num_arms());
  HubNodeSettings ns;
  ns.estimator = s.estimator;
  // frames are timed by the tracker's stamps, which the network's jitter does not move
  ns.estimator.mocap_timing = MocapTiming::kCaptureTime;
  ns.control_peer = peers.control();
  ns.sender_id = static_cast<uint16_t>(peers.hub());
  ns.session = NewSession();
  ns.rules = c.receive_rules();
  HubNode hub(task.model.get(), task.platform, ns);
  const net::ReceiveFilter gate(ns.sender_id, ns.rules);  // which datagrams may set a sender's clock
  UdpLink link(c.hub, c.peers(), c.faults);
  std::array<ClockSync, net::ReceiveFilter::kMaxSenders> clocks;
  const int reference = peers.driver(0);
  net::Header header;
  net::Payload payload;
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  LoopStats loop;
  std::printf("hub: on %s, %.0f Hz\n", c.hub.ToString().c_str(), c.hub_rate);
  std::fflush(stdout);
  const double start = MonotonicNow(), period = 1.0 / c.hub_rate;
  for (int64_t k = 1; !stop->requested() && MonotonicNow() - start < s.duration; ++k) {
    SleepUntil(start + k * period);
    const double local = MonotonicNow();
    int source = net::kUnknownSource;
    for (size_t n; (n = link.Receive(local, buffer, &source)) > 0;) {
      const std::span<const uint8_t> datagram = std::span(buffer).first(n);
      if (gate.Admissible(datagram, source, &header, &payload)) clocks[header.sender].Add(header.timestamp, local);
      if (clocks[reference].valid()) hub.Receive(datagram, source, clocks[reference].ToSender(local));
    }
    if (!clocks[reference].valid()) continue;  // no driver heard yet
    hub.Tick(clocks[reference].ToSender(local), &link);
    loop.Tick(local);
  }
  nlohmann::json offsets = nlohmann::json::object();
  for (size_t i = 0; i < clocks.size(); ++i) {
    if (clocks[i].valid()) offsets[std::to_string(i)] = 1e3 * clocks[i].offset();
  }
  const HubNodeStatus& st = hub.status();
  WriteProcessReport(s.report, {{"process", "hub"},
                                {"cpu_s", CpuSeconds()},
                                {"loop", LoopJson(loop.Figures())},
                                {"encoder_samples", st.encoder_samples},
                                {"frames", st.frames},
                                {"states", st.states},
                                {"rejected_inputs", st.rejected_inputs},
                                {"clock_offsets_ms", offsets},
                                {"receive", ReceiveJson(hub.counters())},
                                {"link", LinkJson(link)}});
  return 0;
}

}  // namespace dexmpc
