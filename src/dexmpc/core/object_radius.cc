#include "dexmpc/core/object_radius.h"

#include <algorithm>
#include <cmath>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"

namespace dexmpc {
namespace {

bool IsRound(int type) { return type == mjGEOM_CYLINDER || type == mjGEOM_CAPSULE || type == mjGEOM_SPHERE; }

}  // namespace

ObjectRadius::ObjectRadius(const mjModel* m, int body, const std::string& path) : body_(body) {
  if (body < 0 || body >= m->nbody) throw InputError(path, "body " + std::to_string(body), "not in the model (the object's)");
  double volume = 0;
  for (int g = m->body_geomadr[body_]; g < m->body_geomadr[body_] + m->body_geomnum[body_]; ++g) {
    if (!IsRound(m->geom_type[g])) continue;
    geoms_.push_back(g);
    radii_.push_back(m->geom_size[3 * g]);
    if (m->geom_type[g] != mjGEOM_CYLINDER) continue;
    const double v = m->geom_size[3 * g] * m->geom_size[3 * g] * m->geom_size[3 * g + 1];
    if (v > volume) volume = v, main_cylinder_ = g;
  }
  if (main_cylinder_ < 0) {
    const char* name = mj_id2name(m, mjOBJ_BODY, body);
    throw InputError(path, std::string("<body name=\"") + (name ? name : "?") + "\">", "has no cylinder geom (the object's radius)");
  }
  main_radius_ = m->geom_size[3 * main_cylinder_];
}

std::optional<ObjectRadius> ObjectRadius::Find(const mjModel* m, int body) {
  if (body < 0) return std::nullopt;
  for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; ++g) {
    if (m->geom_type[g] == mjGEOM_CYLINDER) return ObjectRadius(m, body, "");
  }
  return std::nullopt;
}

double ObjectRadius::smallest_radius() const { return *std::min_element(radii_.begin(), radii_.end()); }

void ObjectRadius::Apply(mjModel* m, double change) const {
  for (size_t i = 0; i < geoms_.size(); ++i) {
    const int g = geoms_[i];
    double* size = m->geom_size + 3 * g;
    size[0] = radii_[i] + change;
    if (m->geom_type[g] == mjGEOM_CYLINDER) m->geom_rbound[g] = std::sqrt(size[0] * size[0] + size[1] * size[1]);
    if (m->geom_type[g] == mjGEOM_CAPSULE) m->geom_rbound[g] = size[0] + size[1];
    if (m->geom_type[g] == mjGEOM_SPHERE) m->geom_rbound[g] = size[0];
  }
}

}  // namespace dexmpc
