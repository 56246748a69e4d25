/// \file
/// How a simulated world differs from the model it was loaded from: the held object's mass and
/// radius and the fingertips' friction. Margin sweeps (docs/sweep.md) draw these to meet the
/// controller with an object that is not the planning model's.
///
/// Applied to the world's own mjModel copy after loading; the planning model never changes.
#pragma once

#include "dexmpc/core/platform.h"

#include <cmath>
#include <string>

#include <mujoco/mujoco.h>

namespace dexmpc {

struct WorldVariation {
  /// The object's mass (kg); NaN keeps the model's. The inertia is scaled as a solid cylinder's.
  double object_mass = NAN;
  /// Added to the radius of every geom of the object (body, side and lip alike), m; the inertia
  /// follows as a solid cylinder's of the new radius.
  double object_radius_delta = 0;
  /// The sliding friction of every contact pair of a fingertip geom (arm{i}_tip) and a geom of
  /// the object; NaN keeps it.
  double fingertip_friction = NAN;

  bool empty() const {
    return std::isnan(object_mass) && object_radius_delta == 0 && std::isnan(fingertip_friction);
  }
};

/// Applies `variation` to the world model `m` (its platform: `platform`, whose file errors name)
/// and recomputes its constants (mj_setConst). Throws InputError naming the file and element when
/// the model has no object or no cylinder geom on it (for a mass or radius change), no fingertip-object contact
/// pair (for a friction change), or when a value is out of range (mass <= 0, a radius that would be
/// <= 1 mm, friction < 0).
void ApplyWorldVariation(mjModel* m, const Platform& platform, const WorldVariation& variation);

}  // namespace dexmpc
