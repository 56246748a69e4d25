// The distributed system's nodes wired by an in-memory bus, in lockstep on the world's clock:
// the world node (the simulated devices and cameras), two drivers of two arms each, the mocap
// node, the hub; the test plays the control process. The peers are the default set's
// (net/peer_map.h), whose receivers check the sender of each datagram. Every network link can lose, delay, duplicate and reorder
// datagrams.
#include <cmath>

#include <gtest/gtest.h>

#include "dexmpc/distributed/arm_setpoints.h"
#include "dexmpc/distributed/device_robot.h"
#include "dexmpc/distributed/driver_node.h"
#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/distributed/mocap_node.h"
#include "dexmpc/net/memory_bus.h"
#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/robot/phantom_kinematics.h"
#include "dexmpc/task/task.h"
#include "dexmpc/world/world_node.h"
#include "../common/platform_arms.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
enum Peer { kWorld = 0, kDriverA = 1, kDriverB = 2, kMocap = 3, kHub = 4, kControl = 5, kPeers = 6 };

struct Nodes {
  explicit Nodes(const net::FaultSettings& faults)
      : task(LoadTask(kLift)), world(task.world_path), phantom(&world, NoErrors()),
        mocap(world.model(), world.data(), SimulatedMocapSettings{}), bus(kPeers),
        world_node(&world, &phantom, &mocap, WorldSettings()),
        robot_a({0, 1}, bus.port(kDriverA), kWorld, 1), robot_b({2, 3}, bus.port(kDriverB), kWorld, 2),
        driver_a(&robot_a, {testing::PlatformPdSettings(0), testing::PlatformPdSettings(1)}, DriverSettings({0, 1}, 1)),
        driver_b(&robot_b, {testing::PlatformPdSettings(2), testing::PlatformPdSettings(3)}, DriverSettings({2, 3}, 2)),
        hub(task.model.get(), task.platform, HubSettings()), control_filter(kControl, net::ReceiveRules{}),
        buffer(net::kMaxDatagramSize) {
    for (int i = 0; i < 4; ++i) home.push_back(world.ArmPositions(i));
    // the network's links (not the drivers' links to their arms, through the world)
    if (faults.any()) {
      for (auto [from, to] : {std::pair{kControl, kDriverA}, {kControl, kDriverB}, {kDriverA, kHub}, {kDriverB, kHub},
                              {kMocap, kHub}, {kHub, kControl}}) {
        bus.SetFaults(from, to, faults);
      }
    }
  }
  static SimulatedPhantomSettings NoErrors() {
    SimulatedPhantomSettings s;
    s.random_hidden_errors = false;
    return s;
  }
  static WorldNodeSettings WorldSettings() {
    WorldNodeSettings s;
    s.driver_peers = {kDriverA, kDriverB};
    s.mocap_peer = kMocap;
    return s;
  }
  static DriverNodeSettings DriverSettings(std::vector<int> arms, uint16_t id) {
    DriverNodeSettings s;
    s.arms = std::move(arms);
    s.hub_peer = kHub;
    s.sender_id = id;
    return s;
  }
  static HubNodeSettings HubSettings() {
    HubNodeSettings s;
    s.control_peer = kControl;
    return s;
  }

  // One millisecond: deliveries, the world's step, the drivers' ticks, the hub's.
  void Step() {
    bus.now = world.time();
    int source = net::kUnknownSource;
    for (size_t n; (n = bus.Pop(kWorld, buffer, &source)) > 0;) world_node.Receive(std::span(buffer).first(n), source, bus.now);
    world_node.Step(bus.port(kWorld));
    bus.now = world.time();
    for (auto [peer, robot, driver] : {std::tuple{kDriverA, &robot_a, &driver_a}, std::tuple{kDriverB, &robot_b, &driver_b}}) {
      for (size_t n; (n = bus.Pop(peer, buffer, &source)) > 0;) {
        net::MessageType type;
        net::PeekType(std::span(buffer).first(n), &type);
        if (type == net::MessageType::kEncoderSamples) {
          robot->Receive(std::span(buffer).first(n), source, bus.now);
        } else {
          driver->Receive(std::span(buffer).first(n), source, bus.now, bus.port(peer));
        }
      }
      driver->Tick(bus.port(peer));
    }
    for (size_t n; (n = bus.Pop(kMocap, buffer, &source)) > 0;) mocap_node.Receive(std::span(buffer).first(n), source, bus.now, bus.port(kMocap));
    for (size_t n; (n = bus.Pop(kHub, buffer, &source)) > 0;) hub.Receive(std::span(buffer).first(n), source, bus.now);
    hub.Tick(bus.now, bus.port(kHub));
    net::Header h;
    net::Payload p;
    for (size_t n; (n = bus.Pop(kControl, buffer, &source)) > 0;) {
      if (control_filter.Accept(std::span(buffer).first(n), source, bus.now, &h, &p)) state = std::get<net::EstimatedState>(p);
    }
  }

  // The control process's part: every arm held at where it started (the setpoints of one knot).
  void SendHold() {
    for (int arm = 0; arm < 4; ++arm) {
      net::PolicySetpoints s;
      s.arm = static_cast<uint16_t>(arm);
      s.knots = 1;
      s.start_time = world.time();
      s.knot_dt = 0.01;
      s.knot[0].position = home[arm];
      net::Header header;
      header.sender = kControl;
      header.sequence = control_sequence++;
      header.timestamp = world.time();
      const size_t n = net::Encode(header, s, buffer);
      bus.port(kControl)->Send(arm < 2 ? kDriverA : kDriverB, std::span(buffer).first(n));
    }
  }

  double WorstArmError() const {
    double worst = 0;
    for (int i = 0; i < 4; ++i) {
      const JointArray q = world.ArmPositions(i);
      for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(q[j] - home[i][j]));
    }
    return worst;
  }

  Task task;
  SimulatedWorld world;
  SimulatedPhantom phantom;
  SimulatedMocap mocap;
  net::MemoryBus bus;
  WorldNode world_node;
  DeviceRobot robot_a, robot_b;
  DriverNode driver_a, driver_b;
  MocapNode mocap_node;
  HubNode hub;
  net::ReceiveFilter control_filter;
  net::EstimatedState state;
  std::vector<JointArray> home;
  std::vector<uint8_t> buffer;
  uint32_t control_sequence = 0;
};

void ExpectHoldsAndEstimates(Nodes* p) {
  for (int k = 0; k < 1000; ++k) {
    if (k % 20 == 0) p->SendHold();
    p->Step();
  }
  EXPECT_LT(p->WorstArmError(), 0.01);
  EXPECT_FALSE(p->driver_a.damping(0) || p->driver_b.damping(1));
  // the hub's state: the arms as the encoders give them, fresh
  ASSERT_EQ(p->state.nq, p->task.model->nq);
  EXPECT_EQ(p->state.flags & 1u, 1u);
  // the arms' newest samples: two links of up to 5 ms of jitter (drivers -> hub -> control)
  EXPECT_NEAR(p->state.time, p->world.time(), 0.012);
  for (const ModelArm& arm : p->task.platform.arms()) {
    const JointArray q = p->world.ArmPositions(arm.index);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(p->state.qpos[arm.qpos_adr[j]], q[j], 0.01) << arm.name << " " << j;
  }
}

TEST(DistributedNodes, TheArmsHoldAndTheHubEstimatesOverAPerfectNetwork) {
  Nodes p({});
  ExpectHoldsAndEstimates(&p);
  EXPECT_EQ(p.driver_a.counters().dropped(), 0u);
  EXPECT_GT(p.hub.status().frames, 200u);
  EXPECT_EQ(p.hub.status().rejected_inputs, 0u);
}

TEST(DistributedNodes, TheyHoldWithLossJitterDuplicationAndReordering) {
  net::FaultSettings faults;
  faults.loss = 0.1;
  faults.jitter = 0.005;
  faults.duplication = 0.05;
  faults.reordering = 0.05;
  Nodes p(faults);
  ExpectHoldsAndEstimates(&p);
  const net::ReceiveCounters& c = p.hub.counters();
  EXPECT_GT(c.out_of_order + c.duplicate, 100u);  // dropped, counted, harmless
}

TEST(DistributedNodes, DriversDampTheArmsWithin50msOfTheLastSetpoints) {
  Nodes p({});
  for (int k = 0; k < 500; ++k) {
    if (k % 20 == 0) p.SendHold();
    p.Step();
  }
  const double last = p.world.time() - 0.019;  // the last setpoints were sent then
  bool damped = false;
  double damped_at = 0;
  for (int k = 0; k < 200 && !damped; ++k) {
    p.Step();
    damped = p.driver_a.damping(0) && p.driver_a.damping(1) && p.driver_b.damping(0) && p.driver_b.damping(1);
    damped_at = p.world.time();
  }
  ASSERT_TRUE(damped);
  EXPECT_LT(damped_at - last, 0.055);
  EXPECT_GT(damped_at - last, 0.045);
  for (int k = 0; k < 500; ++k) p.Step();
  for (int i = 0; i < 4; ++i) {
    for (double v : p.world.ArmVelocities(i)) EXPECT_LT(std::abs(v), 0.05) << i;  // at rest
  }
}

}  // namespace
}  // namespace dexmpc
