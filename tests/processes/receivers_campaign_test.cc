// A campaign against each receiver of an authenticated set (the world, a driver, the mocap, the
// hub, the control and its world mirror), seeded and in memory: between the genuine datagrams of
// every millisecond come forged ones (random bytes; damaged copies; any type from any sender id
// and address, unkeyed or under another key; the set's own key from a peer of the wrong role, from
// the wrong address, from another session, dated ahead or stale; replays). Nothing crashes, every
// datagram is counted under one cause, and each receiver ends exactly where the genuine datagrams
// alone put a twin of it: what it sent, bit for bit (the world's arms, the driver's motor
// commands, the hub's states, ...), so no forged datagram moved an arm. Run under ASan and UBSan
// too, with the other unit tests.
#include <functional>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/distributed/control_node.h"
#include "dexmpc/distributed/device_robot.h"
#include "dexmpc/distributed/driver_node.h"
#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/distributed/mocap_node.h"
#include "dexmpc/net/memory_bus.h"
#include "dexmpc/processes/remote_world.h"
#include "dexmpc/task/task.h"
#include "dexmpc/world/world_node.h"
#include "../common/platform_arms.h"
#include "../common/state_messages.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
const net::PeerMap kPeers(net::DefaultDriverArms(4));
constexpr int kWorld = 0, kDriverA = 1, kDriverB = 2, kMocap = 3, kHub = 4, kControl = 5;
constexpr int kMilliseconds = 1000;  // of genuine traffic per receiver
constexpr int kForgedPerMillisecond = 170;  // a million forged datagrams in all

net::MacKey Key(uint8_t fill) {
  net::MacKey k;
  k.bytes.fill(fill);
  return k;
}
const net::MacKey kKey = Key(0x5A), kOtherKey = Key(0xA5);

net::ReceiveRules Rules() {
  net::ReceiveRules r;
  r.key = kKey;
  return r;
}

SimulatedPhantomSettings NoErrors() {
  SimulatedPhantomSettings s;
  s.random_hidden_errors = false;
  return s;
}

// A genuine datagram: a payload from its sender's own address, in its session, with the key.
struct Genuine {
  int sender;
  net::Payload payload;
};

// One receiver and what it sent: its own bus (the node's outgoing side) and a record of every
// datagram it sent (its header but the sequence number, and its payload) but a refusal's answer,
// which only the attacked one has cause to send (and which moves its sequence numbers).
struct Receiver {
  net::MemoryBus bus{kPeers.size()};
  std::function<void(std::span<const uint8_t>, int source, double now)> receive;
  std::function<void(double now)> tick;
  std::function<const net::ReceiveCounters&()> counters;
  std::vector<uint8_t> sent;

  void Collect() {
    std::vector<uint8_t> buffer(net::kMaxDatagramSize);
    for (int to = 0; to < kPeers.size(); ++to) {
      for (size_t n; (n = bus.Pop(to, buffer)) > 0;) {
        net::Header h;
        net::Payload p;
        ASSERT_EQ(net::Decode(std::span(buffer).first(n), &h, &p, &kKey), net::DecodeStatus::kOk);
        if (std::holds_alternative<net::SessionRefused>(p)) continue;
        h.sequence = 0;
        std::vector<uint8_t> plain(net::kMaxDatagramSize);
        plain.resize(net::Encode(h, p, plain));
        sent.push_back(static_cast<uint8_t>(to));
        sent.insert(sent.end(), plain.begin(), plain.end());
      }
    }
  }
};

// Forged datagrams around the genuine ones, seeded.
class Forger {
 public:
  explicit Forger(uint32_t seed) : rng_(seed), buffer_(net::kMaxDatagramSize) {}

  // A forged datagram at time now and its source, after the genuine `recent` (their bytes).
  std::vector<uint8_t> Next(double now, const std::vector<std::vector<uint8_t>>& recent, int* source) {
    *source = Pick(-1, kPeers.size() - 1);
    const std::vector<uint8_t>& base = recent[Pick(0, static_cast<int>(recent.size()) - 1)];
    net::Header h;
    net::Payload p;
    const bool decodes = net::Decode(base, &h, &p, &kKey) == net::DecodeStatus::kOk;
    switch (Pick(0, 9)) {
      case 0: {  // random bytes
        std::vector<uint8_t> d(Pick(0, 300));
        for (uint8_t& b : d) b = static_cast<uint8_t>(Pick(0, 255));
        return d;
      }
      case 1: {  // a genuine one damaged
        std::vector<uint8_t> d = base;
        d[Pick(0, static_cast<int>(d.size()) - 1)] ^= static_cast<uint8_t>(1 << Pick(0, 7));
        *source = h.sender;
        return d;
      }
      case 2: return Seal(RandomHeader(now), AnyPayload(now), nullptr);                // unkeyed, any sender
      case 3: return Seal(RandomHeader(now), AnyPayload(now), &kOtherKey);             // another key
      case 4: {  // the set's key, from a peer of the set at its own address, of any type
        net::Header f = RandomHeader(now);
        f.sender = static_cast<uint16_t>(Pick(0, kPeers.size() - 1));
        *source = f.sender;
        return Seal(f, AnyPayload(now), &kKey);
      }
      default: break;
    }
    if (!decodes) return base;
    *source = h.sender;
    switch (Pick(5, 9)) {
      case 5:  // the genuine sender's header, from another address
        *source = (h.sender + Pick(1, kPeers.size() - 1)) % kPeers.size();
        h.sequence += static_cast<uint32_t>(Pick(1, 1000));
        return Seal(h, AnyPayload(now), &kKey);
      case 6:  // another session of the genuine sender, at its address
        h.session = static_cast<uint16_t>(h.session + Pick(1, 1000));  // never 1 again
        h.sequence = static_cast<uint32_t>(Pick(0, 1 << 30));
        return Seal(h, AnyPayload(now), &kKey);
      case 7:  // dated ahead, a sequence far ahead
        h.sequence += static_cast<uint32_t>(Pick(1, 1 << 30));
        h.timestamp = Pick(0, 1) ? 1e300 : now + 0.021 + 0.001 * Pick(0, 1000);
        return Seal(h, p, &kKey);
      case 8:  // stale
        h.sequence += static_cast<uint32_t>(Pick(1, 1 << 30));
        h.timestamp = now - 0.101 - 0.001 * Pick(0, 1000);
        return Seal(h, p, &kKey);
      default: return base;  // a replay
    }
  }

 private:
  int Pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  net::Header RandomHeader(double now) {
    net::Header h;
    h.sender = static_cast<uint16_t>(Pick(0, 70));
    h.session = static_cast<uint16_t>(Pick(2, 65535));  // the genuine senders' is 1
    h.sequence = static_cast<uint32_t>(Pick(0, 1 << 30));
    h.timestamp = now;
    return h;
  }
  // A payload of any type, its numbers out of every range an arm could take.
  net::Payload AnyPayload(double now) {
    const uint16_t arm = static_cast<uint16_t>(Pick(0, 9));
    switch (Pick(0, 7)) {
      case 0: {
        net::EncoderSamples s;
        s.count = 1;
        s.arms[0] = {arm, {Pick(-100000, 100000), Pick(-100000, 100000), 7}, now, {50, 50, 50}};
        return s;
      }
      case 1: return net::MotorCommand{arm, now, {1000, -1000, 1000}};
      case 2: {
        net::PolicySetpoints s;
        s.arm = arm;
        s.knots = 2;
        s.start_time = now;
        s.knot_dt = 0.01;
        s.knot[0].position = s.knot[1].position = {1000, -1000, 1000};
        s.knot[0].control = {6000, 6000, 6000};
        return s;
      }
      case 3: {
        net::MocapPoints f;
        f.capture_time = now;
        f.count = 5;
        return f;
      }
      case 4: {
        net::EstimatedState s;
        s.time = now;
        s.flags = 1;
        s.nq = Pick(0, 40);
        return s;
      }
      case 5: return net::WorldState{};
      case 6: return net::WorldCommand{net::WorldCommandCode::kMoveBase, 99, {}};
      default: return net::SessionRefused{1, 2, 0.0};
    }
  }
  std::vector<uint8_t> Seal(const net::Header& h, const net::Payload& p, const net::MacKey* key) {
    const size_t n = net::Encode(h, p, buffer_, key);
    return std::vector<uint8_t>(buffer_.begin(), buffer_.begin() + n);
  }

  std::mt19937 rng_;
  std::vector<uint8_t> buffer_;
};

// Runs kMilliseconds of genuine traffic (`genuine(ms, now)`) at two twins made by `make`, the
// forged datagrams at the first only; then both sent the same, and every forged one was counted.
void Campaign(uint32_t seed, const std::function<void(Receiver*)>& make,
              const std::function<std::vector<Genuine>(int ms, double now)>& genuine) {
  Receiver attacked, clean;
  make(&attacked);
  make(&clean);
  Forger forger(seed);
  std::map<int, net::MessageSender> senders;
  std::vector<std::vector<uint8_t>> recent;
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  uint64_t genuine_count = 0, forged_count = 0;
  for (int ms = 0; ms < kMilliseconds; ++ms) {
    const double now = 1.0 + 0.001 * ms;
    for (const Genuine& g : genuine(ms, now)) {
      auto it = senders.try_emplace(g.sender, static_cast<uint16_t>(g.sender), 1, kKey).first;
      net::MemoryBus scratch(kPeers.size());
      it->second.Send(scratch.port(g.sender), 0, now, g.payload);
      const size_t n = scratch.Pop(0, buffer);
      const std::span<const uint8_t> d = std::span(buffer).first(n);
      attacked.receive(d, g.sender, now);
      clean.receive(d, g.sender, now);
      recent.emplace_back(d.begin(), d.end());
      if (recent.size() > 64) recent.erase(recent.begin());
      ++genuine_count;
    }
    if (recent.empty()) continue;
    for (int k = 0; k < kForgedPerMillisecond; ++k) {
      int source = net::kUnknownSource;
      const std::vector<uint8_t> d = forger.Next(now, recent, &source);
      attacked.receive(d, source, now);
      ++forged_count;
    }
    attacked.tick(now);
    clean.tick(now);
    attacked.Collect();
    clean.Collect();
  }
  const net::ReceiveCounters& a = attacked.counters();
  const net::ReceiveCounters& c = clean.counters();
  EXPECT_EQ(a.received, c.received + forged_count);
  EXPECT_EQ(a.received, a.accepted + a.malformed_total() + a.refused_total());
  // what else it took is what a peer may send it, from that peer's address with the set's key:
  // that peer speaking (a world command at the world, a refusal for another session at the
  // control), which the sent record shows to change nothing
  EXPECT_GE(a.accepted, c.accepted);
  EXPECT_GT(c.accepted, genuine_count / 2);
  for (uint64_t refused : {a.malformed[static_cast<int>(net::DecodeStatus::kBadMac)], a.wrong_address, a.wrong_role,
                           a.future, a.stale, a.duplicate + a.out_of_order}) {
    EXPECT_GT(refused, 100u);
  }
  EXPECT_FALSE(clean.sent.empty());
  EXPECT_TRUE(attacked.sent == clean.sent) << "the forged datagrams changed what the receiver sent";
}

TEST(ReceiversCampaign, TheWorldMovesTheArmsOnlyAsTheDriversCommand) {
  const Task task = LoadTask(kLift);
  std::vector<std::unique_ptr<SimulatedWorld>> worlds;
  std::vector<std::unique_ptr<SimulatedPhantom>> phantoms;
  std::vector<std::unique_ptr<SimulatedMocap>> cameras;
  std::vector<std::unique_ptr<WorldNode>> nodes;
  Campaign(
      1,
      [&](Receiver* r) {
        worlds.push_back(std::make_unique<SimulatedWorld>(task.world_path));
        phantoms.push_back(std::make_unique<SimulatedPhantom>(worlds.back().get(), NoErrors()));
        cameras.push_back(std::make_unique<SimulatedMocap>(worlds.back()->model(), worlds.back()->data(), SimulatedMocapSettings{}));
        WorldNodeSettings s;
        s.rules = Rules();
        nodes.push_back(std::make_unique<WorldNode>(worlds.back().get(), phantoms.back().get(), cameras.back().get(), s));
        WorldNode* node = nodes.back().get();
        r->receive = [node](std::span<const uint8_t> d, int source, double now) { node->Receive(d, source, now); };
        r->tick = [node, r](double) { node->Step(r->bus.port(kWorld)); };
        r->counters = [node]() -> const net::ReceiveCounters& { return node->counters(); };
      },
      [](int, double now) {
        std::vector<Genuine> g;
        for (uint16_t arm = 0; arm < 4; ++arm) g.push_back({arm < 2 ? kDriverA : kDriverB, net::MotorCommand{arm, now, {0.02, -0.01, 0.01}}});
        return g;
      });
}

// A driver: its device link takes the arms' samples from the world, its node the control's
// setpoints; what it sends is its motor commands and its samples to the hub.
TEST(ReceiversCampaign, ADriverCommandsItsArmsOnlyAsItsOwnerPlans) {
  std::vector<std::unique_ptr<DeviceRobot>> robots;
  std::vector<std::unique_ptr<DriverNode>> drivers;
  Campaign(
      2,
      [&](Receiver* r) {
        robots.push_back(std::make_unique<DeviceRobot>(std::vector<int>{0, 1}, r->bus.port(kDriverA), kWorld, kDriverA, 1,
                                                       0.001, Rules()));
        DriverNodeSettings s;
        s.rules = Rules();
        drivers.push_back(std::make_unique<DriverNode>(
            robots.back().get(), std::vector<PdSettings>{testing::PlatformPdSettings(0), testing::PlatformPdSettings(1)}, s));
        DeviceRobot* robot = robots.back().get();
        DriverNode* node = drivers.back().get();
        r->receive = [robot, node, r](std::span<const uint8_t> d, int source, double now) {
          net::MessageType type;
          if (net::PeekType(d, &type) && type == net::MessageType::kEncoderSamples) {
            const double before = robot->time();
            robot->Receive(d, source, now);
            if (robot->time() > before) node->Tick(r->bus.port(kDriverA));
          } else {
            node->Receive(d, source, now, r->bus.port(kDriverA));
          }
        };
        r->tick = [](double) {};
        r->counters = [robot, node, sum = net::ReceiveCounters{}]() mutable -> const net::ReceiveCounters& {
          sum = net::Sum(robot->counters(), node->counters());
          return sum;
        };
      },
      [](int ms, double now) {
        net::EncoderSamples samples;
        samples.count = 2;
        samples.arms[0] = {0, {100 + ms % 50, -200, 300}, now, {}};
        samples.arms[1] = {1, {-100, 200 - ms % 30, 300}, now, {}};
        std::vector<Genuine> g{{kWorld, samples}};
        if (ms % 10 == 0) {
          for (uint16_t arm = 0; arm < 2; ++arm) {
            net::PolicySetpoints s;
            s.arm = arm;
            s.knots = 2;
            s.plan = static_cast<uint32_t>(ms / 100);
            s.start_time = now;
            s.knot_dt = 0.01;
            s.knot[0].position = s.knot[1].position = {0.1, 0.2 + 0.001 * (ms / 100), 0.3};
            g.push_back({kControl, s});
          }
        }
        return g;
      });
}

// The hub: the drivers' samples and the mocap's frames; what it sends is its states.
TEST(ReceiversCampaign, TheHubEstimatesFromItsPeersDatagramsAlone) {
  const Task task = LoadTask(kLift);
  std::vector<std::unique_ptr<HubNode>> hubs;
  Campaign(
      3,
      [&](Receiver* r) {
        HubNodeSettings s;
        s.rules = Rules();
        hubs.push_back(std::make_unique<HubNode>(task.model.get(), task.platform, s));
        HubNode* hub = hubs.back().get();
        r->receive = [hub](std::span<const uint8_t> d, int source, double now) { hub->Receive(d, source, now); };
        r->tick = [hub, r](double now) { hub->Tick(now, r->bus.port(kHub)); };
        r->counters = [hub]() -> const net::ReceiveCounters& { return hub->counters(); };
      },
      [](int ms, double now) {
        std::vector<Genuine> g;
        for (int driver : {kDriverA, kDriverB}) {
          net::EncoderSamples samples;
          samples.count = 2;
          for (int i = 0; i < 2; ++i) {
            const uint16_t arm = static_cast<uint16_t>(2 * (driver - kDriverA) + i);
            samples.arms[i] = {arm, {10 * ms % 400, -300, 500}, now, {0.01, 0.02, 0.03}};
          }
          g.push_back({driver, samples});
        }
        if (ms % 4 == 0) {
          net::MocapPoints f;
          f.capture_time = now - 0.004;
          f.frame_number = static_cast<uint32_t>(ms / 4);
          f.count = 3;
          f.points[0] = {0.1, 0, 0.05};
          f.points[1] = {0, 0.1, 0.05};
          f.points[2] = {-0.1, 0, 0.05};
          g.push_back({kMocap, f});
        }
        return g;
      });
}

// The control: the hub's states; what it "sends" is the planner's state it observes.
TEST(ReceiversCampaign, TheControlPlansFromTheHubsStatesAlone) {
  const Task task = LoadTask(kLift);
  std::vector<std::unique_ptr<ControlNode>> controls;
  Campaign(
      4,
      [&](Receiver* r) {
        ControlNodeSettings s;
        s.rules = Rules();
        controls.push_back(std::make_unique<ControlNode>(task.model.get(), task.platform, s));
        ControlNode* control = controls.back().get();
        r->receive = [control](std::span<const uint8_t> d, int source, double now) { control->Receive(d, source, now); };
        r->tick = [control, r, m = task.model.get()](double now) {
          PlannerState state;
          state.Allocate(m);
          const bool fresh = control->fresh(now);
          if (!control->Observe(&state)) return;
          const auto* bytes = reinterpret_cast<const uint8_t*>(state.state.data());
          r->sent.insert(r->sent.end(), bytes, bytes + sizeof(double) * state.state.size());
          r->sent.push_back(fresh);
        };
        r->counters = [control]() -> const net::ReceiveCounters& { return control->counters(); };
      },
      [m = task.model.get()](int ms, double now) {
        return std::vector<Genuine>{{kHub, testing::StateMessage(m, now - 0.001, 0.0001 * (ms % 100))}};
      });
}

// The mocap: the cameras' frames; what it sends is the frames to the hub.
TEST(ReceiversCampaign, TheMocapPassesOnTheCamerasFramesAlone) {
  std::vector<std::unique_ptr<MocapNode>> nodes;
  Campaign(
      5,
      [&](Receiver* r) {
        MocapNodeSettings s;
        s.rules = Rules();
        nodes.push_back(std::make_unique<MocapNode>(s));
        MocapNode* node = nodes.back().get();
        r->receive = [node, r](std::span<const uint8_t> d, int source, double now) { node->Receive(d, source, now, r->bus.port(kMocap)); };
        r->tick = [](double) {};
        r->counters = [node]() -> const net::ReceiveCounters& { return node->counters(); };
      },
      [](int ms, double now) {
        net::MocapPoints f;
        f.capture_time = now;
        f.frame_number = static_cast<uint32_t>(ms);
        f.count = 2;
        f.points[1] = {0.001 * ms, 0, 0};
        return std::vector<Genuine>{{kWorld, f}};
      });
}

// The control's world mirror: the world's states; what it shows is the mirror's state.
TEST(ReceiversCampaign, TheWorldMirrorShowsTheWorldsStatesAlone) {
  const Task task = LoadTask(kLift);
  std::vector<std::unique_ptr<RemoteWorld>> mirrors;
  const SimulatedWorld world(task.world_path);
  Campaign(
      6,
      [&](Receiver* r) {
        RemoteWorldSettings s;
        s.world_path = task.world_path;
        s.phantom = NoErrors();
        s.sender_id = kControl;
        s.rules = Rules();
        mirrors.push_back(std::make_unique<RemoteWorld>(s, r->bus.port(kControl)));
        RemoteWorld* mirror = mirrors.back().get();
        r->receive = [mirror](std::span<const uint8_t> d, int source, double now) { mirror->Receive(d, source, now); };
        r->tick = [mirror, r](double) {
          const mjData* d = mirror->world_data();
          const auto* bytes = reinterpret_cast<const uint8_t*>(d->qpos);
          r->sent.insert(r->sent.end(), bytes, bytes + sizeof(double) * mirror->world_model()->nq);
        };
        r->counters = [mirror]() -> const net::ReceiveCounters& { return mirror->counters(); };
      },
      [m = world.model()](int ms, double now) {
        return std::vector<Genuine>{{kWorld, net::WorldState{testing::StateMessage(m, now, 0.0001 * (ms % 100))}}};
      });
}

}  // namespace
}  // namespace dexmpc
