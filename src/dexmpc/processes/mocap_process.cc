#include "dexmpc/processes/mocap_process.h"

#include <cstdio>
#include <vector>

#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/processes/clock_sync.h"
#include "dexmpc/processes/loop_stats.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/process_report.h"
#include "dexmpc/processes/udp_link.h"

namespace dexmpc {

int RunMocapProcess(const MocapProcessSettings& s, StopSignal* stop) {
  const ProcessConfig& c = s.config;
  const PeerMap peers = c.peer_map();
  UdpLink link(c.mocapd, c.peers());  // the cameras' wire: no faults
  net::ReceiveFilter filter(c.max_age);
  net::MessageSender sender(static_cast<uint16_t>(peers.mocap()), NewSession());
  ClockSync tracker_clock;
  net::Header header;
  net::Payload payload;
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  LoopStats loop;
  uint64_t forwarded = 0;
  std::printf("mocapd: on %s\n", c.mocapd.ToString().c_str());
  std::fflush(stdout);
  const double start = MonotonicNow();
  while (!stop->requested() && MonotonicNow() - start < s.duration) {
    link.Wait(0.01);
    const double local = MonotonicNow();
    for (size_t n; (n = link.Receive(local, buffer)) > 0;) {
      const std::span<const uint8_t> datagram = std::span(buffer).first(n);
      if (net::Decode(datagram, &header, &payload) == net::DecodeStatus::kOk) tracker_clock.Add(header.timestamp, local);
      if (!tracker_clock.valid() || !filter.Accept(datagram, tracker_clock.ToSender(local), &header, &payload)) continue;
      if (!std::holds_alternative<net::MocapPoints>(payload)) continue;
      forwarded += sender.Send(&link, peers.hub(), tracker_clock.ToSender(local), payload);
      loop.Tick(local);
    }
  }
  WriteProcessReport(s.report, {{"process", "mocapd"},
                                {"cpu_s", CpuSeconds()},
                                {"loop", LoopJson(loop.Figures())},
                                {"frames", forwarded},
                                {"tracker_clock_offset_ms", 1e3 * tracker_clock.offset()},
                                {"receive", ReceiveJson(filter.counters())},
                                {"link", LinkJson(link)}});
  return 0;
}

}  // namespace dexmpc
