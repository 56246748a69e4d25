#include "dexmpc/processes/process_report.h"

#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "dexmpc/core/checked_file.h"

namespace dexmpc {

nlohmann::json LoopJson(const LoopFigures& f) {
  return {{"ticks", f.ticks}, {"rate_hz", f.rate_hz}, {"period_p50_ms", f.p50_ms}, {"period_p99_ms", f.p99_ms},
          {"period_max_ms", f.max_ms}, {"period_max_at_s", f.max_at_s}};
}

nlohmann::json ReceiveJson(const net::ReceiveCounters& c) {
  nlohmann::json malformed = nlohmann::json::object();
  for (int s = 1; s < net::kDecodeStatusCount; ++s) {
    if (c.malformed[s] > 0) malformed[std::string(net::DecodeStatusName(static_cast<net::DecodeStatus>(s)))] = c.malformed[s];
  }
  return {{"received", c.received},
          {"accepted", c.accepted},
          {"dropped", c.dropped()},
          {"malformed", c.malformed_total()},
          {"malformed_by_cause", malformed},  // "bad mac": failed the authentication
          {"unknown_sender", c.unknown_sender},
          {"wrong_address", c.wrong_address},
          {"wrong_role", c.wrong_role},
          {"in_use", c.in_use},
          {"duplicate", c.duplicate},
          {"out_of_order", c.out_of_order},
          {"future", c.future},
          {"stale", c.stale},
          {"restarts", c.restarts}};
}

nlohmann::json LinkJson(const UdpLink& link) {
  nlohmann::json j = {{"sent", link.sent()}, {"send_failures", link.send_failures()},
                      {"unknown_sources", link.unknown_sources()}};
  if (const net::FaultCounters* f = link.fault_counters()) {
    j["injected"] = {{"lost", f->lost}, {"duplicated", f->duplicated}, {"reordered", f->reordered},
                     {"overflowed", f->overflowed}};
  }
  return j;
}

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void WriteProcessReport(const std::string& path, const nlohmann::json& report) {
  if (path.empty()) return;
  const std::string tmp = path + ".tmp";
  WriteTextFile(tmp, report.dump(2) + "\n");  // checked: a full disk names the file
  std::filesystem::rename(tmp, path);
}

}  // namespace dexmpc
