/// \file
/// The Phantom models an arm can be. Each has its own nominal encoder calibration
/// (encoder_model.h) and PD gains (pd_controller.h); a model file says which each arm is
/// (core/platform.h).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace dexmpc {

enum class PhantomModel {
  kPremium10,  ///< SensAble Phantom Premium 1.0: cable ratios 10 / 10 / 10
  kPremium15,  ///< Premium 1.5: longer links, cable ratios 13.3 / 11.2 / 11.2
};

/// "premium_1.0", "premium_1.5"
std::string PhantomModelName(PhantomModel model);
std::optional<PhantomModel> ParsePhantomModel(std::string_view name);

}  // namespace dexmpc
