// One datagram stamped in the future freezes nothing: the control node still goes stale when
// the hub falls silent, a driver's device link keeps its clock on the arms' samples (the driver
// keeps ticking), and the hub keeps taking an arm's samples. Each such datagram is refused and
// counted.
#include <gtest/gtest.h>

#include "dexmpc/distributed/control_node.h"
#include "dexmpc/distributed/device_robot.h"
#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/net/memory_bus.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/task/task.h"
#include "../common/state_messages.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
const net::PeerMap kPeers(net::DefaultDriverArms(4));
constexpr double kFuture = 1e300;

std::vector<uint8_t> Datagram(int sender, uint32_t sequence, double stamp, const net::Payload& payload) {
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  net::Header h;
  h.sender = static_cast<uint16_t>(sender);
  h.session = 1;
  h.sequence = sequence;
  h.timestamp = stamp;
  buffer.resize(net::Encode(h, payload, buffer));
  return buffer;
}

net::EncoderSamples Samples(double time) {
  net::EncoderSamples s;
  s.count = 2;
  s.arms[0] = {0, {0, 0, 0}, time};
  s.arms[1] = {1, {0, 0, 0}, time};
  return s;
}

TEST(FutureStamp, TheControlStillGoesStaleWhenTheHubFallsSilent) {
  const Task task = LoadTask(kLift);
  ControlNode control(task.model.get(), task.platform);
  const int hub = kPeers.hub();
  control.Receive(Datagram(hub, 0, 1.0, testing::StateMessage(task.model.get(), 1.0)), hub, 1.0);
  ASSERT_TRUE(control.fresh(1.001));
  // stamped and dated far ahead, and a little beyond the bound
  control.Receive(Datagram(hub, 1, kFuture, testing::StateMessage(task.model.get(), kFuture)), hub, 1.002);
  control.Receive(Datagram(hub, 2, 1.003, testing::StateMessage(task.model.get(), 1.5)), hub, 1.003);
  EXPECT_FALSE(control.fresh(1.1));  // the hub silent since 1.0: stale after 20 ms
  EXPECT_EQ(control.counters().future, 2u);
  EXPECT_EQ(control.status().states, 1u);
}

TEST(FutureStamp, ADriversDeviceClockFollowsTheArmsSamples) {
  net::MemoryBus bus(kPeers.size());
  const int world = kPeers.world(), driver = kPeers.driver(0);
  DeviceRobot robot({0, 1}, bus.port(driver), world, static_cast<uint16_t>(driver));
  robot.Receive(Datagram(world, 0, 0.001, Samples(0.001)), world, 0.001);
  robot.Receive(Datagram(world, 1, kFuture, Samples(kFuture)), world, 0.0015);
  robot.Receive(Datagram(world, 2, 0.002, Samples(0.002)), world, 0.002);
  EXPECT_EQ(robot.time(), 0.002);  // the new sample's: the driver ticks on it
  EXPECT_EQ(robot.counters().future, 1u);
}

TEST(FutureStamp, TheHubKeepsTakingAnArmsSamples) {
  const Task task = LoadTask(kLift);
  HubNode hub(task.model.get(), task.platform);
  const int driver = kPeers.driver(0);
  hub.Receive(Datagram(driver, 0, 0.001, Samples(0.001)), driver, 0.001);
  hub.Receive(Datagram(driver, 1, 0.0012, Samples(kFuture)), driver, 0.0012);  // a sample dated ahead
  hub.Receive(Datagram(driver, 2, 0.002, Samples(0.002)), driver, 0.002);
  EXPECT_EQ(hub.status().rejected_inputs, 0u);
  EXPECT_EQ(hub.status().encoder_samples, 4u);
  EXPECT_EQ(hub.counters().future, 1u);
}

}  // namespace
}  // namespace dexmpc
