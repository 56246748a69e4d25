#include "dexmpc/experiments/run_log.h"

#include <filesystem>

#include "dexmpc/core/checked_file.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/state.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/experiments/metrics.h"

namespace dexmpc {

CheckedFile RunLog::Open(const std::string& name) { return CheckedFile(dir_ + "/" + name); }

RunLog::RunLog(const std::string& dir, const Task& task, bool with_estimate)
    : dir_(dir), model_(task.model.get()), nterms_(task.cost.num_terms()), with_estimate_(with_estimate) {
  const mjModel* model = model_;
  const Cost& cost = task.cost;
  std::error_code error;
  std::filesystem::create_directories(dir_, error);
  if (error) throw InputError(dir_, "", "cannot create the log directory: " + error.message());
  if (const ModelObject* object = task.platform.object()) object_qpos_ = object->qpos_adr;
  num_tips_ = task.platform.num_arms();
  run_ = Open("run.csv");
  plans_ = Open("plans.csv");
  planner_ = Open("planner.csv");
  events_ = Open("events.csv");
  run_.Printf("time,target_x,target_y,target_z,object_x,object_y,object_z,object_qw,object_qx,object_qy,object_qz");
  if (with_estimate_) {
    run_.Printf(",est_object_x,est_object_y,est_object_z,est_object_qw,est_object_qx,est_object_qy,est_object_qz,est_object_mass,est_object_radius_change");
  }
  run_.Printf(",plan_object_z,cost_total");
  for (const CostTerm& t : cost.terms()) run_.Printf(",cost_%s", t.name.c_str());
  for (int i = 0; i < model->nu; ++i) run_.Printf(",ctrl_%d", i);
  for (int i = 0; i < num_tips_; ++i) run_.Printf(",tip%d_x,tip%d_y,tip%d_z", i, i, i);
  run_.Printf(",target_yaw,object_yaw,est_object_yaw,plan_object_yaw");
  for (int i = 0; i < num_tips_; ++i) run_.Printf(",tip%d_contact", i);
  run_.Printf("\n");
  plans_.Printf("update,publish_time,knot,time,object_x,object_y,object_z\n");
  planner_.Printf("update,start_time,rollout_ms,derivatives_ms,backward_ms,forward_ms,total_ms,cost,alpha,regularization,line_search_rollouts\n");
  events_.Printf("time,event\n");
}

RunLog::~RunLog() {
  try {
    Close();
  } catch (const std::exception&) {
    // a caller that must know calls Close itself
  }
}

void RunLog::Close() {
  // every file is closed; the first failure is reported
  std::string failure;
  for (CheckedFile* f : {&run_, &plans_, &planner_, &events_}) {
    try {
      f->Close();
    } catch (const InputError& e) {
      if (failure.empty()) failure = e.what();
    }
  }
  if (!failure.empty()) throw std::runtime_error(failure);
}

void RunLog::WriteSample(const RunSample& s, const double* term_costs, double total_cost,
                         const double* ctrl) {
  if (!run_.is_open()) return;
  const WorldTruth& w = s.truth;
  run_.Printf("%.6f,%.9g,%.9g,%.9g", s.time, s.target[0], s.target[1], s.target[2]);
  if (w.has_object) {
    run_.Printf(",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", w.object_pos[0], w.object_pos[1], w.object_pos[2],
                 w.object_quat[0], w.object_quat[1], w.object_quat[2], w.object_quat[3]);
  } else {
    run_.Printf(",nan,nan,nan,nan,nan,nan,nan");
  }
  if (with_estimate_) {
    if (s.has_estimate) {
      run_.Printf(",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", s.est_pos[0], s.est_pos[1], s.est_pos[2],
                   s.est_quat[0], s.est_quat[1], s.est_quat[2], s.est_quat[3], s.est_object_mass,
                   s.est_object_radius_change);
    } else {
      run_.Printf(",nan,nan,nan,nan,nan,nan,nan,nan,nan");
    }
  }
  run_.Printf(",%.9g,%.9g", s.plan_object_z, total_cost);
  for (int i = 0; i < nterms_; ++i) run_.Printf(",%.9g", term_costs[i]);
  for (int i = 0; i < model_->nu; ++i) run_.Printf(",%.9g", ctrl[i]);
  for (int i = 0; i < num_tips_; ++i) {
    if (i < static_cast<int>(w.tips.size())) {
      run_.Printf(",%.9g,%.9g,%.9g", w.tips[i][0], w.tips[i][1], w.tips[i][2]);
    } else {
      run_.Printf(",nan,nan,nan");
    }
  }
  run_.Printf(",%.9g,%.9g,%.9g,%.9g", Yaw(s.target_quat), w.has_object ? Yaw(w.object_quat) : NAN,
              s.has_estimate ? Yaw(s.est_quat) : NAN, s.plan_object_yaw);
  for (int i = 0; i < num_tips_; ++i) {
    run_.Printf(",%s", i < static_cast<int>(w.tip_contacts.size()) ? (w.tip_contacts[i] ? "1" : "0") : "nan");
  }
  run_.Printf("\n");
}

void RunLog::WritePlan(const Policy& policy, double publish_time) {
  if (!plans_.is_open()) return;
  const int ns = StateDim(model_);
  for (int k = 0; k <= policy.horizon(); ++k) {
    const double* x = policy.states().data() + k * ns;
    const double t = policy.start_time() + k * policy.timestep();
    if (object_qpos_ >= 0) {
      plans_.Printf("%llu,%.6f,%d,%.6f,%.9g,%.9g,%.9g\n", static_cast<unsigned long long>(policy.update()),
                   publish_time, k, t, x[object_qpos_], x[object_qpos_ + 1], x[object_qpos_ + 2]);
    } else {
      plans_.Printf("%llu,%.6f,%d,%.6f,nan,nan,nan\n", static_cast<unsigned long long>(policy.update()),
                   publish_time, k, t);
    }
  }
}

void RunLog::WriteUpdate(const AgentUpdate& u) {
  if (!planner_.is_open()) return;
  const PlannerTimes& t = u.report.times;
  planner_.Printf("%llu,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.9g,%.6g,%.6g,%d\n",
               static_cast<unsigned long long>(u.update), u.state_time, t.rollout, t.derivatives,
               t.backward, t.forward, t.total, u.report.cost, u.report.alpha, u.report.regularization,
               u.report.line_search_rollouts);
}

void RunLog::WriteEvent(double time, const std::string& text) {
  if (!events_.is_open()) return;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  quoted += "\"";
  events_.Printf("%.6f,%s\n", time, quoted.c_str());
}

void RunLog::WriteSummary(const std::string& json_object) { WriteTextFile(dir_ + "/summary.json", json_object + "\n"); }

}  // namespace dexmpc
