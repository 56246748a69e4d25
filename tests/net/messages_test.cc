// The wire protocol: every message type round-trips to the bit; the layout is the documented one
// (docs/protocol.md); each broken datagram fails with its own status.
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>
#include <zlib.h>

#include "dexmpc/net/messages.h"
#include "dexmpc/net/wire.h"

namespace dexmpc::net {
namespace {

// One example of every payload, with every field set.
std::vector<Payload> Examples() {
  EncoderSamples encoders;
  encoders.count = 2;
  encoders.arms[0] = {0, {123, -4567, 89}, 1.001, {0.05, -0.125, 0.0075}};
  encoders.arms[1] = {1, {-1, 2, 2147483647}, 1.001, {-0.5, 0.25, 1e-3}};
  MotorCommand command{3, 2.5, {0.1, -0.2, 0.3}};
  PolicySetpoints policy;
  policy.arm = 1;
  policy.knots = 30;
  policy.plan = 0xCAFE0123;
  policy.start_time = 4.25;
  policy.knot_dt = 0.01;
  for (int k = 0; k < 30; ++k) policy.knot[k] = {{0.1 * k, 0.2, 0.3}, {1, 2, 3.0 + k}, {-0.5, 0, 0.5}, {0.01 * k, -0.02, 0.03}};
  MocapPoints frame;
  frame.capture_time = 3.14;
  frame.frame_number = 777;
  frame.count = 15;
  for (int i = 0; i < 15; ++i) frame.points[i] = {0.01 * i, -0.02 * i, 0.3};
  EstimatedState state;
  state.time = 9.5;
  state.object_mass = 0.21;
  state.object_radius_change = 0.0025;
  state.flags = 3;
  state.nq = 19;
  state.nv = 18;
  for (int i = 0; i < 19; ++i) state.qpos[i] = 0.1 * i - 0.5;
  for (int i = 0; i < 18; ++i) state.qvel[i] = -0.3 * i;
  state.nmocap = 5;
  for (int b = 0; b < 5; ++b) state.mocap[b] = {0.1 * b, 0.2, 0, 1, 0, 0, 0};
  WorldState world{state};
  world.state.flags = 0;
  WorldCommand push{WorldCommandCode::kApplyForce, 12, {1.0, -0.5, 0.25, 0, 0, 0, 0}};
  SessionRefused refused{0x1234, 0x0007, 0.0125};
  return {encoders, command, policy, frame, state, world, push, refused};
}

std::vector<uint8_t> EncodeOne(const Payload& payload, uint32_t sequence = 5) {
  std::vector<uint8_t> buffer(kMaxDatagramSize);
  Header header;
  header.sender = 3;
  header.session = 0xBEEF;
  header.sequence = sequence;
  header.timestamp = 12.5;
  const size_t n = Encode(header, payload, buffer);
  EXPECT_GT(n, kHeaderSize);
  buffer.resize(n);
  return buffer;
}

// Writes a correct CRC-32 into an edited datagram, so that a check after the checksum's sees it.
std::vector<uint8_t> Reseal(std::vector<uint8_t> bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, bytes.data(), 28);
  crc = crc32(crc, bytes.data() + kHeaderSize, static_cast<uInt>(bytes.size() - kHeaderSize));
  for (int i = 0; i < 4; ++i) bytes[28 + i] = static_cast<uint8_t>(crc >> (8 * i));
  return bytes;
}

// Re-encodes a decoded payload: the same bytes mean the same message, field by field.
TEST(Messages, EveryTypeRoundTripsToTheBit) {
  for (const Payload& payload : Examples()) {
    const std::vector<uint8_t> bytes = EncodeOne(payload);
    Header header;
    Payload decoded;
    ASSERT_EQ(Decode(bytes, &header, &decoded), DecodeStatus::kOk) << static_cast<int>(TypeOf(payload));
    EXPECT_EQ(decoded.index(), payload.index());
    EXPECT_EQ(header.type, TypeOf(payload));
    EXPECT_EQ(header.sender, 3);
    EXPECT_EQ(header.session, 0xBEEF);
    EXPECT_EQ(header.sequence, 5u);
    EXPECT_EQ(header.timestamp, 12.5);
    EXPECT_EQ(header.payload_length, bytes.size() - kHeaderSize);
    EXPECT_EQ(EncodeOne(decoded), bytes);
  }
  Header header;
  Payload decoded;
  ASSERT_EQ(Decode(EncodeOne(Examples()[2]), &header, &decoded), DecodeStatus::kOk);
  const PolicySetpoints& p = std::get<PolicySetpoints>(decoded);
  EXPECT_EQ(p.knots, 30);
  EXPECT_EQ(p.plan, 0xCAFE0123u);
  EXPECT_EQ(p.knot[29].velocity[2], 32.0);
  EXPECT_EQ(p.knot[29].contact[0], 0.01 * 29);
  ASSERT_EQ(Decode(EncodeOne(Examples()[0]), &header, &decoded), DecodeStatus::kOk);
  EXPECT_EQ(std::get<EncoderSamples>(decoded).arms[1].torque[1], 0.25);
  const std::vector<uint8_t> refused = EncodeOne(Examples()[7]);
  ASSERT_EQ(refused.size(), kHeaderSize + kSessionRefusedSize);
  EXPECT_EQ(refused[kHeaderSize] | refused[kHeaderSize + 1] << 8, 0x1234);      // offset 0: the refused session
  EXPECT_EQ(refused[kHeaderSize + 2] | refused[kHeaderSize + 3] << 8, 0x0007);  // offset 2: the owner's
  ASSERT_EQ(Decode(refused, &header, &decoded), DecodeStatus::kOk);
  EXPECT_EQ(std::get<SessionRefused>(decoded).owner_silent, 0.0125);
}

TEST(Messages, TheLayoutIsTheDocumentedOne) {
  const std::vector<uint8_t> bytes = EncodeOne(Examples()[1], 0x01020304);  // a motor command
  ASSERT_EQ(bytes.size(), kHeaderSize + kMotorCommandSize);
  EXPECT_EQ(std::memcmp(bytes.data(), "DXMP", 4), 0);
  ByteReader r(bytes);
  EXPECT_EQ(r.U32(), kMagic);
  EXPECT_EQ(r.U16(), kProtocolVersion);                            // offset 4
  EXPECT_EQ(r.U16(), static_cast<uint16_t>(MessageType::kMotorCommand));  // 6
  EXPECT_EQ(r.U16(), 3);                                           // 8: sender
  EXPECT_EQ(r.U16(), 0xBEEF);                                      // 10: session
  EXPECT_EQ(bytes[12], 0x04);                                      // 12: sequence, little-endian
  EXPECT_EQ(bytes[15], 0x01);
  r.Skip(4);
  EXPECT_EQ(r.F64(), 12.5);                                        // 16: timestamp
  EXPECT_EQ(r.U32(), kMotorCommandSize);                           // 24: payload length
  r.Skip(4);                                                       // 28: CRC-32
  EXPECT_EQ(r.U16(), 3);                                           // 32: the command's arm
  r.Skip(6);
  EXPECT_EQ(r.F64(), 2.5);                                         // 40: its time
  EXPECT_EQ(r.F64(), 0.1);                                         // 48: torque
}

TEST(Messages, EachBreakageHasItsStatus) {
  const std::vector<uint8_t> good = EncodeOne(Examples()[1]);
  Header header;
  Payload out;
  const auto status = [&](std::vector<uint8_t> bytes) { return Decode(bytes, &header, &out); };
  EXPECT_EQ(status({good.begin(), good.begin() + 31}), DecodeStatus::kTooShort);
  std::vector<uint8_t> bytes = good;
  bytes[0] ^= 1;
  EXPECT_EQ(status(bytes), DecodeStatus::kBadMagic);
  bytes = good;
  bytes[4] = 9;
  EXPECT_EQ(status(bytes), DecodeStatus::kBadVersion);
  EXPECT_EQ(status({good.begin(), good.end() - 1}), DecodeStatus::kBadLength);
  bytes = good;
  bytes[40] ^= 0x10;
  EXPECT_EQ(status(bytes), DecodeStatus::kBadChecksum);

  // a valid checksum over a payload that does not fit its type
  PolicySetpoints nan_setpoint = std::get<PolicySetpoints>(Examples()[2]);
  nan_setpoint.knot[3].contact[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(status(EncodeOne(nan_setpoint)), DecodeStatus::kNonFinite);
  EncoderSamples nan_torque = std::get<EncoderSamples>(Examples()[0]);
  nan_torque.arms[1].torque[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(status(EncodeOne(nan_torque)), DecodeStatus::kNonFinite);
  PolicySetpoints zero_dt = std::get<PolicySetpoints>(Examples()[2]);
  zero_dt.knot_dt = 0;
  EXPECT_EQ(status(EncodeOne(zero_dt)), DecodeStatus::kBadPayload);

  // an unknown type, or a count the payload does not hold, with a correct checksum
  bytes = good;
  bytes[6] = 99;
  EXPECT_EQ(status(Reseal(bytes)), DecodeStatus::kUnknownType);
  bytes = EncodeOne(Examples()[0]);  // two encoder samples
  bytes[kHeaderSize] = 3;            // says three
  EXPECT_EQ(status(Reseal(bytes)), DecodeStatus::kBadPayload);
  bytes = EncodeOne(Examples()[3]);  // a mocap frame of 15 points
  bytes[kHeaderSize + 12] = 200;     // more than kMaxMocapPoints
  EXPECT_EQ(status(Reseal(bytes)), DecodeStatus::kBadPayload);
  bytes = EncodeOne(Examples()[6]);  // a world command
  bytes[kHeaderSize] = 5;            // no such code
  EXPECT_EQ(status(Reseal(bytes)), DecodeStatus::kBadPayload);
  EXPECT_EQ(status(Reseal(good)), DecodeStatus::kOk);

  std::vector<uint8_t> buffer(kMaxDatagramSize);
  EXPECT_EQ(Encode(Header{}, PolicySetpoints{.knots = kMaxPolicyKnots + 1}, buffer), 0u);
  EXPECT_EQ(Encode(Header{}, Examples()[2], std::span<uint8_t>(buffer).first(100)), 0u);
}

}  // namespace
}  // namespace dexmpc::net
