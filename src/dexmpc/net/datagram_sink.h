// Where a node sends its datagrams: in a process, a UDP socket and the addresses of its peers; in
// a test, an in-memory bus. Peers are numbered by whoever wires the nodes together.
#pragma once

#include <cstdint>
#include <span>

namespace dexmpc::net {

class DatagramSink {
 public:
  virtual ~DatagramSink() = default;
  virtual void Send(int peer, std::span<const uint8_t> datagram) = 0;
};

}  // namespace dexmpc::net
