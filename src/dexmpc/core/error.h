/// \file
/// Errors that name where a problem is: the file, the element in it, and what is wrong.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace dexmpc {

/// An error in user input (a model, a task, a message, a log). Its what() reads
/// "FILE: ELEMENT: PROBLEM", with the parts that are known.
class InputError : public std::runtime_error {
 public:
  InputError(std::string_view file, std::string_view element, std::string_view problem);

  const std::string& file() const { return file_; }
  const std::string& element() const { return element_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string element_;
  std::string problem_;
};

}  // namespace dexmpc
