#include "dexmpc/robot/arm_gravity.h"

#include <Eigen/Geometry>

#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

// The thigh's and the shin's bodies: those of the arm's second and third joints.
std::array<int, 2> LinkBodies(const mjModel* m, const ModelArm& arm) {
  return {m->dof_bodyid[arm.dof_adr[1]], m->dof_bodyid[arm.dof_adr[2]]};
}

}  // namespace

void ComputeArmGravityRegressor(const mjModel* m, const mjData* d, const ModelArm& arm, double* jacobian,
                                ArmGravityRegressor* y) {
  // a moment h (world frame) at a body held against gravity g: the body's rotation Jacobian
  // times h x (-g)
  const Eigen::Vector3d up = -Eigen::Map<const Eigen::Vector3d>(m->opt.gravity);
  const std::array<int, 2> bodies = LinkBodies(m, arm);
  for (int b = 0; b < 2; ++b) {
    mj_jacBody(m, d, nullptr, jacobian, bodies[b]);
    // xmat is row-major: the map is its transpose, whose rows are the body's axes
    const Eigen::Map<const Eigen::Matrix3d> rotation(d->xmat + 9 * bodies[b]);
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d h = rotation.row(axis == 0 ? 0 : 2).transpose();  // body x or z, world frame
      const Eigen::Vector3d moment = h.cross(up);
      for (int j = 0; j < kArmJoints; ++j) {
        double t = 0;
        for (int k = 0; k < 3; ++k) t += jacobian[k * m->nv + arm.dof_adr[j]] * moment[k];
        (*y)(j, 2 * b + axis) = t;
      }
    }
  }
}

void AddArmGravityMoments(mjModel* m, const ModelArm& arm, const ArmGravityMoments& moments, const std::string& path) {
  const std::array<int, 2> bodies = LinkBodies(m, arm);
  for (int b = 0; b < 2; ++b) {
    const double mass = m->body_mass[bodies[b]];
    if (!(mass > 0)) {
      throw InputError(path, "<body name=\"" + std::string(mj_id2name(m, mjOBJ_BODY, bodies[b])) + "\">",
                       "has no mass to carry the arm's gravity moments");
    }
    m->body_ipos[3 * bodies[b] + 0] += moments[2 * b] / mass;
    m->body_ipos[3 * bodies[b] + 2] += moments[2 * b + 1] / mass;
    // MuJoCo skips body_ipos for a body compiled with its centre of mass at its origin
    // (body_sameframe), and places the geoms and sites compiled at the centre of mass there
    // (sameframe 2): both now come from their positions in the body's frame
    m->body_sameframe[bodies[b]] = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == bodies[b] && m->geom_sameframe[g] == 2) m->geom_sameframe[g] = 0;
    }
    for (int s = 0; s < m->nsite; ++s) {
      if (m->site_bodyid[s] == bodies[b] && m->site_sameframe[s] == 2) m->site_sameframe[s] = 0;
    }
  }
}

}  // namespace dexmpc
