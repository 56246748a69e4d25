// The arms are one control session's at a time: a driver refuses a second controller's setpoints
// and tells it so (SessionRefused, which its control node counts), until the owner's setpoints
// have been silent longer than the driver's setpoint timeout; then the second one's are taken.
#include <gtest/gtest.h>

#include "dexmpc/distributed/control_node.h"
#include "dexmpc/distributed/device_robot.h"
#include "dexmpc/distributed/driver_node.h"
#include "dexmpc/net/memory_bus.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/task/task.h"
#include "../common/platform_arms.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
const net::PeerMap kPeers(net::DefaultDriverArms(4));

net::PolicySetpoints Hold(double t) {
  net::PolicySetpoints s;
  s.arm = 0;
  s.knots = 1;
  s.start_time = t;
  s.knot_dt = 0.01;
  return s;
}

TEST(DriverSession, ASecondControllerIsRefusedAndToldUntilTheOwnerFallsSilent) {
  const Task task = LoadTask(kLift);
  net::MemoryBus bus(kPeers.size());
  const int driver = kPeers.driver(0), control = kPeers.control();
  DeviceRobot robot({0, 1}, bus.port(driver), kPeers.world(), static_cast<uint16_t>(driver));
  DriverNodeSettings ds;
  ds.servo.setpoint_timeout = 0.05;
  DriverNode node(&robot, {testing::PlatformPdSettings(0), testing::PlatformPdSettings(1)}, ds);
  ControlNodeSettings first_settings, second_settings;
  first_settings.session = 7;
  second_settings.session = 8;
  ControlNode first(task.model.get(), task.platform, first_settings), second(task.model.get(), task.platform, second_settings);
  net::MessageSender owner(static_cast<uint16_t>(control), 7), intruder(static_cast<uint16_t>(control), 8);
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  // both controllers stand at the control's address: each hears the driver's answers there
  const auto deliver = [&](double t) {
    int source = net::kUnknownSource;
    for (size_t n; (n = bus.Pop(driver, buffer, &source)) > 0;) node.Receive(std::span(buffer).first(n), source, t, bus.port(driver));
    for (size_t n; (n = bus.Pop(control, buffer, &source)) > 0;) {
      first.Receive(std::span(buffer).first(n), source, t);
      second.Receive(std::span(buffer).first(n), source, t);
    }
  };
  uint64_t owner_sent = 0;
  for (int k = 0; k < 10; ++k) {  // both send every 10 ms for 100 ms
    const double t = 1.0 + 0.01 * k;
    owner_sent += owner.Send(bus.port(control), driver, t, Hold(t));
    intruder.Send(bus.port(control), driver, t, Hold(t));
    deliver(t);
  }
  EXPECT_EQ(node.status().setpoints, owner_sent);
  EXPECT_EQ(node.counters().in_use, 10u);
  EXPECT_EQ(node.status().sessions_refused, 10u);
  EXPECT_EQ(second.status().refusals, 10u);
  EXPECT_EQ(first.status().refusals, 0u);  // the answers name the refused session
  net::SessionRefused refused;
  int from = -1;
  ASSERT_TRUE(second.refusal(&refused, &from));
  EXPECT_EQ(from, driver);
  EXPECT_EQ(refused.owner_session, 7u);
  EXPECT_EQ(refused.refused_session, 8u);
  EXPECT_NEAR(refused.owner_silent, 0.0, 1e-12);  // the owner's setpoints of the same instant came first
  // the owner falls silent at 1.09: the intruder is still refused 45 ms later, taken after 50 ms
  intruder.Send(bus.port(control), driver, 1.135, Hold(1.135));
  deliver(1.135);
  EXPECT_EQ(node.counters().in_use, 11u);
  const uint64_t before = node.status().setpoints;
  intruder.Send(bus.port(control), driver, 1.141, Hold(1.141));
  deliver(1.141);
  EXPECT_EQ(node.status().setpoints, before + 1);
  EXPECT_EQ(node.counters().restarts, 1u);
  // and now the first one is the one refused
  owner.Send(bus.port(control), driver, 1.15, Hold(1.15));
  deliver(1.15);
  EXPECT_EQ(first.status().refusals, 1u);
}

}  // namespace
}  // namespace dexmpc
