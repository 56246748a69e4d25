// The agent's threads: the planner thread publishes while a controller thread reads, with no
// torn plan and no data race (this test also runs under ThreadSanitizer).
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/agent/agent.h"

namespace dexmpc {
namespace {

// A planner whose every plan is filled with one value: its update count. A reader that sees two
// values in one plan has seen a torn write.
class StampPlanner : public Planner {
 public:
  StampPlanner() : model_(mj_loadXML(Path().c_str(), nullptr, nullptr, 0)) {}
  ~StampPlanner() override { mj_deleteModel(model_); }
  void SetState(const PlannerState& state) override { time_ = state.time; }
  void SetObjectParameters(const ObjectParameters& object) override { object_ = object; }
  IterationReport Iterate() override {
    ++count_;
    iterated_mass_ = object_.mass;
    return {};
  }
  // The object's mass the last iteration planned with.
  double iterated_mass() const { return iterated_mass_; }
  void AllocatePolicy(Policy* policy) const override { policy->Allocate(model_, 20); }
  void GetPolicy(Policy* policy) const override {
    states_.assign(policy->states().size(), static_cast<double>(count_));
    controls_.assign(policy->controls().size(), static_cast<double>(count_));
    gains_.assign(policy->gains().size(), static_cast<double>(count_));
    policy->Set(time_, 0.01, states_.data(), controls_.data(), gains_.data(), count_, count_);
  }
  void Reset() override {}

 private:
  static std::string Path() { return std::string(DEXMPC_SOURCE_DIR) + "/models/cartpole/task.xml"; }
  mjModel* model_;
  double time_ = 0;
  uint64_t count_ = 0;
  ObjectParameters object_;
  double iterated_mass_ = NAN;
  mutable std::vector<double> states_, controls_, gains_;
};

// A state of StampPlanner's model (the cart-pole's four numbers) at time 0.
PlannerState CartpoleState() {
  PlannerState state;
  state.state.assign(4, 0.0);
  return state;
}

TEST(AgentThread, RealTimePlansArriveWholeAndInOrder) {
  StampPlanner planner;
  AgentSettings settings;
  settings.mode = AgentMode::kRealTime;
  Agent agent(&planner, settings);
  PlannerState state = CartpoleState();
  agent.SetState(state);
  agent.Start();
  std::atomic<bool> stop{false};
  std::thread estimator([&] {
    PlannerState s = state;
    for (int i = 0; !stop.load(); ++i) {
      s.time = i * 1e-3;
      agent.SetState(s);
    }
  });
  uint64_t last = 0;
  int seen = 0;
  // read until 200 new plans were seen, or 20 s passed (a busy machine may starve the planner)
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (seen < 200 && std::chrono::steady_clock::now() < deadline) {
    const Policy* p = agent.policy();
    if (!p) continue;
    const double stamp = p->states().front();
    for (double v : p->states()) ASSERT_EQ(v, stamp);
    for (double v : p->controls()) ASSERT_EQ(v, stamp);
    for (double v : p->gains()) ASSERT_EQ(v, stamp);
    ASSERT_EQ(p->update(), static_cast<uint64_t>(stamp));
    ASSERT_GE(p->update(), last);
    if (p->update() > last) ++seen;
    last = p->update();
    std::this_thread::yield();
  }
  stop = true;
  estimator.join();
  agent.Stop();
  EXPECT_GT(seen, 10);
  std::vector<AgentUpdate> updates;
  agent.TakeUpdates(&updates);
  EXPECT_FALSE(updates.empty());
}

TEST(AgentThread, LockstepPlanBecomesUsableAfterTheLatency) {
  StampPlanner planner;
  AgentSettings settings;
  settings.latency = 0.02;
  Agent agent(&planner, settings);
  PlannerState state = CartpoleState();
  EXPECT_FALSE(agent.Tick(0.0));  // no state yet: nothing to plan from
  agent.SetState(state);
  for (int step = 0; step <= 10; ++step) {
    const double t = step * 0.005;
    state.time = t;
    agent.SetState(state);
    const bool published = agent.Tick(t);
    // plans start at 0, 0.02, 0.04 and are published 20 ms later
    EXPECT_EQ(published, step == 4 || step == 8) << "t = " << t;
    const Policy* p = agent.policy();
    if (step < 4) {
      EXPECT_EQ(p, nullptr);
    } else {
      ASSERT_NE(p, nullptr);
      EXPECT_DOUBLE_EQ(p->start_time(), step < 8 ? 0.0 : 0.02);
    }
  }
}

// A plan is made with the object's parameters newest when it starts: one set while a plan is
// under way reaches the next plan, not that one.
TEST(AgentThread, LockstepPlansWithTheNewestObjectParameters) {
  StampPlanner planner;
  AgentSettings settings;
  settings.latency = 0.02;
  Agent agent(&planner, settings);
  PlannerState state = CartpoleState();
  agent.SetState(state);
  agent.SetObjectParameters({.mass = 0.3});
  agent.Tick(0.0);  // the first plan starts
  EXPECT_EQ(planner.iterated_mass(), 0.3);
  agent.SetObjectParameters({.mass = 0.25});
  agent.Tick(0.01);  // still under way: no new plan
  EXPECT_EQ(planner.iterated_mass(), 0.3);
  agent.Tick(0.02);  // published, and the next one starts with the newest
  EXPECT_EQ(planner.iterated_mass(), 0.25);
}

// With a minimum period a plan starts no sooner than that after the last one started, even
// when the last one was published long before.
TEST(AgentThread, LockstepPlansStartAMinimumPeriodApart) {
  StampPlanner planner;
  AgentSettings settings;
  settings.latency = 0.01;
  settings.min_period = 0.025;
  Agent agent(&planner, settings);
  PlannerState state = CartpoleState();
  for (int step = 0; step <= 12; ++step) {
    const double t = step * 0.005;
    state.time = t;
    agent.SetState(state);
    const bool published = agent.Tick(t);
    // plans start at 0, 0.025, 0.05 (not 0.01, 0.02, ...) and are published 10 ms later
    EXPECT_EQ(published, step == 2 || step == 7 || step == 12) << "t = " << t;
    if (published) {
      EXPECT_DOUBLE_EQ(agent.policy()->start_time(), (step - 2) * 0.005);
    }
  }
}

// In real time the period is the wall clock's: in 0.2 s at most 0.2 / 0.02 + 1 plans start,
// however fast the planner (this one takes no time).
TEST(AgentThread, RealTimePlansStartAMinimumPeriodApart) {
  StampPlanner planner;
  AgentSettings settings;
  settings.mode = AgentMode::kRealTime;
  settings.min_period = 0.02;
  Agent agent(&planner, settings);
  PlannerState state = CartpoleState();
  agent.SetState(state);
  const auto start = std::chrono::steady_clock::now();
  agent.Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  agent.Stop();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<AgentUpdate> updates;
  agent.TakeUpdates(&updates);
  EXPECT_GE(updates.size(), 1u);
  EXPECT_LE(updates.size(), static_cast<size_t>(seconds / 0.02) + 1);
}

TEST(AgentThread, RefusesANegativeOrNotFinitePeriod) {
  StampPlanner planner;
  for (double bad : {-0.01, double{NAN}, double{INFINITY}}) {
    AgentSettings settings;
    settings.min_period = bad;
    EXPECT_THROW(Agent(&planner, settings), std::invalid_argument) << bad;
    settings = AgentSettings{};
    settings.latency = bad;
    EXPECT_THROW(Agent(&planner, settings), std::invalid_argument) << bad;
  }
}

// A held agent starts no plan, in either mode; let go, it plans again.
TEST(AgentThread, AHeldAgentStartsNoPlan) {
  StampPlanner planner;
  AgentSettings settings;
  settings.latency = 0.01;
  Agent lockstep(&planner, settings);
  PlannerState state = CartpoleState();
  lockstep.SetState(state);
  lockstep.Hold(true);
  for (int step = 0; step < 10; ++step) EXPECT_FALSE(lockstep.Tick(step * 0.005));
  EXPECT_EQ(lockstep.policy(), nullptr);
  lockstep.Hold(false);
  for (int step = 10; step < 13; ++step) lockstep.Tick(step * 0.005);
  EXPECT_NE(lockstep.policy(), nullptr);

  settings.mode = AgentMode::kRealTime;
  Agent real_time(&planner, settings);
  real_time.SetState(state);
  real_time.Hold(true);
  real_time.Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(real_time.policy(), nullptr);
  real_time.Hold(false);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!real_time.policy() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_NE(real_time.policy(), nullptr);
  real_time.Stop();
}

}  // namespace
}  // namespace dexmpc
