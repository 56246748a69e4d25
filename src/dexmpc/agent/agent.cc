#include "dexmpc/agent/agent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "dexmpc/core/timer.h"
#include "dexmpc/core/time_slack.h"

namespace dexmpc {

Agent::Agent(Planner* planner, AgentSettings settings) : planner_(planner), settings_(settings) {
  const auto valid = [](double seconds) { return std::isfinite(seconds) && seconds >= 0; };
  if (!valid(settings_.latency)) throw std::invalid_argument("AgentSettings: latency must be finite and >= 0");
  if (!valid(settings_.min_period)) throw std::invalid_argument("AgentSettings: min_period must be finite and >= 0");
  exchange_.Allocate([this](Policy* p) { planner_->AllocatePolicy(p); });
  updates_.reserve(settings_.report_capacity);
}

Agent::~Agent() { Stop(); }

void Agent::SetState(const PlannerState& state) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (!has_state_) state.CopyTo(&working_);  // the first call sizes the planner thread's copy
  state.CopyTo(&latest_);
  has_state_ = true;
}

void Agent::SetObjectParameters(const ObjectParameters& object) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  latest_object_ = object;
}

void Agent::Record(const AgentUpdate& update) {
  std::lock_guard<std::mutex> lock(report_mutex_);
  if (updates_.size() < updates_.capacity()) updates_.push_back(update);
}

void Agent::TakeUpdates(std::vector<AgentUpdate>* out) {
  std::lock_guard<std::mutex> lock(report_mutex_);
  out->insert(out->end(), updates_.begin(), updates_.end());
  updates_.clear();
}

void Agent::PlanOnce(double state_time) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    latest_.CopyTo(&working_);
    working_object_ = latest_object_;
  }
  planner_->SetObjectParameters(working_object_);
  planner_->SetState(working_);
  pending_.state_time = state_time;
  pending_.update = ++update_count_;
  const int iterations = std::max(1, planner_->iterations_per_update());
  for (int i = 0; i < iterations; ++i) {
    pending_.report = planner_->Iterate();
    // all but the last iteration are recorded here; the last one when the plan is published
    if (i + 1 < iterations) {
      pending_.publish_time = NAN;
      Record(pending_);
    }
  }
  planner_->GetPolicy(exchange_.back());
}

bool Agent::Tick(double t) {
  if (settings_.mode != AgentMode::kLockstep || held_.load()) return false;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!has_state_) return false;
  }
  bool published = false;
  if (busy_ && t + kTimeSlack >= ready_time_) {
    pending_.publish_time = t;
    exchange_.Publish();
    Record(pending_);
    busy_ = false;
    published = true;
  }
  if (!busy_ && t + kTimeSlack >= next_start_) {
    PlanOnce(t);
    ready_time_ = t + settings_.latency;
    next_start_ = t + settings_.min_period;
    busy_ = true;
  }
  return published;
}

void Agent::ThreadLoop() {
  using Clock = std::chrono::steady_clock;
  const auto min_period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings_.min_period));
  Clock::time_point last_start = Clock::now() - min_period;
  while (running_.load()) {
    std::this_thread::sleep_until(last_start + min_period);
    double state_time;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      if (!has_state_) {
        state_time = -1;
      } else {
        state_time = latest_.time;
      }
    }
    if (state_time < 0 || held_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    last_start = Clock::now();
    Stopwatch watch;
    PlanOnce(state_time);
    pending_.publish_time = state_time + watch.ElapsedMs() * 1e-3;
    exchange_.Publish();
    Record(pending_);
  }
}

void Agent::Start() {
  if (settings_.mode != AgentMode::kRealTime || running_.exchange(true)) return;
  thread_ = std::thread([this] { ThreadLoop(); });
}

void Agent::Stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

}  // namespace dexmpc
