#include "dexmpc/processes/stop_signal.h"

#include <csignal>

#include <asio.hpp>

namespace dexmpc {

struct StopSignal::Impl {
  asio::io_context io;
  asio::signal_set signals{io, SIGINT, SIGTERM};
  int signal = 0;

  void Wait() {
    signals.async_wait([this](const asio::error_code& error, int number) {
      if (!error && signal == 0) signal = number;
    });
  }
};

StopSignal::StopSignal() : impl_(std::make_unique<Impl>()) { impl_->Wait(); }
StopSignal::~StopSignal() = default;

bool StopSignal::requested() {
  impl_->io.poll();
  return impl_->signal != 0;
}

int StopSignal::signal_number() const { return impl_->signal; }

}  // namespace dexmpc
