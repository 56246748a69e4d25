/// \file
/// What scripts, logs, videos and viewers need of a simulated world, and the controller never
/// does: the truth to log and score, the target shown in it, the scripted base moves and pushes,
/// the world's model and state to draw. A plant on real hardware has none (Plant::simulation()
/// is null) and the loop then logs no truth and runs no scripted disturbances.
#pragma once

#include "dexmpc/core/platform.h"
#include <array>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/world/world_variation.h"

namespace dexmpc {

/// The world's true state of the things a log records.
struct WorldTruth {
  double object_pos[3] = {0, 0, 0};
  double object_quat[4] = {1, 0, 0, 0};
  std::vector<std::array<double, 3>> tips;  ///< per arm, the fingertip site arm{i}_tip
  /// per arm, whether its fingertip geom touches the object (a contact of the world's, any
  /// geom of the object's body); all false when the arm has no fingertip geom
  std::vector<bool> tip_contacts;
  bool has_object = false;
};

class SimulationAccess {
 public:
  virtual ~SimulationAccess() = default;
  /// Sets the target mocap body's pose (a task parameter: position, orientation w x y z) in the
  /// world, for display.
  virtual void SetTarget(const double pos[3], const double quat[4]) = 0;
  /// For logging and scoring only: never given to the planner.
  virtual WorldTruth Truth() const = 0;
  /// Scripted events in the world (the paper moves bases by hand and pushes the object).
  /// Sets the pose of arm `arm`'s base (a mocap body) in the world.
  virtual void MoveBase(int arm, const double pos[3], const double quat[4]) = 0;
  /// Applies a constant external force (N, world frame, at the body's centre of mass) to a body of
  /// the world until changed; zero clears it.
  virtual void ApplyForce(int body, const double force[3]) = 0;
  /// Changes the world's held object or fingertip friction from now on (a scripted test of margin;
  /// the planning model keeps its own). Throws InputError when this world cannot.
  virtual void VaryWorld(const WorldVariation& variation) = 0;
  /// The world model and its state, for scripts, videos and viewers.
  virtual const mjModel* world_model() const = 0;
  /// The world model's arms, object and target.
  virtual const Platform& world_platform() const = 0;
  virtual const mjData* world_data() const = 0;
  /// Mutable world state, for a viewer's mouse perturbations only.
  virtual mjData* mutable_world_data() = 0;
};

}  // namespace dexmpc
