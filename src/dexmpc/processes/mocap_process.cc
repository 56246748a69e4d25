#include "dexmpc/processes/mocap_process.h"

#include <cstdio>
#include <vector>

#include "dexmpc/distributed/mocap_node.h"
#include "dexmpc/processes/clock_sync.h"
#include "dexmpc/processes/loop_stats.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/process_report.h"
#include "dexmpc/processes/udp_link.h"

namespace dexmpc {

int RunMocapProcess(const MocapProcessSettings& s, StopSignal* stop) {
  const ProcessConfig& c = s.config;
  const net::PeerMap peers = c.peer_map();
  UdpLink link(c.mocapd, c.peers());  // the cameras' wire: no faults
  MocapNodeSettings ns;
  ns.hub_peer = peers.hub();
  ns.sender_id = static_cast<uint16_t>(peers.mocap());
  ns.session = NewSession();
  ns.rules = c.receive_rules();
  MocapNode node(ns);
  const net::ReceiveFilter gate(ns.sender_id, ns.rules);  // which datagrams may set the tracker's clock
  ClockSync tracker_clock;
  net::Header header;
  net::Payload payload;
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  LoopStats loop;
  std::printf("mocapd: on %s\n", c.mocapd.ToString().c_str());
  std::fflush(stdout);
  const double start = MonotonicNow();
  while (!stop->requested() && MonotonicNow() - start < s.duration) {
    link.Wait(0.01);
    const double local = MonotonicNow();
    int source = net::kUnknownSource;
    for (size_t n; (n = link.Receive(local, buffer, &source)) > 0;) {
      const std::span<const uint8_t> datagram = std::span(buffer).first(n);
      if (gate.Admissible(datagram, source, &header, &payload)) tracker_clock.Add(header.timestamp, local);
      if (tracker_clock.valid() && node.Receive(datagram, source, tracker_clock.ToSender(local), &link)) loop.Tick(local);
    }
  }
  WriteProcessReport(s.report, {{"process", "mocapd"},
                                {"cpu_s", CpuSeconds()},
                                {"loop", LoopJson(loop.Figures())},
                                {"frames", node.frames()},
                                {"tracker_clock_offset_ms", 1e3 * tracker_clock.offset()},
                                {"receive", ReceiveJson(node.counters())},
                                {"link", LinkJson(link)}});
  return 0;
}

}  // namespace dexmpc
