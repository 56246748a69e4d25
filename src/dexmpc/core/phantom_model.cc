#include "dexmpc/core/phantom_model.h"

namespace dexmpc {

std::string PhantomModelName(PhantomModel model) {
  return model == PhantomModel::kPremium15 ? "premium_1.5" : "premium_1.0";
}

std::optional<PhantomModel> ParsePhantomModel(std::string_view name) {
  if (name == "premium_1.0") return PhantomModel::kPremium10;
  if (name == "premium_1.5") return PhantomModel::kPremium15;
  return std::nullopt;
}

}  // namespace dexmpc
