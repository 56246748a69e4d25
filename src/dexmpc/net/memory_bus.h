/// \file
/// Datagrams between nodes of one process, on a shared clock: one FaultInjector per link (sender,
/// receiver), so that lockstep runs of the distributed nodes repeat to the bit and can be given
/// the faults of a bad network, link by link.
#pragma once

#include <span>
#include <vector>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/fault_injector.h"

namespace dexmpc::net {

class MemoryBus {
 public:
  /// `peers` nodes, numbered 0 .. peers - 1; every link starts perfect (no faults, no delay).
  explicit MemoryBus(int peers);
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;

  /// The faults of the link from -> to (its seed is made distinct per link).
  void SetFaults(int from, int to, const FaultSettings& faults);

  /// What peer `from` sends with.
  DatagramSink* port(int from) { return &ports_.at(from); }

  /// The next datagram due at `to` by now (links in order of their sender), into out, and the
  /// peer that sent it into *source (when given): the datagram's source, as a socket would tell
  /// it; its size, or 0 when none is due.
  size_t Pop(int to, std::span<uint8_t> out, int* source = nullptr);
  /// The next datagram due by now on the one link from -> to.
  size_t Pop(int from, int to, std::span<uint8_t> out);

  double now = 0;  ///< the shared clock (s)

 private:
  struct Port : DatagramSink {
    Port(MemoryBus* bus, int from) : bus(bus), from(from) {}
    void Send(int to, std::span<const uint8_t> datagram) override;
    MemoryBus* bus;
    int from;
  };
  FaultInjector& link(int from, int to) { return links_.at(static_cast<size_t>(peers_ * from + to)); }
  int peers_;
  std::vector<FaultInjector> links_;
  std::vector<Port> ports_;
};

}  // namespace dexmpc::net
