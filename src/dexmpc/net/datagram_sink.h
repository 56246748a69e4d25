/// \file
/// Where a node sends its datagrams: in a process, a UDP socket and the addresses of its peers; in
/// a test, an in-memory bus. Peers are numbered by whoever wires the nodes together.
#pragma once

#include <cstdint>
#include <span>

namespace dexmpc::net {

/// The source of a datagram received from an address that is none of the peers'. A receiver is
/// told each datagram's source, the peer whose address it came from (a socket's, or the in-memory
/// bus's sender).
inline constexpr int kUnknownSource = -1;

class DatagramSink {
 public:
  virtual ~DatagramSink() = default;
  virtual void Send(int peer, std::span<const uint8_t> datagram) = 0;
};

}  // namespace dexmpc::net
