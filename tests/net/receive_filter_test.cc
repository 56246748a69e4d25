// What a receiver keeps: datagrams from whom they say, of a type their sender may send it, from
// the session that owns the sender, new, in order and timely; the rest counted by cause; and a
// seeded fuzz of a million broken datagrams, every one counted, none crashing it.
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/net/receive_filter.h"
#include "../common/broken_datagrams.h"

namespace dexmpc::net {
namespace {

// The default set's peers: the world 0, drivers 1 (arms 0, 1) and 2 (arms 2, 3), the mocap 3, the
// hub 4, the control 5.
const PeerMap kPeers(DefaultDriverArms(4));
constexpr int kWorld = 0, kDriverA = 1, kDriverB = 2, kMocap = 3, kHub = 4, kControl = 5;

std::vector<uint8_t> Datagram(uint16_t sender, uint32_t sequence, double timestamp, const Payload& payload,
                              uint16_t session = 1, const MacKey* key = nullptr) {
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  Header header;
  header.sender = sender;
  header.session = session;
  header.sequence = sequence;
  header.timestamp = timestamp;
  buffer.resize(Encode(header, payload, buffer, key));
  return buffer;
}
// Encoder samples of no arm: what any driver may send the hub.
std::vector<uint8_t> Datagram(uint16_t sender, uint32_t sequence, double timestamp, uint16_t session = 1) {
  return Datagram(sender, sequence, timestamp, EncoderSamples{}, session);
}

PolicySetpoints Setpoints(uint16_t arm, double start) {
  PolicySetpoints s;
  s.arm = arm;
  s.knots = 1;
  s.knot_dt = 0.01;
  s.start_time = start;
  return s;
}

TEST(ReceiveFilter, KeepsNewInOrderFreshDatagramsAndCountsTheRest) {
  ReceiveFilter filter(kHub, ReceiveRules{});
  Header h;
  Payload p;
  EXPECT_TRUE(filter.Accept(Datagram(1, 10, 1.0), 1, 1.0, &h, &p));
  EXPECT_EQ(h.sequence, 10u);
  EXPECT_TRUE(filter.Accept(Datagram(1, 12, 1.002), 1, 1.003, &h, &p));  // 11 is lost
  EXPECT_FALSE(filter.Accept(Datagram(1, 12, 1.002), 1, 1.003, &h, &p));  // again
  EXPECT_FALSE(filter.Accept(Datagram(1, 11, 1.001), 1, 1.004, &h, &p));  // late
  EXPECT_FALSE(filter.Accept(Datagram(1, 13, 1.003), 1, 1.2, &h, &p));    // 197 ms on the way
  EXPECT_TRUE(filter.Accept(Datagram(2, 10, 1.0), 2, 1.001, &h, &p));     // another sender's own sequence
  EXPECT_TRUE(filter.Accept(Datagram(1, 3, 5.0, 2), 1, 5.0, &h, &p));     // restarted: a new session
  std::vector<uint8_t> broken = Datagram(1, 4, 5.0, 2);
  broken[20] ^= 0xFF;
  EXPECT_FALSE(filter.Accept(broken, 1, 5.0, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(ReceiveFilter::kMaxSenders, 1, 5.0), kUnknownSource, 5.0, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(9, 1, 5.0), kUnknownSource, 5.0, &h, &p));  // no peer of the set
  const ReceiveCounters& c = filter.counters();
  EXPECT_EQ(c.received, 10u);
  EXPECT_EQ(c.accepted, 4u);
  EXPECT_EQ(c.duplicate, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_EQ(c.stale, 1u);
  EXPECT_EQ(c.restarts, 1u);
  EXPECT_EQ(c.malformed[static_cast<int>(DecodeStatus::kBadChecksum)], 1u);
  EXPECT_EQ(c.unknown_sender, 2u);
  EXPECT_EQ(c.dropped(), 6u);
  EXPECT_EQ(c.received, c.accepted + c.malformed_total() + c.refused_total());
}

// Each message type only from the roles that may send it to this receiver, and a driver's
// samples and commands only for its own arms.
TEST(ReceiveFilter, RefusesATypeFromARoleThatMayNotSendIt) {
  Header h;
  Payload p;
  ReceiveFilter driver(kDriverA, ReceiveRules{});
  EXPECT_TRUE(driver.Accept(Datagram(kControl, 0, 1.0, Setpoints(0, 1.0)), kControl, 1.0, &h, &p));
  for (int sender : {kWorld, kDriverB, kMocap, kHub}) {
    EXPECT_FALSE(driver.Accept(Datagram(sender, 0, 1.0, Setpoints(0, 1.0)), sender, 1.0, &h, &p)) << sender;
    EXPECT_EQ(driver.refusal(), Refusal::kWrongRole);
  }
  ReceiveFilter world(kWorld, ReceiveRules{});
  const MotorCommand arm2{.arm = 2, .time = 1.0, .torque = {1, 0, 0}};
  EXPECT_TRUE(world.Accept(Datagram(kDriverB, 0, 1.0, arm2), kDriverB, 1.0, &h, &p));
  EXPECT_FALSE(world.Accept(Datagram(kDriverA, 0, 1.0, arm2), kDriverA, 1.0, &h, &p));  // not driver A's arm
  EXPECT_FALSE(world.Accept(Datagram(kControl, 0, 1.0, arm2), kControl, 1.0, &h, &p));  // torques only from drivers
  ReceiveFilter hub(kHub, ReceiveRules{});
  MocapPoints frame;
  frame.capture_time = 1.0;
  EXPECT_TRUE(hub.Accept(Datagram(kMocap, 0, 1.0, frame), kMocap, 1.0, &h, &p));
  EXPECT_FALSE(hub.Accept(Datagram(kWorld, 0, 1.0, frame), kWorld, 1.0, &h, &p));  // frames only from the mocap
  EncoderSamples samples;
  samples.count = 1;
  samples.arms[0] = {3, {0, 0, 0}, 1.0};
  EXPECT_FALSE(hub.Accept(Datagram(kDriverA, 0, 1.0, samples), kDriverA, 1.0, &h, &p));  // arm 3 is driver B's
  EXPECT_TRUE(hub.Accept(Datagram(kDriverB, 0, 1.0, samples), kDriverB, 1.0, &h, &p));
  EXPECT_EQ(driver.counters().wrong_role, 4u);
  EXPECT_EQ(world.counters().wrong_role, 2u);
  EXPECT_EQ(hub.counters().wrong_role, 2u);
}

// A datagram must come from its sender's own address: the source the socket reports.
TEST(ReceiveFilter, RefusesADatagramFromAnotherAddressThanItsSenders) {
  ReceiveFilter driver(kDriverA, ReceiveRules{});
  Header h;
  Payload p;
  EXPECT_FALSE(driver.Accept(Datagram(kControl, 0, 1.0, Setpoints(0, 1.0)), kUnknownSource, 1.0, &h, &p));
  EXPECT_FALSE(driver.Accept(Datagram(kControl, 1, 1.0, Setpoints(0, 1.0)), kHub, 1.0, &h, &p));
  EXPECT_EQ(driver.refusal(), Refusal::kWrongAddress);
  EXPECT_TRUE(driver.Accept(Datagram(kControl, 2, 1.0, Setpoints(0, 1.0)), kControl, 1.0, &h, &p));
  EXPECT_EQ(driver.counters().wrong_address, 2u);
}

// Header times and payload times beyond max_future are refused, so that none holds a receiver's
// newest time ahead of the later datagrams.
TEST(ReceiveFilter, RefusesTimesBeyondTheBoundInTheFuture) {
  ReceiveRules rules;
  rules.max_future = 0.02;
  ReceiveFilter driver(kDriverA, rules);
  Header h;
  Payload p;
  EXPECT_FALSE(driver.Accept(Datagram(kControl, 0, 1e300, Setpoints(0, 1.0)), kControl, 1.0, &h, &p));
  EXPECT_FALSE(driver.Accept(Datagram(kControl, 1, 1.0, Setpoints(0, 1.5)), kControl, 1.0, &h, &p));
  EXPECT_FALSE(driver.Accept(Datagram(kControl, 2, 1.021, Setpoints(0, 1.0)), kControl, 1.0, &h, &p));
  EXPECT_EQ(driver.counters().future, 3u);
  EXPECT_TRUE(driver.Accept(Datagram(kControl, 3, 1.019, Setpoints(0, 1.019)), kControl, 1.0, &h, &p));
}

// One control session owns the driver's arms while it is heard: another is refused (kInUse, its
// header left for the answer) until the owner has been silent for session_timeout; then the new
// one takes over and the old one is refused in turn.
TEST(ReceiveFilter, GivesASenderToOneSessionAtATime) {
  ReceiveRules rules;
  rules.session_timeout = 0.05;
  ReceiveFilter driver(kDriverA, rules);
  Header h;
  Payload p;
  const auto from = [](uint16_t session, uint32_t sequence, double t) {
    return Datagram(kControl, sequence, t, Setpoints(0, t), session);
  };
  EXPECT_TRUE(driver.Accept(from(7, 0, 1.00), kControl, 1.00, &h, &p));
  EXPECT_FALSE(driver.Accept(from(8, 0, 1.01), kControl, 1.01, &h, &p));
  EXPECT_EQ(driver.refusal(), Refusal::kInUse);
  EXPECT_EQ(h.session, 8u);
  EXPECT_TRUE(driver.Accept(from(7, 1, 1.04), kControl, 1.04, &h, &p));
  EXPECT_FALSE(driver.Accept(from(8, 1, 1.089), kControl, 1.089, &h, &p));  // the owner heard 49 ms ago
  uint16_t owner = 0;
  double last = 0;
  ASSERT_TRUE(driver.Owner(kControl, &owner, &last));
  EXPECT_EQ(owner, 7u);
  EXPECT_EQ(last, 1.04);
  EXPECT_TRUE(driver.Accept(from(8, 2, 1.0901), kControl, 1.0901, &h, &p));  // silent longer: the new one's
  EXPECT_FALSE(driver.Accept(from(7, 2, 1.10), kControl, 1.10, &h, &p));
  EXPECT_EQ(driver.counters().in_use, 3u);
  EXPECT_EQ(driver.counters().restarts, 1u);
}

TEST(ReceiveFilter, TwoArmsDatagramsMayOvertakeEachOther) {
  ReceiveFilter filter(kDriverA, ReceiveRules{});
  Header h;
  Payload p;
  EXPECT_TRUE(filter.Accept(Datagram(kControl, 11, 1.0, Setpoints(1, 1.0)), kControl, 1.0, &h, &p));  // arm 1's first
  EXPECT_TRUE(filter.Accept(Datagram(kControl, 10, 1.0, Setpoints(0, 1.0)), kControl, 1.0, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(kControl, 8, 1.0, Setpoints(0, 1.0)), kControl, 1.0, &h, &p));  // within arm 0, order holds
  EXPECT_FALSE(filter.Accept(Datagram(kControl, 11, 1.0, Setpoints(1, 1.0)), kControl, 1.0, &h, &p));
  EXPECT_EQ(filter.counters().out_of_order, 1u);
  EXPECT_EQ(filter.counters().duplicate, 1u);
  EXPECT_EQ(StreamOf(EncoderSamples{}), 0);
  EXPECT_EQ(StreamOf(MotorCommand{.arm = 3}), 4);
}

TEST(ReceiveFilter, SequenceNumbersWrapAround) {
  ReceiveFilter filter(kHub, ReceiveRules{});
  Header h;
  Payload p;
  EXPECT_TRUE(filter.Accept(Datagram(1, 0xFFFFFFFEu, 1.0), 1, 1.0, &h, &p));
  EXPECT_TRUE(filter.Accept(Datagram(1, 0xFFFFFFFFu, 1.0), 1, 1.0, &h, &p));
  EXPECT_TRUE(filter.Accept(Datagram(1, 0, 1.0), 1, 1.0, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(1, 0xFFFFFFFFu, 1.0), 1, 1.0, &h, &p));
  EXPECT_EQ(filter.counters().duplicate, 1u);
}

TEST(ReceiveFilter, AClockOffsetMapsTheSendersTime) {
  ReceiveRules rules;
  rules.max_age = 0.05;
  ReceiveFilter filter(kHub, rules);
  filter.SetClockOffset(2, 100.0);  // the sender's clock is 100 s behind
  Header h;
  Payload p;
  EXPECT_TRUE(filter.Accept(Datagram(2, 1, 1.0), 2, 101.01, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(2, 2, 1.01), 2, 101.2, &h, &p));
  EXPECT_EQ(filter.counters().stale, 1u);
}

// With a key, only datagrams that carry its MAC: one without a MAC, with another key's, or with
// a byte changed is dropped and counted as "bad mac"; the key's own pass.
TEST(ReceiveFilter, WithAKeyDropsAndCountsEveryDatagramWithoutItsMac) {
  MacKey key, other;
  for (size_t i = 0; i < kMacKeySize; ++i) key.bytes[i] = static_cast<uint8_t>(i), other.bytes[i] = static_cast<uint8_t>(i + 1);
  ReceiveRules rules;
  rules.key = key;
  ReceiveFilter hub(kHub, rules);
  Header h;
  Payload p;
  const EncoderSamples none;
  EXPECT_TRUE(hub.Accept(Datagram(1, 0, 1.0, none, 1, &key), 1, 1.0, &h, &p));
  EXPECT_FALSE(hub.Accept(Datagram(1, 1, 1.0, none), 1, 1.0, &h, &p));
  EXPECT_FALSE(hub.Accept(Datagram(1, 2, 1.0, none, 1, &other), 1, 1.0, &h, &p));
  std::vector<uint8_t> changed = Datagram(1, 3, 1.0, none, 1, &key);
  changed[12] ^= 1;  // a byte of the header (its sequence number)
  EXPECT_FALSE(hub.Accept(changed, 1, 1.0, &h, &p));
  EXPECT_TRUE(hub.Accept(Datagram(1, 4, 1.0, none, 1, &key), 1, 1.0, &h, &p));
  EXPECT_EQ(hub.counters().malformed[static_cast<int>(DecodeStatus::kBadMac)], 3u);
  EXPECT_EQ(hub.counters().accepted, 2u);
  // and a receiver without the key does not take an authenticated datagram for a plain one
  ReceiveFilter plain(kHub, ReceiveRules{});
  EXPECT_FALSE(plain.Accept(Datagram(1, 0, 1.0, none, 1, &key), 1, 1.0, &h, &p));
  EXPECT_EQ(plain.counters().malformed[static_cast<int>(DecodeStatus::kBadLength)], 1u);
}

// A million datagrams of five kinds of damage at the receiver: no crash, every one counted.
TEST(ReceiveFilter, AMillionBrokenDatagramsAreAllCounted) {
  std::vector<std::vector<uint8_t>> valid;
  for (uint32_t k = 0; k < 64; ++k) {
    std::vector<uint8_t> buffer(kMaxDatagramSize);
    Header header;
    header.sender = static_cast<uint16_t>(k % 8);
    header.sequence = k;
    header.timestamp = 1.0;
    EstimatedState state;
    state.nq = static_cast<int>(k % 20);
    state.nv = static_cast<int>(k % 19);
    buffer.resize(Encode(header, state, buffer));
    valid.push_back(buffer);
  }
  ReceiveFilter filter(kControl, ReceiveRules{});
  Header h;
  Payload p;
  constexpr int kDatagrams = 1000000;
  uint64_t accepted = 0;
  const size_t valid_count = valid.size();
  testing::BrokenDatagrams broken(2026, std::move(valid));
  for (int i = 0; i < kDatagrams; ++i) {
    const std::vector<uint8_t>& d = broken.Next();
    const int source = d.size() >= kHeaderSize ? d[8] : kUnknownSource;  // its claimed sender's address
    accepted += filter.Accept(d, source, 1.0, &h, &p);
  }
  const ReceiveCounters& c = filter.counters();
  EXPECT_EQ(c.received, static_cast<uint64_t>(kDatagrams));
  EXPECT_EQ(c.accepted, accepted);
  EXPECT_EQ(c.received, c.accepted + c.malformed_total() + c.refused_total());
  EXPECT_LE(c.accepted, valid_count / 8 + 1);  // each intact one of the hub once
  EXPECT_GT(c.accepted, 0u);
  EXPECT_GT(c.wrong_role, 1000u);  // the states of senders that are not the hub
  for (int s = 1; s < kDecodeStatusCount; ++s) {
    const auto status = static_cast<DecodeStatus>(s);
    if (status == DecodeStatus::kUnknownType || status == DecodeStatus::kNonFinite || status == DecodeStatus::kBadPayload ||
        status == DecodeStatus::kBadMac) {
      continue;
    }
    EXPECT_GT(c.malformed[s], 1000u) << DecodeStatusName(status);
  }
}

}  // namespace
}  // namespace dexmpc::net
