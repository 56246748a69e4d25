/// \file
/// A node's outgoing side: its sender id and session, its sequence numbers, the set's key (its
/// datagrams then carry their MAC) and one buffer to encode into (so sending allocates nothing).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/messages.h"

namespace dexmpc::net {

class MessageSender {
 public:
  MessageSender(uint16_t sender_id, uint16_t session, const std::optional<MacKey>& key = std::nullopt)
      : id_(sender_id), session_(session), key_(key), buffer_(kMaxDatagramSize) {}

  /// Encodes the payload stamped with `timestamp` (the sender's clock) and the next sequence
  /// number, and sends it to `peer`; false (nothing sent) when it does not encode.
  bool Send(DatagramSink* sink, int peer, double timestamp, const Payload& payload) {
    Header header;
    header.sender = id_;
    header.session = session_;
    header.sequence = sequence_;
    header.timestamp = timestamp;
    const size_t n = Encode(header, payload, buffer_, key_ ? &*key_ : nullptr);
    if (n == 0) return false;
    ++sequence_;
    sink->Send(peer, std::span<const uint8_t>(buffer_).first(n));
    return true;
  }

 private:
  uint16_t id_, session_;
  std::optional<MacKey> key_;
  uint32_t sequence_ = 0;
  std::vector<uint8_t> buffer_;
};

}  // namespace dexmpc::net
