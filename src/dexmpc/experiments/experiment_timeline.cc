#include "dexmpc/experiments/experiment_timeline.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dexmpc/core/error.h"
#include "dexmpc/core/time_slack.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

ExperimentTimeline::ExperimentTimeline(const ExperimentSpec& spec) : spec_(spec), playing_(spec.events.size()) {}

void ExperimentTimeline::Resolve(ClosedLoop& loop) {
  mju_copy3(origin_, loop.target());
  resolved_ = true;
  for (size_t i = 0; i < spec_.events.size(); ++i) {
    const ExperimentEvent& e = spec_.events[i];
    const bool on_world = std::holds_alternative<BaseMove>(e.action) || std::holds_alternative<Push>(e.action) ||
                          std::holds_alternative<ObjectChange>(e.action);
    if (!on_world) continue;
    const std::string who = e.element + " (" + EventKind(e.action) + ")";
    const SimulationAccess& sim = loop.simulation(who.c_str());
    const mjModel* m = sim.world_model();
    const std::vector<ModelArm>& arms = sim.world_platform().arms();
    const auto arm = [&](int index) -> const ModelArm& {
      if (index >= static_cast<int>(arms.size())) {
        throw InputError(spec_.path, e.element + ".arm",
                         "arm " + std::to_string(index) + ", and the world has " + std::to_string(arms.size()) + " arms");
      }
      return arms[index];
    };
    Playing& p = playing_[i];
    if (const auto* move = std::get_if<BaseMove>(&e.action)) {
      const int body = arm(move->arm).base_body;
      mju_copy3(p.base_pos, m->body_pos + 3 * body);
      mju_copy4(p.base_quat, m->body_quat + 4 * body);
    } else if (const auto* push = std::get_if<Push>(&e.action)) {
      if (push->arm >= 0) {
        p.body = arm(push->arm).shin_body;
      } else {
        p.body = mj_name2id(m, mjOBJ_BODY, push->body.c_str());
        if (p.body < 0) throw InputError(spec_.path, e.element + ".body", "the world model has no body '" + push->body + "'");
      }
    }
  }
}

void ExperimentTimeline::Play(double t, ClosedLoop& loop) {
  if (!resolved_) Resolve(loop);
  for (size_t i = 0; i < spec_.events.size(); ++i) PlayEvent(spec_.events[i], playing_[i], t, loop);
}

void ExperimentTimeline::PlayEvent(const ExperimentEvent& e, Playing& p, double t, ClosedLoop& loop) {
  const double half = 0.5 * loop.plant()->control_period();
  // the control period nearest to a moment: events of an instant happen there, once
  const auto at_once = [&](double at) { return t + kTimeSlack >= at && t < at + half + kTimeSlack; };
  const auto begin = [&] {
    if (!p.started && !e.text.empty()) loop.Event(e.text);
    p.started = true;
  };
  // how far a move from `at` to `until` has come (events that last play until it reaches 1)
  const auto progress = [&] { return std::min(1.0, (t - e.at) / (e.until - e.at)); };
  // a path past its end leaves the target where it came to, standing still (once: the event is
  // then finished)
  const auto past_path_end = [&] {
    if (t <= e.until) return false;
    loop.SetTarget(loop.target());
    p.finished = true;
    return true;
  };
  const auto target_at = [&](const double offset[3], double out[3]) {
    for (int k = 0; k < 3; ++k) out[k] = origin_[k] + offset[k];
  };
  std::visit(Overloaded{
                 [&](const TargetStep& s) {
                   if (!at_once(e.at)) return;
                   double pos[3];
                   target_at(s.offset, pos);
                   loop.SetTarget(pos);
                   if (!e.text.empty()) loop.Event(e.text);
                 },
                 [&](const TargetRamp& r) {
                   if (t < e.at || p.finished) return;
                   if (!p.started) mju_copy3(p.start, loop.target());
                   begin();
                   const double f = progress();
                   double end[3], pos[3];
                   target_at(r.offset, end);
                   double vel[3];
                   for (int k = 0; k < 3; ++k) {
                     pos[k] = p.start[k] + f * (end[k] - p.start[k]);
                     vel[k] = f < 1 ? (end[k] - p.start[k]) / (e.until - e.at) : 0.0;
                   }
                   loop.SetTarget(pos, vel);
                   p.finished = f >= 1;
                 },
                 [&](const TargetCircle& c) {
                   if (t < e.at || p.finished || past_path_end()) return;
                   begin();
                   const double omega = 2 * std::numbers::pi * c.frequency;
                   const double phase = omega * (t - e.at);
                   double pos[3];
                   target_at(c.offset, pos);
                   pos[0] += c.radius * (std::cos(phase + c.phase) - std::cos(c.phase));
                   pos[1] += c.radius * (std::sin(phase + c.phase) - std::sin(c.phase));
                   const double vel[3] = {-omega * c.radius * std::sin(phase + c.phase), omega * c.radius * std::cos(phase + c.phase), 0};
                   loop.SetTarget(pos, vel);
                 },
                 [&](const TargetLissajous& l) {
                   if (t < e.at || p.finished || past_path_end()) return;
                   begin();
                   double pos[3], vel[3];
                   target_at(l.offset, pos);
                   for (int k = 0; k < 3; ++k) {
                     const double omega = 2 * std::numbers::pi * l.frequency[k];
                     pos[k] += l.amplitude[k] * (std::sin(omega * (t - e.at) + l.phase[k]) - std::sin(l.phase[k]));
                     vel[k] = l.amplitude[k] * omega * std::cos(omega * (t - e.at) + l.phase[k]);
                   }
                   loop.SetTarget(pos, vel);
                 },
                 [&](const TargetTurn& turn) {
                   if (t < e.at || p.finished) return;
                   if (!p.started) p.start_yaw = loop.target_yaw();
                   begin();
                   if (std::isnan(turn.rate)) {  // to a yaw
                     const double f = progress();
                     const double rate = (turn.yaw - p.start_yaw) / (e.until - e.at);
                     loop.SetTargetYaw(p.start_yaw + f * (turn.yaw - p.start_yaw), f < 1 ? rate : 0.0);
                     p.finished = f >= 1;
                   } else if (t <= e.until) {  // at a rate
                     loop.SetTargetYaw(p.start_yaw + turn.rate * (t - e.at), turn.rate);
                   } else {  // past its end: it stands where it came to
                     loop.SetTargetYaw(p.start_yaw + turn.rate * (e.until - e.at), 0.0);
                     p.finished = true;
                   }
                 },
                 [&](const BaseMove& b) {
                   if (t < e.at || p.finished) return;
                   begin();
                   const double f = progress();
                   // along the circle about the vertical through the origin, and about its own vertical
                   double pos[3] = {p.base_pos[0], p.base_pos[1], p.base_pos[2]};
                   const double radial = std::atan2(pos[1], pos[0]);
                   pos[0] += -std::sin(radial) * b.slide * f;
                   pos[1] += std::cos(radial) * b.slide * f;
                   double turn[4], quat[4];
                   const double axis[3] = {0, 0, 1};
                   mju_axisAngle2Quat(turn, axis, b.turn * f);
                   mju_mulQuat(quat, turn, p.base_quat);
                   loop.simulation(e.element.c_str()).MoveBase(b.arm, pos, quat);
                   p.finished = f >= 1;
                 },
                 [&](const Push& push) {
                   if (std::abs(t - e.at) < half) {
                     loop.simulation(e.element.c_str()).ApplyForce(p.body, push.force);
                     if (!e.text.empty()) loop.Event(e.text);
                   }
                   const double none[3] = {0, 0, 0};
                   if (std::abs(t - e.at - push.length) < half) loop.simulation(e.element.c_str()).ApplyForce(p.body, none);
                 },
                 [&](const ObjectChange& c) {
                   if (!at_once(e.at)) return;
                   WorldVariation v;
                   v.object_mass = c.mass;
                   v.fingertip_friction = c.fingertip_friction;
                   loop.simulation(e.element.c_str()).VaryWorld(v);
                   if (!e.text.empty()) loop.Event(e.text);
                 },
             },
             e.action);
}

}  // namespace dexmpc
