#include "dexmpc/experiments/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "dexmpc/core/error.h"
#include "dexmpc/core/state.h"
#include "dexmpc/experiments/metrics.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/core/time_slack.h"

namespace dexmpc {

ClosedLoop::ClosedLoop(const Task& task, Plant* plant, Agent* agent, ClosedLoopSettings settings)
    : task_(task),
      plant_(plant),
      agent_(agent),
      settings_(std::move(settings)),
      evaluator_(task.model.get(), task.cost) {
  const mjModel* m = task.model.get();
  state_.Allocate(m);
  target_mocap_ = task.platform.target_mocap();
  if (target_mocap_ >= 0) {
    mju_copy3(target_, m->body_pos + 3 * task.platform.target_body());
    mju_copy4(task_target_quat_, m->body_quat + 4 * task.platform.target_body());
    mju_copy4(target_quat_, task_target_quat_);
  }
  if (const ModelObject* object = task.platform.object()) object_qpos_ = object->qpos_adr;
  term_costs_.assign(task.cost.num_terms(), 0.0);
  plan_qpos_.assign(m->nq, 0.0);
  plan_qvel_.assign(m->nv, 0.0);
  samples_.reserve(static_cast<size_t>(settings_.duration / settings_.log_period) + 16);
}

void ClosedLoop::SetTarget(const double pos[3], const double vel[3]) {
  mju_copy3(target_, pos);
  if (vel) {
    mju_copy3(target_vel_, vel);
  } else {
    mju_zero3(target_vel_);
  }
  if (SimulationAccess* sim = plant_->simulation()) sim->SetTarget(target_, target_quat_);
}

void ClosedLoop::SetTargetYaw(double yaw, double yaw_rate) {
  target_yaw_ = yaw;
  target_yaw_rate_ = yaw_rate;
  double turn[4];
  const double vertical[3] = {0, 0, 1};
  mju_axisAngle2Quat(turn, vertical, yaw);
  mju_mulQuat(target_quat_, turn, task_target_quat_);
  if (SimulationAccess* sim = plant_->simulation()) sim->SetTarget(target_, target_quat_);
}

SimulationAccess& ClosedLoop::simulation(const char* who) {
  SimulationAccess* sim = plant_->simulation();
  if (!sim) throw InputError("", who, "needs a simulated world (this plant has none)");
  return *sim;
}

void ClosedLoop::Event(const std::string& text) {
  if (log_) log_->WriteEvent(plant_->time(), text);
}

void ClosedLoop::Sample(const Policy* policy) {
  const mjModel* m = task_.model.get();
  RunSample s;
  s.time = plant_->time();
  mju_copy3(s.target, target_);
  mju_copy4(s.target_quat, target_quat_);
  if (const SimulationAccess* sim = plant_->simulation()) s.truth = sim->Truth();
  if (object_qpos_ >= 0) {
    s.has_estimate = true;
    mju_copy3(s.est_pos, state_.state.data() + object_qpos_);
    mju_copy4(s.est_quat, state_.state.data() + object_qpos_ + 3);
    s.est_object_mass = object_.mass;
    s.est_object_radius_change = object_.radius_change;
  }
  if (policy && object_qpos_ >= 0) {
    policy->PlannedState(m, s.time, plan_qpos_.data(), plan_qvel_.data());
    s.plan_object_z = plan_qpos_[object_qpos_ + 2];
    s.plan_object_yaw = Yaw(plan_qpos_.data() + object_qpos_ + 3);
  }
  samples_.push_back(s);
  if (log_) {
    // the cost at the observed state, its targets and the controls applied
    state_.ApplyMocap(evaluator_.data());
    const double total = evaluator_.Value(state_.state.data(), plant_->applied_controls(), false, term_costs_.data());
    log_->WriteSample(s, term_costs_.data(), total, plant_->applied_controls());
  }
}

void ClosedLoop::Begin() {
  if (!settings_.log_dir.empty()) {
    log_ = std::make_unique<RunLog>(settings_.log_dir, task_, plant_->has_estimator());
  }
  start_time_ = plant_->time();
  next_sample_ = start_time_;
  next_frame_ = start_time_;
  wall_start_ = std::chrono::steady_clock::now();
  real_time_ = RealTimeReport{};
  lag_sum_ms_ = 0;
  lag_count_ = 0;
  fresh_.reserve(1024);
}

bool ClosedLoop::done() const { return plant_->time() >= start_time_ + settings_.duration - kTimeSlack; }

void ClosedLoop::Step(const Script& script) {
  const bool real_time = agent_->settings().mode == AgentMode::kRealTime;
  const double t = plant_->time();
  if (script) script(t, *this);
  plant_->Observe(&state_);
  object_ = plant_->identified_object();
  if (target_mocap_ >= 0) {
    mju_copy3(state_.mocap_pos.data() + 3 * target_mocap_, target_);
    mju_copy3(state_.mocap_vel.data() + 3 * target_mocap_, target_vel_);
    mju_copy4(state_.mocap_quat.data() + 4 * target_mocap_, target_quat_);
    const double angvel[3] = {0, 0, target_yaw_rate_};
    mju_copy3(state_.mocap_angvel.data() + 3 * target_mocap_, angvel);
  }
  agent_->SetState(state_);
  agent_->SetObjectParameters(object_);
  if (real_time && !started_) {
    agent_->Start();
    started_ = true;
  }
  agent_->Tick(t);
  policy_ = agent_->policy();
  if (log_ && settings_.log_plans && policy_ && policy_->update() != last_logged_plan_) {
    last_logged_plan_ = policy_->update();
    log_->WritePlan(*policy_, t);
  }
  if (t + kTimeSlack >= next_sample_) {
    Sample(policy_);
    next_sample_ += settings_.log_period;
  }
  if (sink_ && plant_->simulation() && t + kTimeSlack >= next_frame_) {
    sink_->Frame(plant_->simulation()->world_data(), policy_, target_);
    next_frame_ += sink_->frame_period();
  }
  plant_->Step(policy_);
  DrainUpdates();
  if (real_time) {
    // keep simulated time on the wall clock; when the step came late, record by how much
    const auto due = wall_start_ + std::chrono::duration<double>(plant_->time() - start_time_);
    const double lag_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - due).count();
    lag_sum_ms_ += std::max(0.0, lag_ms);
    ++lag_count_;
    real_time_.max_lag_ms = std::max(real_time_.max_lag_ms, lag_ms);
    std::this_thread::sleep_until(due);
  }
}

void ClosedLoop::DrainUpdates() {
  fresh_.clear();
  agent_->TakeUpdates(&fresh_);
  for (const AgentUpdate& u : fresh_) {
    updates_.push_back(u);
    if (log_) log_->WriteUpdate(u);
  }
}

void ClosedLoop::End() {
  const bool real_time = started_;
  if (started_) agent_->Stop();
  started_ = false;
  DrainUpdates();
  if (real_time) {
    real_time_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    real_time_.updates_per_second = updates_.size() / real_time_.wall_seconds;
    real_time_.mean_lag_ms = lag_count_ > 0 ? lag_sum_ms_ / lag_count_ : 0;
  }
}

void ClosedLoop::Run(const Script& script) {
  Begin();
  while (!done()) {
    if (settings_.stop && settings_.stop()) {
      interrupted_ = true;
      break;
    }
    Step(script);
  }
  End();
}

}  // namespace dexmpc
