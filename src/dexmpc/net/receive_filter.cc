#include "dexmpc/net/receive_filter.h"

#include <algorithm>

namespace dexmpc::net {

uint64_t ReceiveCounters::malformed_total() const {
  uint64_t total = 0;
  for (uint64_t n : malformed) total += n;
  return total;
}

int StreamOf(const Payload& payload) {
  int arm = -1;
  if (const auto* p = std::get_if<PolicySetpoints>(&payload)) arm = p->arm;
  if (const auto* p = std::get_if<MotorCommand>(&payload)) arm = p->arm;
  return arm < 0 ? 0 : 1 + std::min(arm, kMaxStreams - 2);
}

void ReceiveFilter::SetClockOffset(uint16_t sender, double offset) {
  if (sender < kMaxSenders) clock_offset_[sender] = offset;
}

bool ReceiveFilter::Accept(std::span<const uint8_t> datagram, double now, Header* header, Payload* payload) {
  ++counters_.received;
  Header h;
  Payload p;
  const DecodeStatus status = Decode(datagram, &h, &p);
  if (status != DecodeStatus::kOk) {
    ++counters_.malformed[static_cast<int>(status)];
    return false;
  }
  if (h.sender >= kMaxSenders) {
    ++counters_.unknown_sender;
    return false;
  }
  Sender& s = senders_[h.sender][StreamOf(p)];
  if (s.known && s.session != h.session) {
    ++counters_.restarts;
    s.known = false;
  }
  if (s.known) {
    // sequence numbers wrap: compare by their signed difference
    const int32_t ahead = static_cast<int32_t>(h.sequence - s.newest);
    if (ahead <= 0) {
      const uint32_t behind = static_cast<uint32_t>(-static_cast<int64_t>(ahead));
      if (behind < 64 && (s.window >> behind & 1u)) {
        ++counters_.duplicate;
      } else {
        ++counters_.out_of_order;
      }
      return false;
    }
  }
  if (now - (h.timestamp + clock_offset_[h.sender]) > max_age_) {
    ++counters_.stale;
    return false;
  }
  if (s.known) {
    const int32_t ahead = static_cast<int32_t>(h.sequence - s.newest);
    s.window = ahead >= 64 ? 1u : (s.window << ahead | 1u);
  } else {
    s.known = true;
    s.session = h.session;
    s.window = 1;
  }
  s.newest = h.sequence;
  ++counters_.accepted;
  *header = h;
  *payload = p;
  return true;
}

}  // namespace dexmpc::net
