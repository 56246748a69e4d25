// The UDP transport on loopback (127.0.0.1 only; every loop bounded) and the fault injection at
// a receiver.
#include <chrono>

#include <gtest/gtest.h>

#include "dexmpc/net/fault_injector.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/net/udp_socket.h"

namespace dexmpc::net {
namespace {

// A motor command of driver 2 (the default set's driver of arm 2) for the world (peer 0).
constexpr int kDriver = 2, kWorld = 0;
std::vector<uint8_t> Datagram(uint32_t sequence, double timestamp) {
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  Header header;
  header.sender = kDriver;
  header.sequence = sequence;
  header.timestamp = timestamp;
  MotorCommand command;
  command.arm = 2;
  command.time = timestamp;
  command.torque = {0.1 * sequence, 0.2, 0.3};
  buffer.resize(Encode(header, command, buffer));
  return buffer;
}

TEST(UdpSocket, DatagramsCrossTheLoopback) {
  UdpSocket receiver({"127.0.0.1", 0});
  UdpSocket sender({"127.0.0.1", 0});
  ASSERT_NE(receiver.port(), 0);
  const UdpSocket::Destination to = sender.Resolve({"127.0.0.1", receiver.port()});
  const UdpSocket::Destination sender_address = receiver.Resolve({"localhost", sender.port()});  // a host name
  ReceiveFilter filter(kWorld, ReceiveRules{});
  UdpSocket::Destination from;
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  Header h;
  Payload p;
  constexpr int kBatches = 20, kPerBatch = 50;
  for (int b = 0; b < kBatches; ++b) {
    for (int i = 0; i < kPerBatch; ++i) ASSERT_TRUE(sender.SendTo(to, Datagram(b * kPerBatch + i, 1.0)));
    // drain this batch: at most 1 s of waiting for it
    int got = 0;
    for (int wait = 0; got < kPerBatch && wait < 100; ++wait) {
      while (const size_t n = receiver.Receive(buffer, &from)) {
        EXPECT_TRUE(from == sender_address) << from.ToString();  // the datagram's source
        got += filter.Accept(std::span(buffer).first(n), from == sender_address ? kDriver : kUnknownSource, 1.0, &h, &p);
      }
      if (got < kPerBatch) receiver.WaitReadable(0.01);
    }
    EXPECT_EQ(got, kPerBatch);
  }
  EXPECT_EQ(filter.counters().accepted, static_cast<uint64_t>(kBatches * kPerBatch));
  EXPECT_EQ(std::get<MotorCommand>(p).torque[0], 0.1 * (kBatches * kPerBatch - 1));
  EXPECT_EQ(receiver.Receive(buffer), 0u);  // nothing more
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(receiver.WaitReadable(0.02));
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(15));
}

TEST(UdpSocket, APortInUseOrABadAddressIsAClearError) {
  UdpSocket first({"127.0.0.1", 0});
  try {
    UdpSocket second({"127.0.0.1", first.port()});
    FAIL() << "bound twice";
  } catch (const NetError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port()) + ": cannot bind a UDP socket: the port is in use"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(UdpSocket({"localhost.invalid", 0}), NetError);
  EXPECT_THROW(first.Resolve({"300.1.2.3", 9}), NetError);
}

TEST(FaultInjector, LosesDelaysDuplicatesAndReordersAsSet) {
  FaultSettings settings;
  settings.loss = 0.1;
  settings.jitter = 0.005;
  settings.duplication = 0.05;
  settings.reordering = 0.05;
  settings.seed = 3;
  FaultInjector faults(settings);
  ReceiveFilter filter(kWorld, ReceiveRules{});
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  Header h;
  Payload p;
  constexpr int kSent = 10000;
  double worst_delay = 0;
  for (int k = 0; k < kSent + 20; ++k) {
    const double now = 1.0 + 0.001 * k;
    if (k < kSent) faults.Push(Datagram(k, now), now, kDriver);
    int source = kUnknownSource;
    while (const size_t n = faults.Pop(now, buffer, &source)) {
      EXPECT_EQ(source, kDriver);  // kept with the datagram
      if (filter.Accept(std::span(buffer).first(n), source, now, &h, &p)) worst_delay = std::max(worst_delay, now - h.timestamp);
    }
  }
  const FaultCounters& f = faults.counters();
  const ReceiveCounters& c = filter.counters();
  EXPECT_NEAR(f.lost, 0.1 * kSent, 120);
  EXPECT_NEAR(f.duplicated, 0.05 * 0.9 * kSent, 90);
  EXPECT_EQ(f.overflowed, 0u);
  EXPECT_EQ(c.received, kSent - f.lost + f.duplicated);  // all delivered by the end
  EXPECT_GE(c.duplicate, f.duplicated / 2);               // the copies that were not overtaken
  EXPECT_GT(c.out_of_order, 500u);                        // 5 ms of jitter on 1 ms spacing reorders
  EXPECT_EQ(c.accepted + c.duplicate + c.out_of_order, c.received);
  EXPECT_LE(worst_delay, settings.jitter + settings.reorder_delay + 0.001 + 1e-9);
  EXPECT_THROW(FaultInjector(FaultSettings{.loss = 1.5}), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc::net
