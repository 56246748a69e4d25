/// \file
/// An exact, closed-form sphere-cylinder collision for MuJoCo 2.2.2.
///
/// MuJoCo 2.2.2 collides a sphere with a cylinder through libccd's MPR, a general iterative method
/// for convex shapes whose penetration is taken along the line through the shapes' centres, not
/// between their nearest points. On the lift's grasps (each fingertip against the object's lip)
/// its depth is up to 0.9 mm and its normal up to 11 degrees off, and its finite differences are
/// mostly noise even at tolerance 1e-12. The nearest points of a sphere and a cylinder have a
/// closed form (side, cap or rim), which this computes to rounding error; the planner's
/// derivatives with it are 1.3x cheaper and do not depend on the nudge.
///
/// The collider is a property of each model. dexmpc's loaders register theirs where they make
/// it (core/model.h: LoadModel takes the collider, kAnalytic by default, and CopyModel gives the
/// copy its source's); a model freed through ModelPtr is unregistered. A model that dexmpc did
/// not register (a program of its own that calls mj_loadXML) collides with MuJoCo's entry.
///
/// MuJoCo 2.2.2 looks collision functions up in its global table mjCOLLISIONFUNC, so the first
/// registration puts a dispatcher in the table's sphere-cylinder entry, once for the process: it
/// sends each registered model to CollideSphereCylinder and every other model to the entry it
/// replaced. Registering or unregistering a model is safe while other threads step other models;
/// a model's own collider is set before any thread steps it.
#pragma once

#include <mujoco/mujoco.h>

namespace dexmpc {

enum class SphereCylinderCollider {
  kMuJoCo,    ///< the engine's own entry (libccd MPR in 2.2.2)
  kAnalytic,  ///< CollideSphereCylinder
};

/// Sets model m's collider: kAnalytic registers m, kMuJoCo unregisters it. At most
/// kMaxAnalyticModels models are registered at once; throws std::length_error beyond.
inline constexpr int kMaxAnalyticModels = 256;
void SetSphereCylinderCollider(const mjModel* m, SphereCylinderCollider collider);

/// Model m's collider: kAnalytic while it is registered.
SphereCylinderCollider SphereCylinderColliderOf(const mjModel* m);

/// An mjfCollision for geom g1 (a sphere) against geom g2 (a cylinder): writes at most one
/// contact to con when the surfaces are closer than margin (negative dist: penetration), with
/// MuJoCo's conventions: the normal (con->frame[0..2]) points from the sphere to the cylinder, the
/// position is midway between the surfaces, the tangent hint (frame[3..5]) is zero. Returns the
/// number of contacts written.
int CollideSphereCylinder(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);

}  // namespace dexmpc
