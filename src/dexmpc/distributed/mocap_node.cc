#include "dexmpc/distributed/mocap_node.h"

namespace dexmpc {

MocapNode::MocapNode(const MocapNodeSettings& settings)
    : settings_(settings), filter_(settings.sender_id, settings.rules),
      sender_(settings.sender_id, settings.session, settings.rules.key) {}

bool MocapNode::Receive(std::span<const uint8_t> datagram, int source, double now, net::DatagramSink* sink) {
  if (!filter_.Accept(datagram, source, now, &header_, &payload_)) return false;
  if (!std::holds_alternative<net::MocapPoints>(payload_)) return false;
  const bool sent = sender_.Send(sink, settings_.hub_peer, now, payload_);
  frames_ += sent;
  return sent;
}

}  // namespace dexmpc
