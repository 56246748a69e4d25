#include "dexmpc/net/receive_filter.h"

#include <algorithm>

namespace dexmpc::net {
namespace {

// Whether every arm the payload names is one its sender (a driver's samples and commands) or
// its receiving driver (the arms' samples) drives.
bool ArmsBelong(const Payload& payload, Role from, int sender, int self, const PeerMap& peers) {
  if (const auto* c = std::get_if<MotorCommand>(&payload)) return peers.Drives(sender, c->arm);
  if (const auto* s = std::get_if<EncoderSamples>(&payload)) {
    const int driver = from == Role::kDriver ? sender : self;
    for (int i = 0; i < s->count; ++i) {
      if (!peers.Drives(driver, s->arms[i].arm)) return false;
    }
  }
  return true;
}

}  // namespace

uint64_t ReceiveCounters::malformed_total() const {
  uint64_t total = 0;
  for (uint64_t n : malformed) total += n;
  return total;
}

uint64_t ReceiveCounters::refused_total() const {
  return unknown_sender + wrong_address + wrong_role + in_use + duplicate + out_of_order + future + stale;
}

ReceiveCounters Sum(const ReceiveCounters& a, const ReceiveCounters& b) {
  ReceiveCounters s;
  s.received = a.received + b.received;
  s.accepted = a.accepted + b.accepted;
  for (int i = 0; i < kDecodeStatusCount; ++i) s.malformed[i] = a.malformed[i] + b.malformed[i];
  s.unknown_sender = a.unknown_sender + b.unknown_sender;
  s.wrong_address = a.wrong_address + b.wrong_address;
  s.wrong_role = a.wrong_role + b.wrong_role;
  s.in_use = a.in_use + b.in_use;
  s.duplicate = a.duplicate + b.duplicate;
  s.out_of_order = a.out_of_order + b.out_of_order;
  s.future = a.future + b.future;
  s.stale = a.stale + b.stale;
  s.restarts = a.restarts + b.restarts;
  return s;
}

int StreamOf(const Payload& payload) {
  int arm = -1;
  if (const auto* p = std::get_if<PolicySetpoints>(&payload)) arm = p->arm;
  if (const auto* p = std::get_if<MotorCommand>(&payload)) arm = p->arm;
  return arm < 0 ? 0 : 1 + std::min(arm, kMaxStreams - 2);
}

ReceiveFilter::ReceiveFilter(int self, const ReceiveRules& rules) : self_(self), rules_(rules) {}

void ReceiveFilter::SetClockOffset(uint16_t sender, double offset) {
  if (sender < kMaxSenders) clock_offset_[sender] = offset;
}

bool ReceiveFilter::Owner(uint16_t sender, uint16_t* session, double* last) const {
  if (sender >= kMaxSenders || !senders_[sender].known) return false;
  *session = senders_[sender].session;
  *last = senders_[sender].last;
  return true;
}

Refusal ReceiveFilter::Check(std::span<const uint8_t> datagram, int source, Header* h, Payload* p,
                             DecodeStatus* status) const {
  *status = Decode(datagram, h, p, rules_.key ? &*rules_.key : nullptr);
  if (*status != DecodeStatus::kOk) return Refusal::kMalformed;
  const Role from = h->sender < kMaxSenders ? rules_.peers.RoleOf(h->sender) : Role::kNone;
  if (from == Role::kNone) return Refusal::kUnknownSender;
  if (source != h->sender) return Refusal::kWrongAddress;
  if (!MayReceive(h->type, from, rules_.peers.RoleOf(self_)) || !ArmsBelong(*p, from, h->sender, self_, rules_.peers)) {
    return Refusal::kWrongRole;
  }
  return Refusal::kNone;
}

bool ReceiveFilter::Admissible(std::span<const uint8_t> datagram, int source, Header* header, Payload* payload) const {
  DecodeStatus status;
  return Check(datagram, source, header, payload, &status) == Refusal::kNone;
}

bool ReceiveFilter::Refuse(Refusal refusal) {
  refusal_ = refusal;
  switch (refusal) {
    case Refusal::kNone:
    case Refusal::kMalformed: break;  // counted by status
    case Refusal::kUnknownSender: ++counters_.unknown_sender; break;
    case Refusal::kWrongAddress: ++counters_.wrong_address; break;
    case Refusal::kWrongRole: ++counters_.wrong_role; break;
    case Refusal::kInUse: ++counters_.in_use; break;
    case Refusal::kDuplicate: ++counters_.duplicate; break;
    case Refusal::kOutOfOrder: ++counters_.out_of_order; break;
    case Refusal::kFuture: ++counters_.future; break;
    case Refusal::kStale: ++counters_.stale; break;
  }
  return false;
}

bool ReceiveFilter::Accept(std::span<const uint8_t> datagram, int source, double now, Header* header, Payload* payload) {
  ++counters_.received;
  Header h;
  Payload p;
  DecodeStatus status;
  const Refusal checked = Check(datagram, source, &h, &p, &status);
  counters_.malformed[static_cast<int>(status)] += checked == Refusal::kMalformed;
  if (checked == Refusal::kMalformed) return Refuse(checked);
  *header = h;
  if (checked != Refusal::kNone) return Refuse(checked);
  Sender& s = senders_[h.sender];
  const bool takeover = s.known && s.session != h.session;
  if (takeover && now - s.last <= rules_.session_timeout) return Refuse(Refusal::kInUse);
  Stream& stream = s.streams[StreamOf(p)];
  const bool in_stream = s.known && !takeover && stream.known;
  if (in_stream) {
    // sequence numbers wrap: compare by their signed difference
    const int32_t ahead = static_cast<int32_t>(h.sequence - stream.newest);
    if (ahead <= 0) {
      const uint32_t behind = static_cast<uint32_t>(-static_cast<int64_t>(ahead));
      return Refuse(behind < 64 && (stream.window >> behind & 1u) ? Refusal::kDuplicate : Refusal::kOutOfOrder);
    }
  }
  const double offset = clock_offset_[h.sender];
  if (h.timestamp + offset > now + rules_.max_future || LatestTime(p) + offset > now + rules_.max_future) {
    return Refuse(Refusal::kFuture);
  }
  if (now - (h.timestamp + offset) > rules_.max_age) return Refuse(Refusal::kStale);
  if (!s.known || takeover) {
    counters_.restarts += takeover;
    s.known = true;
    s.session = h.session;
    s.streams = {};
  }
  if (stream.known) {
    const int32_t ahead = static_cast<int32_t>(h.sequence - stream.newest);
    stream.window = ahead >= 64 ? 1u : (stream.window << ahead | 1u);
  } else {
    stream.known = true;
    stream.window = 1;
  }
  stream.newest = h.sequence;
  s.last = now;
  ++counters_.accepted;
  refusal_ = Refusal::kNone;
  *payload = p;
  return true;
}

}  // namespace dexmpc::net
