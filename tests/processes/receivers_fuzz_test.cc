// A million damaged datagrams at each receiver of the distributed system (the world, a driver's
// device link and its node, the hub, the control node, the control's world mirror), seeded:
// nothing crashes (under ASan and UBSan too) and every datagram is counted, accepted or dropped
// under one cause.
#include <gtest/gtest.h>

#include "../common/broken_datagrams.h"
#include "dexmpc/distributed/control_node.h"
#include "dexmpc/distributed/device_robot.h"
#include "dexmpc/distributed/driver_node.h"
#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/net/memory_bus.h"
#include "dexmpc/processes/remote_world.h"
#include "dexmpc/robot/phantom_kinematics.h"
#include "dexmpc/task/task.h"
#include "dexmpc/world/world_node.h"
#include "../common/platform_arms.h"

namespace dexmpc {
namespace {

constexpr int kDatagrams = 1000000;
const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

// 64 valid datagrams of the payload `make(k)` gives, from sender k % 4, sequence k.
template <typename Make>
std::vector<std::vector<uint8_t>> Valid(Make make) {
  std::vector<std::vector<uint8_t>> out;
  for (uint32_t k = 0; k < 64; ++k) {
    std::vector<uint8_t> buffer(net::kMaxDatagramSize);
    net::Header h;
    h.sender = static_cast<uint16_t>(k % 4);
    h.sequence = k;
    h.timestamp = 0.0;
    buffer.resize(net::Encode(h, make(k), buffer));
    out.push_back(buffer);
  }
  return out;
}

// Sends kDatagrams damaged copies of `valid` to `receive`; then every one is counted.
template <typename Receive>
void Fuzz(uint32_t seed, std::vector<std::vector<uint8_t>> valid, Receive receive, const net::ReceiveCounters& c) {
  testing::BrokenDatagrams broken(seed, std::move(valid));
  for (int i = 0; i < kDatagrams; ++i) receive(broken.Next());
  EXPECT_EQ(c.received, static_cast<uint64_t>(kDatagrams));
  EXPECT_EQ(c.received, c.accepted + c.malformed_total() + c.duplicate + c.out_of_order + c.stale + c.unknown_sender);
  EXPECT_GT(c.malformed_total(), kDatagrams / 2u);
  EXPECT_GT(c.accepted, 0u);
}

net::EstimatedState StateOf(const mjModel* m, uint32_t k) {
  net::EstimatedState s;
  s.time = 0.001 * k;
  s.flags = 1;
  s.nq = m->nq;
  s.nv = m->nv;
  s.nmocap = m->nmocap;
  for (int b = 0; b < m->nmocap; ++b) s.mocap[b] = {0, 0, 0, 1, 0, 0, 0};
  for (int i = 0; i < m->nq; ++i) s.qpos[i] = 0.01 * i;
  return s;
}

TEST(ReceiversFuzz, AMillionBrokenDatagramsAtEachReceiverAreAllCounted) {
  const Task task = LoadTask(kLift);
  const mjModel* planning = task.model.get();
  net::MemoryBus bus(8);

  SimulatedPhantomSettings no_errors;
  no_errors.random_hidden_errors = false;
  SimulatedWorld world(task.world_path);
  SimulatedPhantom phantom(&world, no_errors);
  SimulatedMocap mocap(world.model(), world.data(), SimulatedMocapSettings{});
  WorldNode world_node(&world, &phantom, &mocap, WorldNodeSettings{});
  Fuzz(1, Valid([](uint32_t k) { return net::MotorCommand{static_cast<uint16_t>(k % 4), 0.0, {0.01, 0, 0}}; }),
       [&](const std::vector<uint8_t>& d) { world_node.Receive(d, 0.0); }, world_node.counters());

  DeviceRobot robot({0, 1}, bus.port(1), 0, 1);
  Fuzz(2, Valid([](uint32_t k) {
         net::EncoderSamples s;
         s.count = 2;
         s.arms[0] = {0, {1, 2, 3}, 0.001 * k};
         s.arms[1] = {1, {4, 5, 6}, 0.001 * k};
         return s;
       }),
       [&](const std::vector<uint8_t>& d) { robot.Receive(d, 0.0); }, robot.counters());

  DriverNode driver(&robot, {testing::PlatformPdSettings(0), testing::PlatformPdSettings(1)});
  Fuzz(3, Valid([](uint32_t k) {
         net::PolicySetpoints p;
         p.arm = static_cast<uint16_t>(k % 2);
         p.knots = 31;
         p.knot_dt = 0.01;
         return p;
       }),
       [&](const std::vector<uint8_t>& d) {
         driver.Receive(d, 0.0);
         driver.Tick(bus.port(1));
       },
       driver.counters());

  HubNode hub(planning, task.platform);
  Fuzz(4, Valid([](uint32_t k) -> net::Payload {
         if (k % 2) {
           net::MocapPoints f;
           f.capture_time = 0.001 * k;
           f.count = 3;
           f.points[1] = {0.1, 0, 0};
           return f;
         }
         net::EncoderSamples s;
         s.count = 1;
         s.arms[0] = {static_cast<uint16_t>(k % 4), {1, 2, 3}, 0.001 * k};
         return s;
       }),
       [&](const std::vector<uint8_t>& d) { hub.Receive(d, 0.0); }, hub.counters());

  ControlNode control(planning, task.platform);
  Fuzz(5, Valid([&](uint32_t k) { return StateOf(planning, k); }),
       [&](const std::vector<uint8_t>& d) { control.Receive(d, 0.0); }, control.counters());

  RemoteWorldSettings rs;
  rs.world_path = task.world_path;
  rs.phantom = no_errors;
  RemoteWorld remote(rs, bus.port(5));
  Fuzz(6, Valid([&](uint32_t k) { return net::WorldState{StateOf(world.model(), k)}; }),
       [&](const std::vector<uint8_t>& d) { remote.Receive(d, 0.0); }, remote.counters());
  EXPECT_TRUE(remote.has_state());
}

}  // namespace
}  // namespace dexmpc
