#include "dexmpc/core/progress_line.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace dexmpc {

ProgressLine::ProgressLine(std::string label, double total, const char* unit, std::FILE* out)
    : ProgressLine(std::move(label), total, unit, out, out && isatty(fileno(out)), 0.2) {}

ProgressLine::ProgressLine(std::string label, double total, const char* unit, std::FILE* out, bool enabled,
                           double period)
    : label_(std::move(label)),
      total_(total),
      unit_(unit),
      out_(out),
      enabled_(enabled),
      period_(period),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

std::string ProgressLine::Format(const std::string& label, double done, double total, const char* unit,
                                 double wall_seconds) {
  char text[160];
  int n = std::snprintf(text, sizeof text, "%s  %.2f / %.2f %s", label.c_str(), done, total, unit);
  if (wall_seconds > 0 && done > 0 && n > 0 && n < static_cast<int>(sizeof text)) {
    const double rate = done / wall_seconds;  // units per wall second
    const double left = std::max(0.0, total - done) / rate;
    if (std::string(unit) == "s") {
      n += std::snprintf(text + n, sizeof text - n, "  %.2gx real time", rate);
    } else {
      n += std::snprintf(text + n, sizeof text - n, "  %.3g %s per second", rate, unit);
    }
    if (n < static_cast<int>(sizeof text)) std::snprintf(text + n, sizeof text - n, "  about %.0f s left", std::ceil(left));
  }
  return text;
}

void ProgressLine::Update(double done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (shown_ && std::chrono::duration<double>(now - last_).count() < period_) return;
  last_ = now;
  const std::string line = Format(label_, done, total_, unit_, std::chrono::duration<double>(now - start_).count());
  // back to the line's start, the new text, blanks over what a longer last line left
  std::fprintf(out_, "\r%s%*s", line.c_str(), static_cast<int>(width_ > line.size() ? width_ - line.size() : 0), "");
  std::fflush(out_);
  width_ = line.size();
  shown_ = true;
}

void ProgressLine::Finish() {
  if (!enabled_ || !shown_) return;
  // the line is cleared: what the command prints next starts a clean line
  std::fprintf(out_, "\r%*s\r", static_cast<int>(width_), "");
  std::fflush(out_);
  shown_ = false;
  enabled_ = false;
}

}  // namespace dexmpc
