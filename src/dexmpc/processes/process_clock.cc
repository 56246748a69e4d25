#include "dexmpc/processes/process_clock.h"

#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

namespace dexmpc {

double MonotonicNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void SleepUntil(double time) {
  const auto due = std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(time)));
  std::this_thread::sleep_until(due);
}

uint16_t NewSession() {
  std::random_device device;
  std::seed_seq seed{device(), static_cast<unsigned>(getpid()),
                     static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count())};
  std::mt19937 rng(seed);
  return static_cast<uint16_t>(1 + rng() % 65535);
}

}  // namespace dexmpc
