/// \file
/// A long command's progress on a terminal: one line, rewritten in place, e.g.
/// ```
///   lift-drop  4.20 / 12.00 s  3.1x real time  about 2.5 s left
/// ```
/// at most every `period` wall seconds, and ended by Finish. When the stream is not a terminal (a
/// log file, a pipe, CI) it writes nothing, so logs stay as they were.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace dexmpc {

class ProgressLine {
 public:
  /// Shows `label`'s progress through `total` units (seconds of simulated time, runs) on `out`
  /// when it is a terminal.
  ProgressLine(std::string label, double total, const char* unit = "s", std::FILE* out = stderr);
  /// The same, shown or not as `enabled` says (tests).
  ProgressLine(std::string label, double total, const char* unit, std::FILE* out, bool enabled, double period);
  ~ProgressLine() { Finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `done` units of `total` are done.
  void Update(double done);
  /// Ends the line (once; the destructor calls it).
  void Finish();

  /// The line for `done` of `total` units after `wall_seconds` (rate and time left once there is
  /// a rate to tell).
  static std::string Format(const std::string& label, double done, double total, const char* unit,
                            double wall_seconds);

 private:
  std::string label_;
  double total_;
  const char* unit_;
  std::FILE* out_;
  bool enabled_;
  double period_;  // wall seconds between lines
  std::chrono::steady_clock::time_point start_, last_;
  bool shown_ = false;
  size_t width_ = 0;  // of the last line, to blank what a shorter one leaves
};

}  // namespace dexmpc
