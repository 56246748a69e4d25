/// \file
/// Per-arm joint vectors: every Phantom arm (and its model) has three joints.
#pragma once

#include <array>
#include <cstdint>

namespace dexmpc {

inline constexpr int kArmJoints = 3;

/// One value per joint of an arm, in joint order (yaw, thigh, shin). Whether the values are in the
/// model's or the Phantom's convention is stated where they are used.
using JointArray = std::array<double, kArmJoints>;

/// Raw encoder counts of an arm's three joints (Phantom convention).
using CountArray = std::array<int32_t, kArmJoints>;

}  // namespace dexmpc
