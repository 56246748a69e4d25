#include "dexmpc/experiments/calibration_run.h"

#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

namespace {

// The object, if any, far from every arm.
void MoveObjectAway(SimulatedWorld* world) {
  if (const ModelObject* object = world->platform().object()) {
    double* q = world->mutable_data()->qpos + object->qpos_adr;
    q[0] = 1.5, q[1] = 1.5;
    mj_forward(world->model(), world->mutable_data());
  }
}

}  // namespace

CalibrationRun RecordCalibrationRun(const Task& task, const std::string& world_path, const CalibrationRunSettings& s) {
  SimulatedWorld world(world_path, s.world);
  SimulatedPhantom phantom(&world, s.phantom);
  SimulatedMocapSettings mocap_settings = s.mocap;
  for (int i = 0; i < world.num_arms(); ++i) mocap_settings.extra_sites.push_back(world.TipMarkerName(i, "calibration"));
  SimulatedMocap mocap(world.model(), world.data(), mocap_settings);
  for (const CalibrationRunSettings::Occlusion& o : s.occlusions) mocap.Occlude(o.start, o.end, o.prefix);
  MoveObjectAway(&world);
  const std::vector<PdSettings> pd = NominalPdSettings(task.platform.RequireArms("a calibration run"));
  ExplorationRecorder recorder(task.model.get(), task.platform, &phantom, &mocap, pd, s.exploration);
  mocap.Capture(world.time());
  CalibrationRun run;
  for (bool more = true; more;) {
    if (s.stop && s.stop()) {
      run.interrupted = true;
      break;
    }
    phantom.Sense();
    more = recorder.Tick();
    phantom.Actuate();
    world.Step();
    mocap.Capture(world.time());
  }
  run.log = recorder.log();
  for (int i = 0; i < world.num_arms(); ++i) run.hidden_errors.push_back(phantom.hidden_errors(i));
  return run;
}

ExcitationRun RecordExcitationRun(const Task& task, const std::string& world_path, const ExcitationRunSettings& s) {
  SimulatedWorld world(world_path, s.world);
  SimulatedPhantom phantom(&world, s.phantom);
  MoveObjectAway(&world);
  std::vector<PdSettings> pd = NominalPdSettings(task.platform.RequireArms("a dynamics calibration run"));
  for (size_t i = 0; i < pd.size() && i < s.encoder_calibration.size(); ++i) pd[i].calibration = s.encoder_calibration[i];
  ExcitationRecorder recorder(&phantom, std::move(pd), s.excitation);
  for (bool more = true; more;) {
    phantom.Sense();
    more = recorder.Tick();
    phantom.Actuate();
    world.Step();
  }
  ExcitationRun run;
  run.log = recorder.log();
  for (int i = 0; i < world.num_arms(); ++i) {
    run.hidden_errors.push_back(phantom.hidden_errors(i));
    run.dynamics.push_back(world.arm_dynamics(i));
  }
  return run;
}

}  // namespace dexmpc
