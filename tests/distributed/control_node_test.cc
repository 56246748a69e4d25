// The control node: a fresh state is the planner's (less its time origin); each new plan's
// setpoints go once per arm to its driver, again after resend_period when no new plan came, and
// never while the state is stale, which it counts.
#include <gtest/gtest.h>

#include "dexmpc/distributed/control_node.h"
#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/net/memory_bus.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
enum Peer { kDriverA = 1, kDriverB = 2, kHub = 4, kControl = 5 };

struct Fixture {
  Fixture() : task(LoadTask(kLift)), bus(6), hub_sender(kHub, 1), buffer(net::kMaxDatagramSize) {
    const mjModel* m = task.model.get();
    IlqgPlanner planner(task, ReadIlqgSettings(m, task.path), 1);
    PlannerState state;
    state.Allocate(m);
    task.InitialState(state.state.data());
    state.time = 10.0;
    planner.SetState(state);
    planner.Iterate();
    planner.AllocatePolicy(&policy);
    planner.GetPolicy(&policy);
  }
  // The hub's state of time t, delivered at once.
  void SendState(ControlNode* node, double t) {
    net::EstimatedState s;
    s.time = t;
    s.flags = 1;
    s.nq = task.model->nq;
    s.nv = task.model->nv;
    s.nmocap = task.model->nmocap;
    for (int b = 0; b < s.nmocap; ++b) s.mocap[b] = {0, 0, 0, 1, 0, 0, 0};
    hub_sender.Send(bus.port(kHub), kControl, t, s);
    for (size_t n; (n = bus.Pop(kControl, buffer)) > 0;) node->Receive(std::span(buffer).first(n), kHub, t);
  }
  // The setpoint datagrams waiting at a driver: their arms' start times.
  std::vector<std::pair<int, double>> AtDriver(int peer) {
    std::vector<std::pair<int, double>> out;
    for (size_t n; (n = bus.Pop(peer, buffer)) > 0;) {
      net::Header h;
      net::Payload p;
      EXPECT_EQ(net::Decode(std::span(buffer).first(n), &h, &p), net::DecodeStatus::kOk);
      const auto& s = std::get<net::PolicySetpoints>(p);
      out.emplace_back(s.arm, s.start_time);
    }
    return out;
  }
  Task task;
  net::MemoryBus bus;
  net::MessageSender hub_sender;
  std::vector<uint8_t> buffer;
  Policy policy;
};

TEST(ControlNode, SendsNewPlansResendsTheNewestAndStopsWhenStale) {
  Fixture f;
  ControlNodeSettings s;
  s.driver_peers = {kDriverA, kDriverA, kDriverB, kDriverB};
  ControlNode node(f.task.model.get(), f.task.platform, s);
  node.set_time_origin(10.0);  // the planner counts from 10 s of the platform's clock
  EXPECT_FALSE(node.fresh(10.0));
  f.SendState(&node, 10.0);
  ASSERT_TRUE(node.fresh(10.001));
  PlannerState seen;
  seen.Allocate(f.task.model.get());
  ASSERT_TRUE(node.Observe(&seen));
  EXPECT_DOUBLE_EQ(seen.time, 0.0);

  // the plan's times are the planner's (from 10 s): the drivers get the platform's
  node.Publish(f.policy, 10.001, f.bus.port(kControl));
  EXPECT_EQ(f.AtDriver(kDriverA), (std::vector<std::pair<int, double>>{{0, f.policy.start_time() + 10},
                                                                        {1, f.policy.start_time() + 10}}));
  EXPECT_EQ(f.AtDriver(kDriverB).size(), 2u);
  // the same plan: nothing within the resend period, then all arms again
  node.Publish(f.policy, 10.005, f.bus.port(kControl));
  EXPECT_TRUE(f.AtDriver(kDriverA).empty());
  f.SendState(&node, 10.010);
  node.Publish(f.policy, 10.012, f.bus.port(kControl));
  EXPECT_EQ(f.AtDriver(kDriverA).size(), 2u);
  EXPECT_EQ(f.AtDriver(kDriverB).size(), 2u);
  EXPECT_EQ(node.status().plans, 1u);
  EXPECT_EQ(node.status().resends, 1u);

  // 25 ms without a state: stale, nothing sent, counted once; a new state makes it fresh
  node.Publish(f.policy, 10.035, f.bus.port(kControl));
  EXPECT_TRUE(f.AtDriver(kDriverA).empty());
  EXPECT_FALSE(node.fresh(10.036));
  EXPECT_EQ(node.status().stale_periods, 1u);
  f.SendState(&node, 10.040);
  EXPECT_TRUE(node.fresh(10.041));
  node.Publish(f.policy, 10.041, f.bus.port(kControl));
  EXPECT_EQ(f.AtDriver(kDriverA).size(), 2u);
}

TEST(ControlNode, AStateOfAnotherModelIsCountedAndIgnored) {
  Fixture f;
  ControlNode node(f.task.model.get(), f.task.platform);
  net::EstimatedState s;
  s.flags = 1;
  s.nq = 3;
  f.hub_sender.Send(f.bus.port(kHub), kControl, 0.0, s);
  for (size_t n; (n = f.bus.Pop(kControl, f.buffer)) > 0;) node.Receive(std::span(f.buffer).first(n), kHub, 0.0);
  EXPECT_EQ(node.status().mismatched_states, 1u);
  EXPECT_FALSE(node.has_state());
  ControlNodeSettings two_peers;
  two_peers.driver_peers = {1, 2};  // four arms
  EXPECT_THROW(ControlNode(f.task.model.get(), f.task.platform, two_peers), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
