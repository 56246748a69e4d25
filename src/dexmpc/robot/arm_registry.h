// The arms of a model, found by name in one place: every part of dexmpc that reads or drives an
// arm's joints, motors, base or fingertip takes its addresses from here, for any number of arms.
//
// An arm i is the set of elements the model generator (tools/models/generate_phantom.py) writes,
// named arm{i}_...:
//   joints    arm{i}_yaw, arm{i}_thigh, arm{i}_shin   hinges, in this order
//   motors    of the same names, each driving its joint (the plan's controls for the arm)
//   bodies    arm{i}_base (a mocap body: the base as seen by markers), arm{i}_turntable (the
//             chain's root: a child of the base, or of the world body), arm{i}_thigh, arm{i}_shin
//   sites     arm{i}_tip (the fingertip's centre, on the shin); optional: arm{i}_tip_marker
//   geom      optional: arm{i}_tip (the fingertip sphere)
//   kind      optional: <text name="phantom:arm{i}" data="premium_1.0"> or "premium_1.5", the
//             Phantom model the arm is (its nominal calibration and gains); default premium_1.0
// Arms are numbered from 0 without gaps: arm0, arm1, ... as long as arm{i}_yaw exists; a joint
// arm{k}_yaw beyond the first gap is an error, not an arm silently left out.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/robot/arm_joints.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/phantom_model.h"

namespace dexmpc {

struct ModelArm {
  int index = 0;
  std::string name;  // arm{i}
  PhantomModel phantom = PhantomModel::kPremium10;
  std::array<int, kArmJoints> joint{};     // yaw, thigh, shin
  std::array<int, kArmJoints> qpos_adr{};  // their qpos addresses
  std::array<int, kArmJoints> dof_adr{};   // their dof addresses
  std::array<int, kArmJoints> actuator{};  // the motors driving them: the arm's control indices
  int base_body = -1;
  int base_mocap = -1;          // the base's mocap index
  int turntable_body = -1;
  bool turntable_on_base = false;  // the turntable is a child of the base (else of the world)
  int shin_body = -1;
  int tip_site = -1;
  int tip_marker = -1;  // -1: none
  int tip_geom = -1;    // -1: none
};

// The arms of model m, in index order. `path` names the file in errors. Throws InputError naming
// the element and the problem: no arm at all (no joint arm0_yaw), a missing element, a joint that
// is not a hinge, a motor that drives another joint, a body out of the chain's order, an unknown
// kind, arms numbered with a gap.
std::vector<ModelArm> FindArms(const mjModel* m, const std::string& path);

// The number of arms of a model (arm0_yaw, arm1_yaw, ... as long as one exists), 0 for a model
// without arms (a task on another robot); does not check the arms' elements.
int CountArms(const mjModel* m);

// The nominal encoder calibration of each arm, by its Phantom model.
std::vector<ArmCalibration> NominalCalibrations(const std::vector<ModelArm>& arms);

// The element name of arm `arm`'s joint j ("arm2_thigh").
std::string ArmJointName(int arm, int j);

}  // namespace dexmpc
