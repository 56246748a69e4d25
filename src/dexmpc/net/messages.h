/// \file
/// The messages the processes exchange over UDP, and their one wire layout (docs/protocol.md has
/// every byte offset).
///
/// A datagram is a 32-byte header and one payload, little-endian, no padding:
///
/// ```
///   offset size  field
///        0    4  magic "DXMP"
///        4    2  protocol version (kProtocolVersion)
///        6    2  message type (MessageType)
///        8    2  sender id
///       10    2  session: drawn by the sender at start-up; a new session restarts its sequence
///       12    4  sequence number (per sender, +1 per datagram sent)
///       16    8  the sender's monotonic clock when sent (s, IEEE-754 double)
///       24    4  payload length (bytes)
///       28    4  CRC-32 (zlib's) of bytes 0-27 and the payload
/// ```
///
/// In an authenticated set the payload is followed by a MAC of the header and the payload
/// (kMacSize bytes, net/mac_key.h), written by Encode and checked by Decode when given the key:
/// the one place a datagram is sealed and the one place it is checked.
///
/// Decode accepts a datagram only when every check passes (DecodeStatus says which failed) and
/// every number in it is finite; nothing is allocated and no input crashes it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>

#include "dexmpc/net/mac_key.h"

namespace dexmpc::net {

inline constexpr uint32_t kMagic = 0x504D5844;  ///< "DXMP" in little-endian byte order
inline constexpr uint16_t kProtocolVersion = 4;
inline constexpr size_t kHeaderSize = 32;

/// The largest counts a payload may carry.
inline constexpr int kMaxArmsPerMessage = 8;
inline constexpr int kMaxPolicyKnots = 64;
inline constexpr int kMaxMocapPoints = 64;
inline constexpr int kMaxStateSize = 64;  ///< nq and nv each
inline constexpr int kMaxMocapBodies = 16;

enum class MessageType : uint16_t {
  kEncoderSamples = 1,   ///< the arms (the world) -> robot driver -> hub
  kMotorCommand = 2,     ///< robot driver -> the arms (the world): a torque command for one arm
  kPolicySetpoints = 3,  ///< control -> driver: a plan's setpoints of one arm over its horizon
  kMocapFrame = 4,       ///< mocap -> hub: unlabeled points
  kEstimatedState = 5,   ///< hub -> control
  /// the simulation's, between the world process and the process running the experiment's script
  kWorldState = 6,       ///< world -> control: the world's true state, for logs and figures
  kWorldCommand = 7,     ///< control -> world: a scripted event (target shown, base moved, push)
  kSessionRefused = 8,   ///< driver -> control: your setpoints are refused, the arms are another session's
};

// ---- payloads ----

struct ArmEncoderSample {
  uint16_t arm = 0;
  std::array<int32_t, 3> counts{};  ///< Phantom joints
  double time = 0;                  ///< the driver's clock (s)
  /// N m, Phantom joints: what the arm's motors applied over the period before the sample (after
  /// the driver's saturation and safety); the hub identifies the held object's mass from them
  std::array<double, 3> torque{};
};
struct EncoderSamples {
  int count = 0;
  std::array<ArmEncoderSample, kMaxArmsPerMessage> arms{};
};

struct MotorCommand {
  uint16_t arm = 0;
  double time = 0;
  std::array<double, 3> torque{};  ///< N m, Phantom joints
};

/// One knot of a plan for one arm, model joints: the planned position (rad) and velocity (rad/s),
/// the plan's motor torques (N m) and its contacts' torques on the joints (N m, J_cᵀ f_c).
struct JointSetpoint {
  std::array<double, 3> position{}, velocity{}, control{}, contact{};
};

/// A plan's setpoints for one arm at start_time + k knot_dt, k = 0 .. knots - 1.
struct PolicySetpoints {
  uint16_t arm = 0;
  int knots = 0;
  uint32_t plan = 0;  ///< which plan (the planner's update counter, modulo 2^32)
  double start_time = 0;
  double knot_dt = 0;  ///< > 0
  std::array<JointSetpoint, kMaxPolicyKnots> knot{};
};

struct MocapPoints {
  double capture_time = 0;
  uint32_t frame_number = 0;
  int count = 0;
  std::array<std::array<double, 3>, kMaxMocapPoints> points{};  ///< m, world frame
};

struct EstimatedState {
  double time = 0;
  double object_mass = 0;  ///< kg; 0: the model's
  double object_radius_change = 0;  ///< m, from the model's radius; 0: the model's
  uint32_t flags = 0;      ///< bit 0: the estimate is valid; bit 1: the fingertip fusion is active
  int nq = 0, nv = 0, nmocap = 0;
  std::array<double, kMaxStateSize> qpos{}, qvel{};
  std::array<std::array<double, 7>, kMaxMocapBodies> mocap{};  ///< per mocap body: x y z, qw qx qy qz
};

/// The world's true state, laid out as an estimated state (time: the world's).
struct WorldState {
  EstimatedState state;
};

/// kStart: the experiment begins (the world stops standing still); the others are Simulation-
/// Access's calls
enum class WorldCommandCode : uint16_t { kSetTarget = 1, kMoveBase = 2, kApplyForce = 3, kStart = 4 };
struct WorldCommand {
  WorldCommandCode code = WorldCommandCode::kSetTarget;
  int32_t index = 0;  ///< kMoveBase: the arm; kApplyForce: the world model's body id
  /// kSetTarget, kMoveBase: x y z, qw qx qy qz; kApplyForce: fx fy fz (the rest zero)
  std::array<double, 7> values{};
};

/// A driver's answer to setpoints of a control session that does not own its arms: they are
/// refused until the owner's setpoints have been silent for the driver's setpoint timeout.
struct SessionRefused {
  uint16_t refused_session = 0;  ///< the session whose setpoints were refused
  uint16_t owner_session = 0;    ///< the session the arms are given to
  double owner_silent = 0;       ///< s since the owner's newest accepted datagram
};

/// In the order of MessageType (TypeOf is the index + 1).
using Payload = std::variant<EncoderSamples, MotorCommand, PolicySetpoints, MocapPoints, EstimatedState, WorldState,
                             WorldCommand, SessionRefused>;

/// The latest time a payload carries (its samples', frame's, plan's, state's or command's time;
/// -inf for one without a time), which receivers bound by their own clock.
double LatestTime(const Payload& payload);

MessageType TypeOf(const Payload& payload);

struct Header {
  MessageType type = MessageType::kEncoderSamples;
  uint16_t sender = 0;
  uint16_t session = 0;
  uint32_t sequence = 0;
  double timestamp = 0;
  uint32_t payload_length = 0;
};

/// The payload sizes of the fixed layouts, and of the variable ones for a count.
inline constexpr size_t kEncoderSamplesFixedSize = 8, kArmEncoderSampleSize = 48;
inline constexpr size_t kMotorCommandSize = 40;
inline constexpr size_t kJointSetpointSize = 96;
inline constexpr size_t kPolicySetpointsFixedSize = 24;
inline constexpr size_t kMocapPointsFixedSize = 16, kMocapPointSize = 24;
inline constexpr size_t kEstimatedStateFixedSize = 40, kMocapPoseSize = 56;
inline constexpr size_t kWorldCommandSize = 64;
inline constexpr size_t kSessionRefusedSize = 16;
static_assert(kHeaderSize == 4 + 2 + 2 + 2 + 2 + 4 + 8 + 4 + 4);
static_assert(kArmEncoderSampleSize == 2 + 2 + 3 * 4 + 8 + 3 * 8);
static_assert(kMotorCommandSize == 2 + 2 + 4 + 8 + 3 * 8);
static_assert(kJointSetpointSize == 12 * 8);
static_assert(kPolicySetpointsFixedSize == 2 + 2 + 4 + 8 + 8);
static_assert(kMocapPointsFixedSize == 8 + 4 + 4 && kMocapPointSize == 3 * 8);
static_assert(kEstimatedStateFixedSize == 8 + 8 + 8 + 2 + 2 + 2 + 2 + 4 + 4 && kMocapPoseSize == 7 * 8);
static_assert(kWorldCommandSize == 2 + 2 + 4 + 7 * 8);
static_assert(kSessionRefusedSize == 2 + 2 + 4 + 8);
/// The largest datagram: a policy of kMaxPolicyKnots knots, with its MAC.
inline constexpr size_t kMaxDatagramSize =
    kHeaderSize + kPolicySetpointsFixedSize + kMaxPolicyKnots * kJointSetpointSize + kMacSize;
static_assert(kMaxDatagramSize == 6232);
static_assert(kHeaderSize + kEstimatedStateFixedSize + 8 * 2 * kMaxStateSize + kMocapPoseSize * kMaxMocapBodies <=
              kMaxDatagramSize);
static_assert(kHeaderSize + kMocapPointsFixedSize + kMocapPointSize * kMaxMocapPoints <= kMaxDatagramSize);

/// Writes the datagram of a header (its type and payload_length are set from the payload) and a
/// payload into buffer, followed by their MAC when a key is given; returns its size, or 0 when
/// the buffer is too small or the payload's counts are out of range.
size_t Encode(const Header& header, const Payload& payload, std::span<uint8_t> buffer, const MacKey* key = nullptr);

enum class DecodeStatus : uint8_t {
  kOk = 0,
  kTooShort,     ///< shorter than the header
  kBadMagic,
  kBadVersion,
  kBadLength,    ///< the header's payload length is not what arrived
  kBadChecksum,
  kUnknownType,
  kBadPayload,   ///< the payload's size does not match its type and counts, or a count is too large
  kNonFinite,    ///< a number in it is NaN or infinite
  kBadMac,       ///< decoded with a key: its MAC is missing or not the key's
};
inline constexpr int kDecodeStatusCount = 10;
std::string_view DecodeStatusName(DecodeStatus status);

/// The type a datagram says it is (offset 6), unchecked, for routing it to its receiver (which
/// decodes and checks it); false when it is shorter than a header.
bool PeekType(std::span<const uint8_t> datagram, MessageType* type);

/// Checks and reads a datagram; with a key, only one that carries the key's MAC (checked right
/// after the magic, the version and the length, before the rest is read). On kOk both outputs are set; otherwise *header is set as far as
/// it was read and *payload is unchanged.
DecodeStatus Decode(std::span<const uint8_t> datagram, Header* header, Payload* payload, const MacKey* key = nullptr);

}  // namespace dexmpc::net
