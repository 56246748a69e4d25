/// \file
/// Access to a model's `<custom>` numeric and text fields, and typed settings read from them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace dexmpc {

struct TextField {
  std::string name;
  std::string data;
};

/// Every `<custom><text>` of the model, in model order.
std::vector<TextField> TextFields(const mjModel* m);

/// The value of `<text name="NAME">`, if present.
std::optional<std::string> FindText(const mjModel* m, const std::string& name);

/// The first value of `<numeric name="NAME">`, if present.
std::optional<double> FindNumeric(const mjModel* m, const std::string& name);

/// Throws InputError(file, `<numeric name=...>`, ...) when the model has a numeric field whose name
/// starts with `prefix` and is not one of `known`: a typo must not pass silently.
void CheckNumericFields(const mjModel* m, const std::string& prefix,
                        const std::vector<std::string>& known, const std::string& file);

}  // namespace dexmpc
