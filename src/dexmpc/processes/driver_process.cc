#include "dexmpc/processes/driver_process.h"

#include <cstdio>
#include <stdexcept>

#include "dexmpc/distributed/device_robot.h"
#include "dexmpc/distributed/driver_node.h"
#include "dexmpc/experiments/experiment_figures.h"
#include "dexmpc/processes/clock_sync.h"
#include "dexmpc/processes/loop_stats.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/process_report.h"

namespace dexmpc {

int RunDriverProcess(const DriverProcessSettings& s, StopSignal* stop) {
  const ProcessConfig& c = s.config;
  const net::PeerMap peers = c.peer_map();
  const net::ReceiveRules rules = c.receive_rules();
  if (s.driver < 0 || s.driver >= c.num_drivers()) throw std::invalid_argument("robotd: no driver " + std::to_string(s.driver));
  const std::vector<int>& arms = c.robotd_arms[s.driver];
  const uint16_t id = static_cast<uint16_t>(peers.driver(s.driver)), session = NewSession();
  // the arms' wire (the world's datagrams) is not the network: no faults on it
  UdpLink link(c.robotd[s.driver], c.peers(), c.faults, {peers.world()});
  DeviceRobot robot(arms, &link, peers.world(), id, session, 0.001, rules);
  DriverNodeSettings ns;
  ns.arms = arms;
  ns.servo = s.servo;
  ns.servo.setpoint_timeout = c.setpoint_timeout;
  ns.servo.limits = c.limits;
  ns.hub_peer = peers.hub();
  ns.sender_id = id;
  ns.session = session;
  ns.rules = rules;
  DriverNode node(&robot, s.pd, ns);
  const net::ReceiveFilter gate(id, rules);  // which of the world's datagrams may set the arms' clock
  ClockSync device_clock;  // the arms' (the platform's) clock
  net::Header header;
  net::Payload payload;
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  LoopStats loop;
  // when the arms began damping (the host's monotonic clock), the first kMaxOnsets times
  constexpr size_t kMaxOnsets = 64;
  std::vector<double> onsets;
  onsets.reserve(kMaxOnsets);
  uint64_t damping_onsets = 0;
  bool was_damping = true;
  std::printf("robotd %d: arms", s.driver);
  for (int a : arms) std::printf(" %d", a);
  std::printf(" on %s\n", c.robotd[s.driver].ToString().c_str());
  std::fflush(stdout);
  const double start = MonotonicNow();
  while (!stop->requested() && MonotonicNow() - start < s.duration) {
    link.Wait(0.002);
    // every sample is one servo tick, as the device's callback would be, in the order they came
    int source = net::kUnknownSource;
    for (size_t n; (n = link.Receive(MonotonicNow(), buffer, &source)) > 0;) {
      const double local = MonotonicNow();
      const std::span<const uint8_t> datagram = std::span(buffer).first(n);
      net::MessageType type;
      if (net::PeekType(datagram, &type) && type == net::MessageType::kEncoderSamples) {
        if (gate.Admissible(datagram, source, &header, &payload)) device_clock.Add(header.timestamp, local);
        const double before = robot.time();
        if (device_clock.valid()) robot.Receive(datagram, source, device_clock.ToSender(local));
        if (robot.time() <= before) continue;  // no new sample: nothing to command
        node.Tick(&link);
        loop.Tick(local);
        bool damping = false;
        for (size_t i = 0; i < arms.size(); ++i) damping |= node.damping(static_cast<int>(i));
        if (damping && !was_damping) {
          ++damping_onsets;
          if (onsets.size() < kMaxOnsets) onsets.push_back(local);
          std::printf("robotd %d: no fresh setpoints for %.0f ms: damping the arms\n", s.driver, 1e3 * c.setpoint_timeout);
          std::fflush(stdout);
        }
        was_damping = damping;
      } else if (device_clock.valid()) {
        const uint64_t refused = node.status().sessions_refused;
        node.Receive(datagram, source, device_clock.ToSender(local), &link);
        if (node.status().sessions_refused > refused && refused % 1000 == 0) {
          std::printf("robotd %d: setpoints of another control session refused: the arms are its owner's\n", s.driver);
          std::fflush(stdout);
        }
      }
    }
  }
  const DriverNodeStatus& st = node.status();
  std::vector<ArmServoReport> reports;
  for (size_t i = 0; i < arms.size(); ++i) reports.push_back(node.servo(static_cast<int>(i)).report());
  WriteProcessReport(s.report, {{"process", "robotd"},
                                {"cpu_s", CpuSeconds()},
                                {"driver", s.driver},
                                {"arms", arms},
                                {"loop", LoopJson(loop.Figures())},
                                {"ticks", st.ticks},
                                {"damped_arm_ticks", st.damped_ticks},
                                {"setpoints", st.setpoints},
                                {"foreign_setpoints", st.foreign_setpoints},
                                {"sessions_refused", st.sessions_refused},
                                {"damping_onsets", damping_onsets},
                                // the host's monotonic clock (s): when the arms began damping
                                {"damping_onsets_s", onsets},
                                // per arm: its damping onsets and what the limits changed
                                {"arm_servos", ArmServoJson(reports)},
                                {"device_clock_offset_ms", 1e3 * device_clock.offset()},
                                {"receive", ReceiveJson(Sum(node.counters(), robot.counters()))},
                                {"link", LinkJson(link)}});
  return 0;
}

}  // namespace dexmpc
