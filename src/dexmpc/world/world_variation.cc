#include "dexmpc/world/world_variation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <string>
#include <vector>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/object_radius.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {
namespace {

// A solid cylinder's principal inertia (x, y about a diameter; z about the axis).
void CylinderInertia(double mass, double radius, double half_height, double out[3]) {
  const double h = 2 * half_height;
  out[0] = out[1] = mass * (3 * radius * radius + h * h) / 12;
  out[2] = mass * radius * radius / 2;
}

void VaryObject(mjModel* m, const Platform& platform, const WorldVariation& v) {
  const std::string& path = platform.path();
  const ObjectRadius shape(m, platform.RequireObject("a mass or radius change").body, path);
  const int body = shape.body();
  const double radius = shape.radius(), half_height = m->geom_size[3 * shape.main_cylinder() + 1];
  const double mass = m->body_mass[body];
  const double new_mass = std::isnan(v.object_mass) ? mass : v.object_mass;
  if (!(new_mass > 0)) throw InputError(path, "<body name=\"object\">", "a varied mass must be positive");
  if (shape.smallest_radius() + v.object_radius_delta <= kMinObjectRadius) {
    throw InputError(path, "<body name=\"object\">",
                     "a radius change of " + std::to_string(v.object_radius_delta) + " m leaves a geom under 1 mm");
  }
  shape.Apply(m, v.object_radius_delta);
  // scale the model's inertia by the ratio of the solid cylinders', so an inertia that is not a
  // cylinder's keeps its shape
  double before[3], after[3];
  CylinderInertia(mass, radius, half_height, before);
  CylinderInertia(new_mass, radius + v.object_radius_delta, half_height, after);
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * body + k] *= after[k] / before[k];
  m->body_mass[body] = new_mass;
}

void VaryFriction(mjModel* m, const Platform& platform, double friction) {
  const std::string& path = platform.path();
  if (!(friction >= 0)) throw InputError(path, "fingertip friction", "must be >= 0");
  const int object = platform.RequireObject("a friction change").body;
  const auto on_object = [&](int geom) { return m->geom_bodyid[geom] == object; };
  const std::vector<ModelArm>& arms = platform.arms();
  const auto is_fingertip = [&](int geom) {
    return std::any_of(arms.begin(), arms.end(), [&](const ModelArm& arm) { return arm.tip_geom == geom; });
  };
  int pairs = 0;
  for (int p = 0; p < m->npair; ++p) {
    const int a = m->pair_geom1[p], b = m->pair_geom2[p];
    if (!(is_fingertip(a) && on_object(b)) && !(is_fingertip(b) && on_object(a))) continue;
    m->pair_friction[5 * p] = m->pair_friction[5 * p + 1] = friction;
    ++pairs;
  }
  if (pairs == 0) throw InputError(path, "<contact>", "no <pair> of a fingertip geom (arm{i}_tip) and the object to vary");
}

}  // namespace

void ApplyWorldVariation(mjModel* m, const Platform& platform, const WorldVariation& v) {
  if (v.empty()) return;
  if (!std::isnan(v.object_mass) || v.object_radius_delta != 0) VaryObject(m, platform, v);
  if (!std::isnan(v.fingertip_friction)) VaryFriction(m, platform, v.fingertip_friction);
  DataPtr d = MakeData(m);
  mj_setConst(m, d.get());
}

ArmDynamics ReadArmDynamics(const mjModel* m, const ModelArm& arm) {
  ArmDynamics a;
  for (int k = 0; k < kArmJoints; ++k) {
    const int b = arm.body[k];
    a.mass[k] = m->body_mass[b];
    a.com[k] = Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * b);
    a.inertia[k] = Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b);
    const int dof = arm.dof_adr[k];
    a.armature[k] = m->dof_armature[dof];
    a.damping[k] = m->dof_damping[dof];
    a.frictionloss[k] = m->dof_frictionloss[dof];
  }
  if (arm.crank_numeric >= 0) a.crank_moment = m->numeric_data[m->numeric_adr[arm.crank_numeric]];
  return a;
}

void WriteArmDynamics(mjModel* m, const ModelArm& arm, const ArmDynamics& a, const std::string& path) {
  const std::string element = "arm " + arm.name + " dynamics";
  for (int k = 0; k < kArmJoints; ++k) {
    if (!(a.mass[k] > 0) || !(a.inertia[k].minCoeff() > 0)) throw InputError(path, element, "a body's mass and inertia must be positive");
    if (!(a.armature[k] >= 0 && a.damping[k] >= 0 && a.frictionloss[k] >= 0)) {
      throw InputError(path, element, "armature, damping and friction must be >= 0");
    }
  }
  if (a.crank_moment != 0 && arm.crank_numeric < 0) throw InputError(path, element, "a crank moment needs the model's crank numeric");
  for (int k = 0; k < kArmJoints; ++k) {
    const int b = arm.body[k];
    m->body_mass[b] = a.mass[k];
    Eigen::Map<Eigen::Vector3d>(m->body_ipos + 3 * b) = a.com[k];
    Eigen::Map<Eigen::Vector3d>(m->body_inertia + 3 * b) = a.inertia[k];
    // MuJoCo ignores the centre of a body compiled with it at its origin (body_sameframe)
    if (!a.com[k].isZero()) m->body_sameframe[b] = 0;
    const int dof = arm.dof_adr[k];
    m->dof_armature[dof] = a.armature[k];
    m->dof_damping[dof] = a.damping[k];
    m->dof_frictionloss[dof] = a.frictionloss[k];
  }
  if (arm.crank_numeric >= 0) m->numeric_data[m->numeric_adr[arm.crank_numeric]] = a.crank_moment;
  DataPtr d = MakeData(m);
  mj_setConst(m, d.get());
}

ArmDynamics VaryArmDynamics(const ArmDynamics& nominal, const ArmDynamicsErrors& e) {
  ArmDynamics a = nominal;
  for (int k = 0; k < kArmJoints; ++k) {
    a.mass[k] *= 1 + e.mass[k];
    a.com[k] *= 1 + e.com[k];
    a.inertia[k] *= (1 + e.mass[k]) * (1 + e.inertia[k]);
    a.armature[k] *= 1 + e.armature[k];
    a.damping[k] *= 1 + e.damping[k];
    a.frictionloss[k] *= 1 + e.frictionloss[k];
  }
  a.crank_moment *= 1 + e.crank_moment;
  return a;
}

JointArray CrankGravity(const mjModel* m, const mjData* d, const ModelArm& arm) {
  JointArray force{};
  if (arm.crank_numeric < 0) return force;
  const double moment = m->numeric_data[m->numeric_adr[arm.crank_numeric]];
  // the crank's first moment in the world frame: along the shin's x axis
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> shin(d->xmat + 9 * arm.shin_body);
  const Eigen::Vector3d first_moment = moment * shin.col(0);
  const Eigen::Vector3d gravity(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  // every joint of the arm turns the crank about its axis: Q_j = z_j . (moment x g)
  const Eigen::Vector3d torque = first_moment.cross(gravity);
  for (int j = 0; j < kArmJoints; ++j) {
    force[j] = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * arm.joint[j]).dot(torque);
  }
  return force;
}

}  // namespace dexmpc
