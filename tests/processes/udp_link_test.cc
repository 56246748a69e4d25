// A process's link on the loopback: datagrams reach their peer; the faults at a receiver act on
// the network's senders and never on the fault-free ones (a driver's own arms).
#include <unistd.h>

#include <array>

#include <gtest/gtest.h>

#include "dexmpc/net/message_sender.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/udp_link.h"

namespace dexmpc {
namespace {

// Receives what is waiting, waiting up to `seconds` for more (bounded): per source peer 0..2
// (the peer whose address a datagram came from), and the datagrams from none's.
void Drain(UdpLink* link, double seconds, std::array<int, 3>* from, int* unknown = nullptr) {
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  const double end = MonotonicNow() + seconds;
  do {
    link->Wait(0.002);
    int source = net::kUnknownSource;
    for (size_t n; (n = link->Receive(MonotonicNow(), buffer, &source)) > 0;) {
      if (source >= 0 && source < 3) ++(*from)[source];
      if (unknown) *unknown += source == net::kUnknownSource;
    }
  } while (MonotonicNow() < end);
}

// A port free on the loopback now (bound and released).
uint16_t FreePort() { return net::UdpSocket({"127.0.0.1", 0}).port(); }

TEST(UdpLink, FaultsActOnTheNetworksSendersOnly) {
  net::FaultSettings faults;
  faults.loss = 0.5;
  faults.seed = 11;
  // peers 0 and 1 send to peer 2, which loses half of what peer 1 sends; peer 0 is fault-free
  const std::vector<net::Address> peers = {{"127.0.0.1", FreePort()}, {"127.0.0.1", FreePort()}, {"127.0.0.1", FreePort()}};
  UdpLink receiver(peers[2], peers, faults, {0});
  UdpLink a(peers[0], peers), b(peers[1], peers);
  net::MessageSender from_a(0, 1), from_b(1, 1);
  constexpr int kCount = 400;
  std::array<int, 3> from{};
  for (int k = 0; k < kCount; ++k) {
    from_a.Send(&a, 2, 0.0, net::EncoderSamples{});
    from_b.Send(&b, 2, 0.0, net::EncoderSamples{});
    Drain(&receiver, 0.0, &from);
  }
  Drain(&receiver, 0.2, &from);
  EXPECT_EQ(from[0], kCount);
  EXPECT_EQ(from[1] + static_cast<int>(receiver.fault_counters()->lost), kCount);
  EXPECT_GT(from[1], kCount * 0.4);
  EXPECT_LT(from[1], kCount * 0.6);
  EXPECT_EQ(a.sent(), static_cast<uint64_t>(kCount));
  EXPECT_EQ(a.send_failures(), 0u);
}

// A datagram from an address that is no peer's is told apart (its receivers refuse it as from the
// wrong address) and counted.
TEST(UdpLink, TellsEachDatagramsSourcePeerByItsAddress) {
  const std::vector<net::Address> peers = {{"127.0.0.1", FreePort()}, {"127.0.0.1", FreePort()}};
  UdpLink receiver(peers[1], peers), peer(peers[0], peers), stranger({"127.0.0.1", 0}, peers);
  net::MessageSender sender(0, 1);
  sender.Send(&peer, 1, 0.0, net::EncoderSamples{});
  sender.Send(&stranger, 1, 0.0, net::EncoderSamples{});  // the same header, another address
  std::array<int, 3> from{};
  int unknown = 0;
  for (int wait = 0; wait < 100 && from[0] + unknown < 2; ++wait) Drain(&receiver, 0.01, &from, &unknown);
  EXPECT_EQ(from[0], 1);
  EXPECT_EQ(unknown, 1);
  EXPECT_EQ(receiver.unknown_sources(), 1u);
}

TEST(UdpLink, APeerWithoutAnAddressIsASendFailure) {
  UdpLink link({"127.0.0.1", 0}, {{}, {"127.0.0.1", 9}});
  const uint8_t byte = 0;
  link.Send(0, std::span(&byte, 1));   // no address
  link.Send(7, std::span(&byte, 1));   // no such peer
  EXPECT_EQ(link.send_failures(), 2u);
  EXPECT_EQ(link.fault_counters(), nullptr);
}

TEST(UdpLink, APortInUseNamesTheAddress) {
  UdpLink first({"127.0.0.1", 0}, {});
  try {
    UdpLink second({"127.0.0.1", first.port()}, {});
    FAIL() << "bound a port in use";
  } catch (const net::NetError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos);
  }
}

}  // namespace
}  // namespace dexmpc
