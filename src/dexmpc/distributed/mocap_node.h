/// \file
/// The motion capture's node (`dexmpc mocapd`), without its socket: it takes the tracker's frames
/// of unlabeled points (the world's simulated cameras; their receiver checks that they come from
/// the cameras) and sends each one to the hub as it comes, stamped with the receipt time on the
/// tracker's clock; labeling and filtering are the hub's. No allocation after construction.
#pragma once

#include <span>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"

namespace dexmpc {

struct MocapNodeSettings {
  int hub_peer = 4;                     ///< where the frames go
  uint16_t sender_id = 3, session = 1;  ///< sender_id: its peer number
  net::ReceiveRules rules;              ///< the receive filter's, and the key
};

class MocapNode {
 public:
  explicit MocapNode(const MocapNodeSettings& settings = {});

  /// A datagram from the cameras that came from peer `source`, received at `now` (the tracker's
  /// clock); true when it was a frame, sent on to the hub on sink.
  bool Receive(std::span<const uint8_t> datagram, int source, double now, net::DatagramSink* sink);

  uint64_t frames() const { return frames_; }  ///< sent on
  const net::ReceiveCounters& counters() const { return filter_.counters(); }

 private:
  MocapNodeSettings settings_;
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  net::MessageSender sender_;
  uint64_t frames_ = 0;
};

}  // namespace dexmpc
