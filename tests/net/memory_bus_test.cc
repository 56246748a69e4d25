// The in-memory bus: a datagram reaches the peer it was sent to, from the port it was sent with,
// and a link's faults stay on that link.
#include <gtest/gtest.h>

#include "dexmpc/net/memory_bus.h"

namespace dexmpc::net {
namespace {

TEST(MemoryBus, DeliversPerLinkWithThatLinksFaults) {
  MemoryBus bus(3);
  FaultSettings slow;
  slow.jitter = 0.0;
  slow.reordering = 1.0;  // every datagram held back reorder_delay
  slow.reorder_delay = 0.005;
  bus.SetFaults(0, 2, slow);
  const std::vector<uint8_t> a = {1, 2, 3}, b = {4, 5};
  bus.now = 1.0;
  bus.port(0)->Send(2, a);  // delayed 5 ms
  bus.port(1)->Send(2, b);  // perfect
  std::vector<uint8_t> out(16);
  ASSERT_EQ(bus.Pop(2, out), 2u);
  EXPECT_EQ(out[0], 4);
  EXPECT_EQ(bus.Pop(2, out), 0u);
  EXPECT_EQ(bus.Pop(1, out), 0u);  // nothing for peer 1
  bus.now = 1.005;
  ASSERT_EQ(bus.Pop(2, out), 3u);
  EXPECT_EQ(out[2], 3);
  EXPECT_EQ(bus.Pop(2, out), 0u);
  EXPECT_THROW(MemoryBus(0), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc::net
