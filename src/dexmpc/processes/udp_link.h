/// \file
/// A process's side of the network: its UDP socket, its peers' addresses (indexed by peer id, as
/// the nodes' DatagramSink wants; each datagram received is told by the peer whose address it came
/// from, its source), and the fault injection at its receiver (process_config.h's [faults]): loss,
/// jitter, duplication and reordering applied to what arrives, before the nodes see it, except
/// from the peers named fault-free (a driver's own arms, whose wire is not the network). No
/// allocation after construction.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/fault_injector.h"
#include "dexmpc/net/udp_socket.h"

namespace dexmpc {

class UdpLink : public net::DatagramSink {
 public:
  /// Binds `local` (throws net::NetError naming it, e.g. for a port in use). peers[i] is peer i's
  /// address (port 0: none). Faults are injected when faults.any().
  UdpLink(const net::Address& local, const std::vector<net::Address>& peers, const net::FaultSettings& faults = {},
          std::vector<int> fault_free_senders = {});

  void Send(int peer, std::span<const uint8_t> datagram) override;

  /// The next datagram due by `now` (s, this process's clock) into buffer, and the peer whose
  /// address it came from into *source (net::kUnknownSource: none's): its size, or 0.
  size_t Receive(double now, std::span<uint8_t> buffer, int* source);
  /// Waits up to timeout_s for a datagram to arrive (with faults: returns at most when one is due).
  void Wait(double timeout_s);

  uint16_t port() const { return socket_.port(); }
  uint64_t send_failures() const { return send_failures_; }
  uint64_t sent() const { return sent_; }
  uint64_t unknown_sources() const { return unknown_sources_; }  ///< datagrams from no peer's address
  /// nullptr without faults
  const net::FaultCounters* fault_counters() const { return faults_ ? &faults_->counters() : nullptr; }

 private:
  net::UdpSocket socket_;
  // the peer of a datagram's source address (kUnknownSource: none's)
  int PeerOf(const net::UdpSocket::Destination& from) const;

  std::vector<std::optional<net::UdpSocket::Destination>> peers_;
  net::UdpSocket::Destination from_;  // scratch: a datagram's source
  std::optional<net::FaultInjector> faults_;
  std::vector<int> fault_free_;
  std::vector<uint8_t> scratch_;
  uint64_t sent_ = 0, send_failures_ = 0, unknown_sources_ = 0;
};

}  // namespace dexmpc
