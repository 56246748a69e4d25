#include "dexmpc/experiments/calibration_run.h"

#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

CalibrationRun RecordCalibrationRun(const Task& task, const std::string& world_path, const CalibrationRunSettings& s) {
  SimulatedWorld world(world_path, s.world);
  SimulatedPhantom phantom(&world, s.phantom);
  SimulatedMocapSettings mocap_settings = s.mocap;
  for (int i = 0; i < world.num_arms(); ++i) mocap_settings.extra_sites.push_back(world.TipMarkerName(i, "calibration"));
  SimulatedMocap mocap(world.model(), world.data(), mocap_settings);
  for (const CalibrationRunSettings::Occlusion& o : s.occlusions) mocap.Occlude(o.start, o.end, o.prefix);
  // the object, if any, far from every arm
  if (const ModelObject* object = world.platform().object()) {
    double* q = world.mutable_data()->qpos + object->qpos_adr;
    q[0] = 1.5, q[1] = 1.5;
    mj_forward(world.model(), world.mutable_data());
  }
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

}  // namespace dexmpc
