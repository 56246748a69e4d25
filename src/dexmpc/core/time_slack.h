/// \file
/// Times here are sums of timesteps in floating point, so two that should be equal may differ in
/// their last bits: a comparison of times allows kTimeSlack (s), so that an event due at a time
/// is not slipped by a step. It is far below any timestep (1 ms).
#pragma once

namespace dexmpc {

inline constexpr double kTimeSlack = 1e-9;

}  // namespace dexmpc
