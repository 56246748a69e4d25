#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

std::string Join(std::string_view file, std::string_view element, std::string_view problem) {
  std::string text;
  if (!file.empty()) text.append(file).append(": ");
  if (!element.empty()) text.append(element).append(": ");
  text.append(problem);
  return text;
}

}  // namespace

InputError::InputError(std::string_view file, std::string_view element, std::string_view problem)
    : std::runtime_error(Join(file, element, problem)),
      file_(file),
      element_(element),
      problem_(problem) {}

}  // namespace dexmpc
