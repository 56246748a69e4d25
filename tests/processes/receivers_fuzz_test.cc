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

// The default set's peers: the world 0, drivers 1 (arms 0, 1) and 2, the mocap 3, the hub 4, the
// control 5.
constexpr int kWorld = 0, kDriverA = 1, kMocap = 3, kHub = 4, kControl = 5;
int DriverOfArm(uint32_t arm) { return arm < 2 ? 1 : 2; }

// 64 valid datagrams of the payload `make(k)` gives, from sender `sender(k)`, sequence k.
template <typename Sender, typename Make>
std::vector<std::vector<uint8_t>> Valid(Sender sender, Make make) {
  std::vector<std::vector<uint8_t>> out;
  for (uint32_t k = 0; k < 64; ++k) {
    std::vector<uint8_t> buffer(net::kMaxDatagramSize);
    net::Header h;
    h.sender = static_cast<uint16_t>(sender(k));
    h.sequence = k;
    h.timestamp = 1.0;
    buffer.resize(net::Encode(h, make(k), buffer));
    out.push_back(buffer);
  }
  return out;
}

// Sends kDatagrams damaged copies of `valid` to `receive`, each from the address of the sender
// it names; then every one is counted.
template <typename Receive>
void Fuzz(uint32_t seed, std::vector<std::vector<uint8_t>> valid, Receive receive, const net::ReceiveCounters& c) {
  testing::BrokenDatagrams broken(seed, std::move(valid));
  for (int i = 0; i < kDatagrams; ++i) {
    const std::vector<uint8_t>& d = broken.Next();
    receive(d, d.size() >= net::kHeaderSize ? d[8] : net::kUnknownSource);
  }
  EXPECT_EQ(c.received, static_cast<uint64_t>(kDatagrams));
  EXPECT_EQ(c.received, c.accepted + c.malformed_total() + c.refused_total());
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
  Fuzz(1, Valid([](uint32_t k) { return DriverOfArm(k % 4); },
                [](uint32_t k) { return net::MotorCommand{static_cast<uint16_t>(k % 4), 0.0, {0.01, 0, 0}}; }),
       [&](const std::vector<uint8_t>& d, int source) { world_node.Receive(d, source, 1.0); }, world_node.counters());

  DeviceRobot robot({0, 1}, bus.port(kDriverA), kWorld, kDriverA);
  Fuzz(2, Valid([](uint32_t) { return kWorld; }, [](uint32_t k) {
         net::EncoderSamples s;
         s.count = 2;
         s.arms[0] = {0, {1, 2, 3}, 0.001 * k};
         s.arms[1] = {1, {4, 5, 6}, 0.001 * k};
         return s;
       }),
       [&](const std::vector<uint8_t>& d, int source) { robot.Receive(d, source, 1.0); }, robot.counters());

  DriverNode driver(&robot, {testing::PlatformPdSettings(0), testing::PlatformPdSettings(1)});
  Fuzz(3, Valid([](uint32_t) { return kControl; }, [](uint32_t k) {
         net::PolicySetpoints p;
         p.arm = static_cast<uint16_t>(k % 2);
         p.knots = 31;
         p.knot_dt = 0.01;
         return p;
       }),
       [&](const std::vector<uint8_t>& d, int source) {
         driver.Receive(d, source, 1.0, bus.port(kDriverA));
         driver.Tick(bus.port(kDriverA));
       },
       driver.counters());

  HubNode hub(planning, task.platform);
  Fuzz(4, Valid([](uint32_t k) { return k % 2 ? kMocap : DriverOfArm(k % 4); }, [](uint32_t k) -> net::Payload {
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
       [&](const std::vector<uint8_t>& d, int source) { hub.Receive(d, source, 1.0); }, hub.counters());

  ControlNode control(planning, task.platform);
  Fuzz(5, Valid([](uint32_t) { return kHub; }, [&](uint32_t k) { return StateOf(planning, k); }),
       [&](const std::vector<uint8_t>& d, int source) { control.Receive(d, source, 1.0); }, control.counters());

  RemoteWorldSettings rs;
  rs.world_path = task.world_path;
  rs.phantom = no_errors;
  rs.sender_id = kControl;
  RemoteWorld remote(rs, bus.port(kControl));
  Fuzz(6, Valid([](uint32_t) { return kWorld; }, [&](uint32_t k) { return net::WorldState{StateOf(world.model(), k)}; }),
       [&](const std::vector<uint8_t>& d, int source) { remote.Receive(d, source, 1.0); }, remote.counters());
  EXPECT_TRUE(remote.has_state());
}

}  // namespace
}  // namespace dexmpc
