#include "dexmpc/core/sphere_cylinder_collision.h"

#include <atomic>
#include <cmath>
#include <stdexcept>

namespace dexmpc {
namespace {

mjfCollision& TableEntry() { return mjCOLLISIONFUNC[mjGEOM_SPHERE][mjGEOM_CYLINDER]; }

// the registered models (null: a free slot), read by every thread that collides; slots at and
// beyond `used` have never been taken, so the dispatcher stops there
std::atomic<const mjModel*> analytic_models[kMaxAnalyticModels];
std::atomic<int> used{0};
mjfCollision mujoco_entry = nullptr;  // the entry the dispatcher replaced; written once

int Dispatch(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const int n = used.load(std::memory_order_acquire);
  for (int i = 0; i < n; ++i) {
    if (analytic_models[i].load(std::memory_order_relaxed) == m) return CollideSphereCylinder(m, d, con, g1, g2, margin);
  }
  return mujoco_entry(m, d, con, g1, g2, margin);
}

void InstallDispatcher() {
  static const bool installed = [] {
    mujoco_entry = TableEntry();
    TableEntry() = &Dispatch;
    return true;
  }();
  (void)installed;
}

}  // namespace

void SetSphereCylinderCollider(const mjModel* m, SphereCylinderCollider collider) {
  if (!m) return;
  const bool analytic = collider == SphereCylinderCollider::kAnalytic;
  if (analytic) InstallDispatcher();
  const int n = used.load(std::memory_order_acquire);
  if (!analytic) {
    // every slot that holds m (two threads registering m at once may both have taken one)
    for (int i = 0; i < n; ++i) {
      const mjModel* registered = m;
      analytic_models[i].compare_exchange_strong(registered, nullptr);
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    if (analytic_models[i].load() == m) return;  // registered already
  }
  for (int i = 0; i < kMaxAnalyticModels; ++i) {
    const mjModel* free_slot = nullptr;
    if (!analytic_models[i].compare_exchange_strong(free_slot, m)) continue;
    int seen = used.load();
    while (seen < i + 1 && !used.compare_exchange_weak(seen, i + 1)) {
    }
    return;
  }
  throw std::length_error("SetSphereCylinderCollider: more than kMaxAnalyticModels models at once");
}

SphereCylinderCollider SphereCylinderColliderOf(const mjModel* m) {
  const int n = used.load(std::memory_order_acquire);
  for (int i = 0; i < n; ++i) {
    if (analytic_models[i].load() == m) return SphereCylinderCollider::kAnalytic;
  }
  return SphereCylinderCollider::kMuJoCo;
}

int CollideSphereCylinder(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const mjtNum* center = d->geom_xpos + 3 * g1;
  const mjtNum sphere_radius = m->geom_size[3 * g1];
  const mjtNum* origin = d->geom_xpos + 3 * g2;
  const mjtNum* rot = d->geom_xmat + 9 * g2;  // row-major; its columns are the cylinder's axes
  const mjtNum radius = m->geom_size[3 * g2];
  const mjtNum half_height = m->geom_size[3 * g2 + 1];

  // the sphere's centre in the cylinder's frame: q = rotᵀ (center - origin)
  const mjtNum w[3] = {center[0] - origin[0], center[1] - origin[1], center[2] - origin[2]};
  mjtNum q[3];
  mju_mulMatTVec(q, rot, w, 3, 3);
  const mjtNum rho = std::hypot(q[0], q[1]);
  // on the axis every radial direction is nearest: take the local x axis
  const mjtNum radial_x = rho > mjMINVAL ? q[0] / rho : 1;
  const mjtNum radial_y = rho > mjMINVAL ? q[1] / rho : 0;
  const mjtNum axial_sign = q[2] >= 0 ? 1 : -1;

  // signed distances of the centre beyond the side's surface and beyond the cap's plane
  const mjtNum beyond_side = rho - radius;
  const mjtNum beyond_cap = std::abs(q[2]) - half_height;

  // the outward normal at the surface point nearest the centre (local), and the signed distance
  // of the centre from the surface (negative inside)
  mjtNum normal[3];
  mjtNum distance;
  if (beyond_side > 0 && beyond_cap > 0) {
    // past both: the nearest point is on the rim
    distance = std::hypot(beyond_side, beyond_cap);
    normal[0] = radial_x * beyond_side / distance;
    normal[1] = radial_y * beyond_side / distance;
    normal[2] = axial_sign * beyond_cap / distance;
  } else if (beyond_side > beyond_cap) {
    // beside the side, or inside and nearer the side than the cap
    distance = beyond_side;
    normal[0] = radial_x;
    normal[1] = radial_y;
    normal[2] = 0;
  } else {
    distance = beyond_cap;
    normal[0] = 0;
    normal[1] = 0;
    normal[2] = axial_sign;
  }

  const mjtNum dist = distance - sphere_radius;
  if (dist > margin) return 0;

  // MuJoCo's normal points from geom 1 (the sphere) into geom 2: minus the outward one, in world
  mjtNum outward[3];
  mju_mulMatVec(outward, rot, normal, 3, 3);
  con->dist = dist;
  for (int i = 0; i < 3; ++i) {
    con->frame[i] = -outward[i];
    con->frame[3 + i] = 0;
    // midway between the sphere's surface point and the cylinder's
    con->pos[i] = center[i] - outward[i] * (sphere_radius + dist / 2);
  }
  return 1;
}

}  // namespace dexmpc
