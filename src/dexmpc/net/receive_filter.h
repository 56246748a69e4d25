// What a receiver keeps of the datagrams that reach it: the decoded ones that are new, in order
// and fresh. Every datagram is counted once, under the first check it fails:
//   malformed (one counter per DecodeStatus) -> from a new session of a known sender (counted as a
//   restart, then accepted) -> duplicate (a sequence number already accepted) -> out of order
//   (older than the newest accepted from its sender) -> stale (sent longer than max_age before it
//   was received, the sender's clock mapped onto the receiver's by its clock offset) -> accepted.
// Senders are told apart by their id (up to kMaxSenders); sessions let a restarted sender start
// its sequence again. Order is kept per stream: the datagrams of one arm (setpoints, motor
// commands: StreamOf) are one stream of their sender, everything else another, so a sender's
// datagrams for two arms may overtake each other without either being dropped. No allocation.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "dexmpc/net/messages.h"

namespace dexmpc::net {

struct ReceiveCounters {
  uint64_t received = 0;  // every datagram given to Accept
  uint64_t accepted = 0;
  std::array<uint64_t, kDecodeStatusCount> malformed{};  // by DecodeStatus (kOk unused)
  uint64_t duplicate = 0, out_of_order = 0, stale = 0;
  uint64_t unknown_sender = 0;  // a sender id >= kMaxSenders
  uint64_t restarts = 0;        // senders seen in a new session (their datagram is accepted)

  uint64_t malformed_total() const;
  uint64_t dropped() const { return received - accepted; }
};

// The stream a payload belongs to: 1 + its arm (capped at kMaxStreams - 1) for per-arm messages,
// 0 for the others.
inline constexpr int kMaxStreams = 9;
int StreamOf(const Payload& payload);

class ReceiveFilter {
 public:
  static constexpr int kMaxSenders = 64;

  // max_age: the longest a datagram may take from its sending to its receipt (s).
  explicit ReceiveFilter(double max_age = 0.1) : max_age_(max_age) {}

  // Decodes and checks a datagram received at `now` (receiver's clock, s); true when it is
  // accepted (*header and *payload then hold it).
  bool Accept(std::span<const uint8_t> datagram, double now, Header* header, Payload* payload);

  // The sender's clock + offset = the receiver's (0 until set: processes on one host share the
  // monotonic clock).
  void SetClockOffset(uint16_t sender, double offset);

  const ReceiveCounters& counters() const { return counters_; }

 private:
  struct Sender {
    bool known = false;
    uint16_t session = 0;
    uint32_t newest = 0;      // the newest accepted sequence number
    uint64_t window = 0;      // bit k: newest - k was accepted
  };
  double max_age_;
  std::array<std::array<Sender, kMaxStreams>, kMaxSenders> senders_{};
  std::array<double, kMaxSenders> clock_offset_{};
  ReceiveCounters counters_;
};

}  // namespace dexmpc::net
