// What a receiver keeps: new, in-order, fresh datagrams; the rest counted by cause; and a seeded
// fuzz of a million broken datagrams, every one counted, none crashing it.
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/net/receive_filter.h"
#include "../common/broken_datagrams.h"

namespace dexmpc::net {
namespace {

std::vector<uint8_t> Datagram(uint16_t sender, uint32_t sequence, double timestamp, uint16_t session = 1) {
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  Header header;
  header.sender = sender;
  header.session = session;
  header.sequence = sequence;
  header.timestamp = timestamp;
  buffer.resize(Encode(header, EncoderSamples{}, buffer));  // a message of no arm
  return buffer;
}

TEST(ReceiveFilter, KeepsNewInOrderFreshDatagramsAndCountsTheRest) {
  ReceiveFilter filter(0.1);
  Header h;
  Payload p;
  EXPECT_TRUE(filter.Accept(Datagram(1, 10, 1.0), 1.0, &h, &p));
  EXPECT_EQ(h.sequence, 10u);
  EXPECT_TRUE(filter.Accept(Datagram(1, 12, 1.002), 1.003, &h, &p));  // 11 is lost
  EXPECT_FALSE(filter.Accept(Datagram(1, 12, 1.002), 1.003, &h, &p));  // again
  EXPECT_FALSE(filter.Accept(Datagram(1, 11, 1.001), 1.004, &h, &p));  // late
  EXPECT_FALSE(filter.Accept(Datagram(1, 13, 1.003), 1.2, &h, &p));    // 197 ms on the way
  EXPECT_TRUE(filter.Accept(Datagram(2, 10, 1.0), 1.001, &h, &p));     // another sender's own sequence
  EXPECT_TRUE(filter.Accept(Datagram(1, 3, 5.0, 2), 5.0, &h, &p));     // restarted: a new session
  std::vector<uint8_t> broken = Datagram(1, 4, 5.0, 2);
  broken[20] ^= 0xFF;
  EXPECT_FALSE(filter.Accept(broken, 5.0, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(ReceiveFilter::kMaxSenders, 1, 5.0), 5.0, &h, &p));
  const ReceiveCounters& c = filter.counters();
  EXPECT_EQ(c.received, 9u);
  EXPECT_EQ(c.accepted, 4u);
  EXPECT_EQ(c.duplicate, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_EQ(c.stale, 1u);
  EXPECT_EQ(c.restarts, 1u);
  EXPECT_EQ(c.malformed[static_cast<int>(DecodeStatus::kBadChecksum)], 1u);
  EXPECT_EQ(c.unknown_sender, 1u);
  EXPECT_EQ(c.dropped(), 5u);
}

TEST(ReceiveFilter, TwoArmsDatagramsMayOvertakeEachOther) {
  ReceiveFilter filter;
  Header h;
  Payload p;
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  const auto setpoints = [&](uint16_t arm, uint32_t sequence) {
    Header header;
    header.sender = 5;
    header.sequence = sequence;
    header.timestamp = 1.0;
    PolicySetpoints s;
    s.arm = arm;
    s.knots = 1;
    s.knot_dt = 0.01;
    return std::vector<uint8_t>(buffer.begin(), buffer.begin() + Encode(header, s, buffer));
  };
  EXPECT_TRUE(filter.Accept(setpoints(1, 11), 1.0, &h, &p));  // arm 1's overtook arm 0's
  EXPECT_TRUE(filter.Accept(setpoints(0, 10), 1.0, &h, &p));
  EXPECT_FALSE(filter.Accept(setpoints(0, 8), 1.0, &h, &p));   // but within arm 0, order holds
  EXPECT_FALSE(filter.Accept(setpoints(1, 11), 1.0, &h, &p));
  EXPECT_EQ(filter.counters().out_of_order, 1u);
  EXPECT_EQ(filter.counters().duplicate, 1u);
  EXPECT_EQ(StreamOf(EncoderSamples{}), 0);
  EXPECT_EQ(StreamOf(MotorCommand{.arm = 3}), 4);
}

TEST(ReceiveFilter, SequenceNumbersWrapAround) {
  ReceiveFilter filter;
  Header h;
  Payload p;
  EXPECT_TRUE(filter.Accept(Datagram(0, 0xFFFFFFFEu, 1.0), 1.0, &h, &p));
  EXPECT_TRUE(filter.Accept(Datagram(0, 0xFFFFFFFFu, 1.0), 1.0, &h, &p));
  EXPECT_TRUE(filter.Accept(Datagram(0, 0, 1.0), 1.0, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(0, 0xFFFFFFFFu, 1.0), 1.0, &h, &p));
  EXPECT_EQ(filter.counters().duplicate, 1u);
}

TEST(ReceiveFilter, AClockOffsetMapsTheSendersTime) {
  ReceiveFilter filter(0.05);
  filter.SetClockOffset(4, 100.0);  // the sender's clock is 100 s behind
  Header h;
  Payload p;
  EXPECT_TRUE(filter.Accept(Datagram(4, 1, 1.0), 101.01, &h, &p));
  EXPECT_FALSE(filter.Accept(Datagram(4, 2, 1.01), 101.2, &h, &p));
  EXPECT_EQ(filter.counters().stale, 1u);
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
  ReceiveFilter filter;
  Header h;
  Payload p;
  constexpr int kDatagrams = 1000000;
  uint64_t accepted = 0;
  const size_t valid_count = valid.size();
  testing::BrokenDatagrams broken(2026, std::move(valid));
  for (int i = 0; i < kDatagrams; ++i) accepted += filter.Accept(broken.Next(), 1.0, &h, &p);
  const ReceiveCounters& c = filter.counters();
  EXPECT_EQ(c.received, static_cast<uint64_t>(kDatagrams));
  EXPECT_EQ(c.accepted, accepted);
  EXPECT_EQ(c.received, c.accepted + c.malformed_total() + c.duplicate + c.out_of_order + c.stale + c.unknown_sender);
  EXPECT_LE(c.accepted, valid_count);  // each intact one once
  for (int s = 1; s < kDecodeStatusCount; ++s) {
    const auto status = static_cast<DecodeStatus>(s);
    if (status == DecodeStatus::kUnknownType || status == DecodeStatus::kNonFinite || status == DecodeStatus::kBadPayload) continue;
    EXPECT_GT(c.malformed[s], 1000u) << DecodeStatusName(status);
  }
}

}  // namespace
}  // namespace dexmpc::net
