// Runs the report generator on a log directory; returns its exit status.
#pragma once

#include <string>

namespace dexmpc {

int RunReport(const std::string& log_dir);

}  // namespace dexmpc
