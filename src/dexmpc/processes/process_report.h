/// \file
/// What a process writes when it ends (a JSON file; `launch` gathers them into summary.json): its
/// loop's rate and period jitter, what its receivers accepted and dropped and why, what its link
/// sent and the faults it injected.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "dexmpc/net/receive_filter.h"
#include "dexmpc/processes/loop_stats.h"
#include "dexmpc/processes/udp_link.h"

namespace dexmpc {

nlohmann::json LoopJson(const LoopFigures& figures);
nlohmann::json ReceiveJson(const net::ReceiveCounters& counters);
nlohmann::json LinkJson(const UdpLink& link);
/// The CPU time this process has used so far (user + system, s).
double CpuSeconds();

/// Writes the report (to a temporary file renamed into place: a reader never sees half of one);
/// nothing for an empty path. Throws std::runtime_error naming a file it cannot write.
void WriteProcessReport(const std::string& path, const nlohmann::json& report);

}  // namespace dexmpc
