/// \file
/// What a receiver keeps of the datagrams that reach it: the decoded ones that come from whom they
/// say, of a type their sender may send it, from the session that owns the sender's stream, new,
/// in order and timely. Every datagram is counted once, under the first check it fails:
/// ```
///   malformed (one counter per DecodeStatus; with a key, a bad or missing MAC is kBadMac)
///   -> unknown sender (an id that is no peer of the map)
///   -> wrong address (it did not come from its sender's own address: the source the caller
///      gives, a peer number, must be the header's sender id)
///   -> wrong role (the sender's role may not send this type to this receiver's role, or it names
///      an arm the sending driver, or this receiving driver, does not drive: net/peer_map.h)
///   -> in use (another session of the sender than the one that owns it, while the owner's
///      newest accepted datagram is at most session_timeout old; after that the new session takes
///      the sender over, counted as a restart, and the old one is refused in turn)
///   -> duplicate (a sequence number already accepted) -> out of order (older than the newest
///      accepted from its sender in its stream)
///   -> future (its header's time or its payload's latest time more than max_future ahead of the
///      receipt, the sender's clock mapped onto the receiver's by its clock offset: one such
///      datagram would otherwise hold a receiver's notion of "newest" ahead of every later one)
///   -> stale (sent longer than max_age before it was received) -> accepted.
/// ```
/// Order is kept per stream: the datagrams of one arm (setpoints, motor commands: StreamOf) are one
/// stream of their sender, everything else another, so a sender's datagrams for two arms may
/// overtake each other without either being dropped. No allocation after construction.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/messages.h"
#include "dexmpc/net/peer_map.h"

namespace dexmpc::net {

/// What every receiver of a set checks, the same for all (the processes' config:
/// processes/process_config.h; the defaults are the default set's).
struct ReceiveRules {
  PeerMap peers{DefaultDriverArms(4)};  ///< who is who
  double max_age = 0.1;                 ///< s: older datagrams are stale
  double max_future = 0.02;             ///< s: times further ahead are refused
  double session_timeout = 0.1;         ///< s: a sender's session owns its stream while it is heard
  std::optional<MacKey> key;            ///< when set, every datagram must carry its MAC
};

enum class Refusal : uint8_t {
  kNone = 0,  ///< accepted
  kMalformed, kUnknownSender, kWrongAddress, kWrongRole, kInUse, kDuplicate, kOutOfOrder, kFuture, kStale,
};

struct ReceiveCounters {
  uint64_t received = 0;  ///< every datagram given to Accept
  uint64_t accepted = 0;
  std::array<uint64_t, kDecodeStatusCount> malformed{};  ///< by DecodeStatus (kOk unused)
  uint64_t unknown_sender = 0, wrong_address = 0, wrong_role = 0, in_use = 0;
  uint64_t duplicate = 0, out_of_order = 0, future = 0, stale = 0;
  uint64_t restarts = 0;  ///< senders taken over by a new session (their datagram is accepted)

  uint64_t malformed_total() const;
  uint64_t dropped() const { return received - accepted; }
  /// every refusal but the malformed: the sum of the counters after malformed
  uint64_t refused_total() const;
};
/// The sum of several receivers' counters (a process with more than one).
ReceiveCounters Sum(const ReceiveCounters& a, const ReceiveCounters& b);

/// The stream a payload belongs to: 1 + its arm (capped at kMaxStreams - 1) for per-arm messages,
/// 0 for the others.
inline constexpr int kMaxStreams = 9;
int StreamOf(const Payload& payload);

class ReceiveFilter {
 public:
  static constexpr int kMaxSenders = PeerMap::kMaxPeers;

  /// self: this receiver's peer number (its role and, for a driver, its arms, by rules.peers).
  ReceiveFilter(int self, const ReceiveRules& rules);

  /// Decodes and checks a datagram that came from peer `source` (kUnknownSource: from an address
  /// that is no peer's) at `now` (receiver's clock, s); true when it is accepted (*header and
  /// *payload then hold it). refusal() says why it was not; a datagram refused after its decoding
  /// leaves its header in *header (a driver answers a refused session: SessionRefused).
  bool Accept(std::span<const uint8_t> datagram, int source, double now, Header* header, Payload* payload);
  Refusal refusal() const { return refusal_; }

  /// The checks of a datagram that need no history (its decoding with the key, its sender's id,
  /// address and role), without counting it: for a process that reads a datagram's stamp before
  /// giving it to its receivers (its clock on the sender's). *header and *payload as Decode's.
  bool Admissible(std::span<const uint8_t> datagram, int source, Header* header, Payload* payload) const;

  /// The sender's clock + offset = the receiver's (0 until set: processes on one host share the
  /// monotonic clock).
  void SetClockOffset(uint16_t sender, double offset);

  /// The session that owns sender `sender`'s streams, and when its newest datagram was accepted
  /// (receiver's clock); false before any.
  bool Owner(uint16_t sender, uint16_t* session, double* last) const;

  const ReceiveCounters& counters() const { return counters_; }
  const ReceiveRules& rules() const { return rules_; }
  int self() const { return self_; }

 private:
  Refusal Check(std::span<const uint8_t> datagram, int source, Header* header, Payload* payload,
                DecodeStatus* status) const;
  bool Refuse(Refusal refusal);

  struct Stream {
    bool known = false;
    uint32_t newest = 0;      // the newest accepted sequence number
    uint64_t window = 0;      // bit k: newest - k was accepted
  };
  struct Sender {
    bool known = false;
    uint16_t session = 0;     // the owner
    double last = 0;          // when its newest datagram was accepted
    std::array<Stream, kMaxStreams> streams{};
  };
  int self_;
  ReceiveRules rules_;
  std::array<Sender, kMaxSenders> senders_{};
  std::array<double, kMaxSenders> clock_offset_{};
  ReceiveCounters counters_;
  Refusal refusal_ = Refusal::kNone;
};

}  // namespace dexmpc::net
