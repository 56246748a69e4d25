/// \file
/// The kinematic-calibration run on the simulated platform: the world model with its hidden
/// errors, the simulated Phantom drivers and motion capture, driven by the ExplorationRecorder
/// through the same interfaces a real platform offers. The object is moved far from the arms, and
/// the cameras see the fingertip markers.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dexmpc/calibration/dynamics_excitation.h"
#include "dexmpc/calibration/exploration_recorder.h"
#include "dexmpc/task/task.h"
#include "dexmpc/world/simulated_mocap.h"
#include "dexmpc/world/simulated_phantom.h"
#include "dexmpc/world/world_variation.h"

namespace dexmpc {

struct CalibrationRunSettings {
  WorldVariation world;
  SimulatedPhantomSettings phantom;  ///< its seed draws the hidden errors
  SimulatedMocapSettings mocap;      ///< the fingertip markers are added to what it sees
  ExplorationSettings exploration;
  /// windows of capture time in which the cameras miss the sites whose names start with a prefix
  /// (SimulatedMocap::Occlude), e.g. {0, 60, "arm2_tip_marker"}
  struct Occlusion {
    double start = 0, end = 0;
    std::string prefix;
  };
  std::vector<Occlusion> occlusions;
  /// polled every tick (may be empty): true ends the run early (CalibrationRun::interrupted)
  std::function<bool()> stop;
};

struct CalibrationRun {
  ExplorationLog log;
  /// simulation side only, for tests and reports: each arm's hidden errors
  std::vector<HiddenErrors> hidden_errors;
  bool interrupted = false;  ///< settings.stop ended it: the log is not the whole exploration
};

/// Runs the exploration on the world model in lockstep (as fast as it computes).
CalibrationRun RecordCalibrationRun(const Task& task, const std::string& world_path, const CalibrationRunSettings& settings);

struct ExcitationRunSettings {
  WorldVariation world;
  SimulatedPhantomSettings phantom;  ///< its seed draws the hidden errors
  ExcitationSettings excitation;
  /// per arm, the decoding of the counts (a kinematic calibration's); empty: the nominal
  std::vector<ArmCalibration> encoder_calibration;
};

struct ExcitationRun {
  ExcitationLog log;
  /// simulation side only, for tests and reports: each arm's hidden errors and the dynamics the
  /// world gave it
  std::vector<HiddenErrors> hidden_errors;
  std::vector<ArmDynamics> dynamics;
};

/// The dynamics calibration's excitation (calibration/dynamics_excitation.h) on the world model in
/// lockstep, the object moved far from the arms; each arm under its nominal PD gains.
ExcitationRun RecordExcitationRun(const Task& task, const std::string& world_path, const ExcitationRunSettings& settings);

}  // namespace dexmpc
