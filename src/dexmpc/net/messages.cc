#include "dexmpc/net/messages.h"

#include <cmath>

#include <zlib.h>

#include "dexmpc/net/wire.h"

namespace dexmpc::net {
namespace {

uint32_t Crc(std::span<const uint8_t> head, std::span<const uint8_t> payload) {
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, head.data(), static_cast<uInt>(head.size()));
  crc = crc32(crc, payload.data(), static_cast<uInt>(payload.size()));
  return static_cast<uint32_t>(crc);
}

void Write3(ByteWriter* w, const std::array<double, 3>& v) {
  for (double x : v) w->F64(x);
}
bool Read3(ByteReader* r, std::array<double, 3>* v) {
  bool finite = true;
  for (double& x : *v) {
    x = r->F64();
    finite &= std::isfinite(x);
  }
  return finite;
}

void WritePayload(ByteWriter* w, const EncoderSamples& p) {
  w->U32(static_cast<uint32_t>(p.count));
  w->U32(0);
  for (int i = 0; i < p.count; ++i) {
    const ArmEncoderSample& s = p.arms[i];
    w->U16(s.arm);
    w->U16(0);
    for (int32_t c : s.counts) w->I32(c);
    w->F64(s.time);
    Write3(w, s.torque);
  }
}
void WritePayload(ByteWriter* w, const MotorCommand& p) {
  w->U16(p.arm);
  w->Zeros(6);
  w->F64(p.time);
  Write3(w, p.torque);
}
void WriteSetpoint(ByteWriter* w, const JointSetpoint& s) {
  Write3(w, s.position);
  Write3(w, s.velocity);
  Write3(w, s.control);
  Write3(w, s.contact);
}
void WritePayload(ByteWriter* w, const PolicySetpoints& p) {
  w->U16(p.arm);
  w->U16(static_cast<uint16_t>(p.knots));
  w->U32(p.plan);
  w->F64(p.start_time);
  w->F64(p.knot_dt);
  for (int k = 0; k < p.knots; ++k) WriteSetpoint(w, p.knot[k]);
}
void WritePayload(ByteWriter* w, const MocapPoints& p) {
  w->F64(p.capture_time);
  w->U32(p.frame_number);
  w->U32(static_cast<uint32_t>(p.count));
  for (int i = 0; i < p.count; ++i) Write3(w, p.points[i]);
}
void WritePayload(ByteWriter* w, const EstimatedState& p) {
  w->F64(p.time);
  w->F64(p.object_mass);
  w->F64(p.object_radius_change);
  w->U16(static_cast<uint16_t>(p.nq));
  w->U16(static_cast<uint16_t>(p.nv));
  w->U16(static_cast<uint16_t>(p.nmocap));
  w->U16(0);
  w->U32(p.flags);
  w->U32(0);
  for (int i = 0; i < p.nq; ++i) w->F64(p.qpos[i]);
  for (int i = 0; i < p.nv; ++i) w->F64(p.qvel[i]);
  for (int b = 0; b < p.nmocap; ++b) {
    for (double x : p.mocap[b]) w->F64(x);
  }
}

void WritePayload(ByteWriter* w, const WorldState& p) { WritePayload(w, p.state); }
void WritePayload(ByteWriter* w, const SessionRefused& p) {
  w->U16(p.refused_session);
  w->U16(p.owner_session);
  w->U32(0);
  w->F64(p.owner_silent);
}
void WritePayload(ByteWriter* w, const WorldCommand& p) {
  w->U16(static_cast<uint16_t>(p.code));
  w->U16(0);
  w->I32(p.index);
  for (double x : p.values) w->F64(x);
}

bool CountsInRange(const Payload& payload) {
  struct Visitor {
    bool operator()(const EncoderSamples& p) const { return p.count >= 0 && p.count <= kMaxArmsPerMessage; }
    bool operator()(const PolicySetpoints& p) const { return p.knots >= 0 && p.knots <= kMaxPolicyKnots; }
    bool operator()(const MocapPoints& p) const { return p.count >= 0 && p.count <= kMaxMocapPoints; }
    bool operator()(const EstimatedState& p) const {
      return p.nq >= 0 && p.nq <= kMaxStateSize && p.nv >= 0 && p.nv <= kMaxStateSize && p.nmocap >= 0 &&
             p.nmocap <= kMaxMocapBodies;
    }
    bool operator()(const MotorCommand&) const { return true; }
    bool operator()(const WorldState& p) const { return (*this)(p.state); }
    bool operator()(const WorldCommand& p) const {
      return p.code >= WorldCommandCode::kSetTarget && p.code <= WorldCommandCode::kStart;
    }
    bool operator()(const SessionRefused&) const { return true; }
  };
  return std::visit(Visitor{}, payload);
}

// ---- reading: each returns the status of its payload ----

// Reserved bytes must be zero: a datagram then has one meaning and one encoding.
bool Reserved(ByteReader* r, int bytes) {
  bool zero = true;
  for (int i = 0; i < bytes; ++i) zero &= r->U8() == 0;
  return zero;
}

DecodeStatus ReadPayload(ByteReader* r, size_t size, EncoderSamples* p) {
  if (size < kEncoderSamplesFixedSize) return DecodeStatus::kBadPayload;
  const uint32_t count = r->U32();
  if (!Reserved(r, 4)) return DecodeStatus::kBadPayload;
  if (count > kMaxArmsPerMessage || size != kEncoderSamplesFixedSize + count * kArmEncoderSampleSize) {
    return DecodeStatus::kBadPayload;
  }
  p->count = static_cast<int>(count);
  for (uint32_t i = 0; i < count; ++i) {
    ArmEncoderSample& s = p->arms[i];
    s.arm = r->U16();
    if (!Reserved(r, 2)) return DecodeStatus::kBadPayload;
    for (int32_t& c : s.counts) c = r->I32();
    s.time = r->F64();
    const bool finite = Read3(r, &s.torque);
    if (!finite || !std::isfinite(s.time)) return DecodeStatus::kNonFinite;
  }
  return DecodeStatus::kOk;
}
DecodeStatus ReadPayload(ByteReader* r, size_t size, MotorCommand* p) {
  if (size != kMotorCommandSize) return DecodeStatus::kBadPayload;
  p->arm = r->U16();
  if (!Reserved(r, 6)) return DecodeStatus::kBadPayload;
  p->time = r->F64();
  const bool finite = Read3(r, &p->torque);
  return finite && std::isfinite(p->time) ? DecodeStatus::kOk : DecodeStatus::kNonFinite;
}
bool ReadSetpoint(ByteReader* r, JointSetpoint* s) {
  const bool a = Read3(r, &s->position), b = Read3(r, &s->velocity), c = Read3(r, &s->control),
             d = Read3(r, &s->contact);
  return a && b && c && d;
}
DecodeStatus ReadPayload(ByteReader* r, size_t size, PolicySetpoints* p) {
  if (size < kPolicySetpointsFixedSize) return DecodeStatus::kBadPayload;
  p->arm = r->U16();
  const uint16_t knots = r->U16();
  p->plan = r->U32();
  if (knots > kMaxPolicyKnots || size != kPolicySetpointsFixedSize + knots * kJointSetpointSize) {
    return DecodeStatus::kBadPayload;
  }
  p->knots = knots;
  p->start_time = r->F64();
  p->knot_dt = r->F64();
  bool finite = std::isfinite(p->start_time) && std::isfinite(p->knot_dt);
  for (int k = 0; k < knots; ++k) finite &= ReadSetpoint(r, &p->knot[k]);
  if (!finite) return DecodeStatus::kNonFinite;
  return p->knot_dt > 0 ? DecodeStatus::kOk : DecodeStatus::kBadPayload;
}
DecodeStatus ReadPayload(ByteReader* r, size_t size, MocapPoints* p) {
  if (size < kMocapPointsFixedSize) return DecodeStatus::kBadPayload;
  p->capture_time = r->F64();
  p->frame_number = r->U32();
  const uint32_t count = r->U32();
  if (count > kMaxMocapPoints || size != kMocapPointsFixedSize + count * kMocapPointSize) {
    return DecodeStatus::kBadPayload;
  }
  p->count = static_cast<int>(count);
  bool finite = std::isfinite(p->capture_time);
  for (uint32_t i = 0; i < count; ++i) finite &= Read3(r, &p->points[i]);
  return finite ? DecodeStatus::kOk : DecodeStatus::kNonFinite;
}
DecodeStatus ReadPayload(ByteReader* r, size_t size, EstimatedState* p) {
  if (size < kEstimatedStateFixedSize) return DecodeStatus::kBadPayload;
  p->time = r->F64();
  p->object_mass = r->F64();
  p->object_radius_change = r->F64();
  const uint16_t nq = r->U16(), nv = r->U16(), nmocap = r->U16();
  if (!Reserved(r, 2)) return DecodeStatus::kBadPayload;
  p->flags = r->U32();
  if (!Reserved(r, 4)) return DecodeStatus::kBadPayload;
  if (nq > kMaxStateSize || nv > kMaxStateSize || nmocap > kMaxMocapBodies ||
      size != kEstimatedStateFixedSize + 8 * (nq + nv) + kMocapPoseSize * nmocap) {
    return DecodeStatus::kBadPayload;
  }
  p->nq = nq;
  p->nv = nv;
  p->nmocap = nmocap;
  bool finite = std::isfinite(p->time) && std::isfinite(p->object_mass) && std::isfinite(p->object_radius_change);
  for (int i = 0; i < nq; ++i) finite &= std::isfinite(p->qpos[i] = r->F64());
  for (int i = 0; i < nv; ++i) finite &= std::isfinite(p->qvel[i] = r->F64());
  for (int b = 0; b < nmocap; ++b) {
    for (double& x : p->mocap[b]) finite &= std::isfinite(x = r->F64());
  }
  return finite ? DecodeStatus::kOk : DecodeStatus::kNonFinite;
}

DecodeStatus ReadPayload(ByteReader* r, size_t size, WorldState* p) { return ReadPayload(r, size, &p->state); }
DecodeStatus ReadPayload(ByteReader* r, size_t size, WorldCommand* p) {
  if (size != kWorldCommandSize) return DecodeStatus::kBadPayload;
  const uint16_t code = r->U16();
  if (!Reserved(r, 2)) return DecodeStatus::kBadPayload;
  if (code < static_cast<uint16_t>(WorldCommandCode::kSetTarget) || code > static_cast<uint16_t>(WorldCommandCode::kStart)) {
    return DecodeStatus::kBadPayload;
  }
  p->code = static_cast<WorldCommandCode>(code);
  p->index = r->I32();
  bool finite = true;
  for (double& x : p->values) finite &= std::isfinite(x = r->F64());
  return finite ? DecodeStatus::kOk : DecodeStatus::kNonFinite;
}

DecodeStatus ReadPayload(ByteReader* r, size_t size, SessionRefused* p) {
  if (size != kSessionRefusedSize) return DecodeStatus::kBadPayload;
  p->refused_session = r->U16();
  p->owner_session = r->U16();
  if (!Reserved(r, 4)) return DecodeStatus::kBadPayload;
  p->owner_silent = r->F64();
  return std::isfinite(p->owner_silent) ? DecodeStatus::kOk : DecodeStatus::kNonFinite;
}

template <typename T>
DecodeStatus ReadInto(ByteReader* r, size_t size, Payload* out) {
  T value;
  const DecodeStatus status = ReadPayload(r, size, &value);
  if (status == DecodeStatus::kOk) *out = value;
  return status;
}

}  // namespace

MessageType TypeOf(const Payload& payload) {
  return static_cast<MessageType>(payload.index() + 1);
}
static_assert(std::variant_size_v<Payload> == 8, "TypeOf: one message type per alternative, in order");

double LatestTime(const Payload& payload) {
  struct Visitor {
    double operator()(const EncoderSamples& p) const {
      double t = -INFINITY;
      for (int i = 0; i < p.count; ++i) t = std::fmax(t, p.arms[i].time);
      return t;
    }
    double operator()(const MotorCommand& p) const { return p.time; }
    double operator()(const PolicySetpoints& p) const { return p.start_time; }
    double operator()(const MocapPoints& p) const { return p.capture_time; }
    double operator()(const EstimatedState& p) const { return p.time; }
    double operator()(const WorldState& p) const { return p.state.time; }
    double operator()(const WorldCommand&) const { return -INFINITY; }
    double operator()(const SessionRefused&) const { return -INFINITY; }
  };
  return std::visit(Visitor{}, payload);
}

std::string_view DecodeStatusName(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kTooShort: return "too short";
    case DecodeStatus::kBadMagic: return "bad magic";
    case DecodeStatus::kBadVersion: return "bad version";
    case DecodeStatus::kBadLength: return "bad length";
    case DecodeStatus::kBadChecksum: return "bad checksum";
    case DecodeStatus::kUnknownType: return "unknown type";
    case DecodeStatus::kBadPayload: return "bad payload";
    case DecodeStatus::kNonFinite: return "non-finite";
    case DecodeStatus::kBadMac: return "bad mac";
  }
  return "?";
}

size_t Encode(const Header& header, const Payload& payload, std::span<uint8_t> buffer, const MacKey* key) {
  if (buffer.size() < kHeaderSize + (key ? kMacSize : 0) || !CountsInRange(payload)) return 0;
  if (key) buffer = buffer.first(buffer.size() - kMacSize);  // room for the MAC
  ByteWriter body(buffer.subspan(kHeaderSize));
  std::visit([&](const auto& p) { WritePayload(&body, p); }, payload);
  if (body.overflow()) return 0;
  ByteWriter head(buffer.first(kHeaderSize));
  head.U32(kMagic);
  head.U16(kProtocolVersion);
  head.U16(static_cast<uint16_t>(TypeOf(payload)));
  head.U16(header.sender);
  head.U16(header.session);
  head.U32(header.sequence);
  head.F64(header.timestamp);
  head.U32(static_cast<uint32_t>(body.size()));
  head.U32(Crc(buffer.first(kHeaderSize - 4), buffer.subspan(kHeaderSize, body.size())));
  const size_t size = kHeaderSize + body.size();
  if (!key) return size;
  ComputeMac(*key, std::span<const uint8_t>(buffer.data(), size), buffer.data() + size);
  return size + kMacSize;
}

bool PeekType(std::span<const uint8_t> datagram, MessageType* type) {
  if (datagram.size() < kHeaderSize) return false;
  *type = static_cast<MessageType>(datagram[6] | datagram[7] << 8);
  return true;
}

DecodeStatus Decode(std::span<const uint8_t> datagram, Header* header, Payload* payload, const MacKey* key) {
  if (datagram.size() < kHeaderSize) return DecodeStatus::kTooShort;
  ByteReader head(datagram.first(kHeaderSize));
  if (head.U32() != kMagic) return DecodeStatus::kBadMagic;
  if (head.U16() != kProtocolVersion) return DecodeStatus::kBadVersion;
  const uint16_t type = head.U16();
  header->sender = head.U16();
  header->session = head.U16();
  header->sequence = head.U32();
  header->timestamp = head.F64();
  header->payload_length = head.U32();
  const uint32_t crc = head.U32();
  const size_t sealed = kHeaderSize + static_cast<size_t>(header->payload_length);  // header and payload
  if (key) {
    // without its MAC (a datagram of an unauthenticated sender) it is not the key's either
    if (datagram.size() == sealed) return DecodeStatus::kBadMac;
    if (datagram.size() != sealed + kMacSize) return DecodeStatus::kBadLength;
    if (!VerifyMac(*key, datagram.first(sealed), datagram.data() + sealed)) return DecodeStatus::kBadMac;
    datagram = datagram.first(sealed);
  } else if (datagram.size() != sealed) {
    return DecodeStatus::kBadLength;
  }
  const std::span<const uint8_t> body = datagram.subspan(kHeaderSize);
  if (crc != Crc(datagram.first(kHeaderSize - 4), body)) return DecodeStatus::kBadChecksum;
  if (type < 1 || type > std::variant_size_v<Payload>) return DecodeStatus::kUnknownType;
  header->type = static_cast<MessageType>(type);
  if (!std::isfinite(header->timestamp)) return DecodeStatus::kNonFinite;
  ByteReader r(body);
  switch (header->type) {
    case MessageType::kEncoderSamples: return ReadInto<EncoderSamples>(&r, body.size(), payload);
    case MessageType::kMotorCommand: return ReadInto<MotorCommand>(&r, body.size(), payload);
    case MessageType::kPolicySetpoints: return ReadInto<PolicySetpoints>(&r, body.size(), payload);
    case MessageType::kMocapFrame: return ReadInto<MocapPoints>(&r, body.size(), payload);
    case MessageType::kEstimatedState: return ReadInto<EstimatedState>(&r, body.size(), payload);
    case MessageType::kWorldState: return ReadInto<WorldState>(&r, body.size(), payload);
    case MessageType::kWorldCommand: return ReadInto<WorldCommand>(&r, body.size(), payload);
    case MessageType::kSessionRefused: return ReadInto<SessionRefused>(&r, body.size(), payload);
  }
  return DecodeStatus::kUnknownType;
}

}  // namespace dexmpc::net
