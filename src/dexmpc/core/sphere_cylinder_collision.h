// An exact, closed-form sphere-cylinder collision for MuJoCo 2.2.2.
//
// MuJoCo 2.2.2 collides a sphere with a cylinder through libccd's MPR, a general iterative method
// for convex shapes whose penetration is taken along the line through the shapes' centres, not
// between their nearest points. On the lift's grasps (each fingertip against the object's lip)
// its depth is up to 0.9 mm and its normal up to 11 degrees off, and its finite differences are
// mostly noise even at tolerance 1e-12. The nearest points of a sphere and a cylinder have a
// closed form (side, cap or rim), which this computes to rounding error; the planner's
// derivatives with it are 1.3x cheaper and do not depend on the nudge.
//
// dexmpc's runs install it for every model (PlantOptions::sphere_cylinder, "analytic"; `--sphere-
// cylinder mujoco` keeps MPR); a program of its own that does neither gets MuJoCo's entry.
//
// MuJoCo looks collision functions up in its global table mjCOLLISIONFUNC, so
// UseSphereCylinderCollider applies to every model in the process; switching while another
// thread is stepping a model is a data race: choose before the planner and the world start.
// A single model (the planner's, not the world's) takes the closed form through
// AnalyticSphereCylinderFor: while the table holds MuJoCo's entry, a dispatcher in front of it
// sends the registered models to CollideSphereCylinder and every other model to MPR.
#pragma once

#include <mujoco/mujoco.h>

namespace dexmpc {

enum class SphereCylinderCollider {
  kMuJoCo,    // the engine's own entry (libccd MPR in 2.2.2)
  kAnalytic,  // CollideSphereCylinder
};

// Sets the sphere-cylinder entry of MuJoCo's collision table; returns the one it replaced.
SphereCylinderCollider UseSphereCylinderCollider(SphereCylinderCollider collider);

// The collider now in the table.
SphereCylinderCollider CurrentSphereCylinderCollider();

// Registers m (true) to collide spheres with cylinders in closed form whatever the table's
// choice, or unregisters it (false). The first call installs the dispatcher in the table, so make
// it, like UseSphereCylinderCollider, before other threads step models; unregister a model
// before it is freed. At most kMaxAnalyticModels models at once; throws std::length_error beyond.
inline constexpr int kMaxAnalyticModels = 64;
void AnalyticSphereCylinderFor(const mjModel* m, bool analytic);

// An mjfCollision for geom g1 (a sphere) against geom g2 (a cylinder): writes at most one
// contact to con when the surfaces are closer than margin (negative dist: penetration), with
// MuJoCo's conventions: the normal (con->frame[0..2]) points from the sphere to the cylinder, the
// position is midway between the surfaces, the tangent hint (frame[3..5]) is zero. Returns the
// number of contacts written.
int CollideSphereCylinder(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);

}  // namespace dexmpc
