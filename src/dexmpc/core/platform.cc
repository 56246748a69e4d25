#include "dexmpc/core/platform.h"

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"

namespace dexmpc {
namespace {

constexpr std::array<const char*, kArmJoints> kJointSuffixes = {"yaw", "thigh", "shin"};
constexpr std::array<const char*, kArmJoints> kBodySuffixes = {"turntable", "thigh", "shin"};

std::string Element(const char* type, const std::string& name) { return std::string("<") + type + " name=\"" + name + "\">"; }

int OptionalId(const mjModel* m, mjtObj type, const std::string& name) { return mj_name2id(m, type, name.c_str()); }

PhantomModel ReadKind(const mjModel* m, const std::string& arm, const std::string& path) {
  const std::string name = "phantom:" + arm;
  const int id = OptionalId(m, mjOBJ_TEXT, name);
  if (id < 0) return PhantomModel::kPremium10;
  const std::string data(m->text_data + m->text_adr[id], std::max(0, m->text_size[id] - 1));
  const std::optional<PhantomModel> kind = ParsePhantomModel(data);
  if (!kind) throw InputError(path, Element("text", name), "unknown Phantom model \"" + data + "\" (known: premium_1.0, premium_1.5)");
  return *kind;
}

// The number k of a name prefix{k}, or -1.
int NumberAfter(const char* name, std::string_view prefix) {
  const std::string_view s(name ? name : "");
  if (s.size() <= prefix.size() || s.substr(0, prefix.size()) != prefix) return -1;
  const std::string_view digits = s.substr(prefix.size());
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return -1;
  return std::atoi(std::string(digits).c_str());
}

// Sites prefix0, prefix1, ... as long as they exist, each on `body`; a site prefix{k} beyond the
// first gap is an error, not a marker silently left out.
std::vector<int> MarkerSites(const mjModel* m, const std::string& prefix, int body, const std::string& path) {
  std::vector<int> sites;
  for (int k = 0;; ++k) {
    const std::string name = prefix + std::to_string(k);
    const int site = OptionalId(m, mjOBJ_SITE, name);
    if (site < 0) break;
    if (m->site_bodyid[site] != body) {
      throw InputError(path, Element("site", name), std::string("must be on body '") + mj_id2name(m, mjOBJ_BODY, body) + "'");
    }
    sites.push_back(site);
  }
  for (int s = 0; s < m->nsite; ++s) {
    const char* name = mj_id2name(m, mjOBJ_SITE, s);
    if (NumberAfter(name, prefix) >= static_cast<int>(sites.size())) {
      throw InputError(path, Element("site", name),
                       "markers are numbered from 0 without gaps, and " + prefix + std::to_string(sites.size()) + " is missing");
    }
  }
  return sites;
}

ModelArm ReadArm(const mjModel* m, int index, const std::string& path) {
  ModelArm arm;
  arm.index = index;
  arm.name = "arm" + std::to_string(index);
  arm.phantom = ReadKind(m, arm.name, path);
  const std::string prefix = arm.name + "_";

  arm.base_body = RequireId(m, mjOBJ_BODY, prefix + "base", path);
  arm.base_mocap = m->body_mocapid[arm.base_body];
  if (arm.base_mocap < 0) throw InputError(path, Element("body", prefix + "base"), "must be a mocap body");

  int parent = -1;
  for (int j = 0; j < kArmJoints; ++j) {
    const std::string body_name = prefix + kBodySuffixes[j];
    const int body = RequireId(m, mjOBJ_BODY, body_name, path);
    if (j == 0) {
      const int root = m->body_parentid[body];
      if (root != 0 && root != arm.base_body) {
        throw InputError(path, Element("body", body_name), "must be a child of the world body or of " + prefix + "base");
      }
      arm.turntable_body = body;
      arm.turntable_on_base = root == arm.base_body;
    } else if (m->body_parentid[body] != parent) {
      throw InputError(path, Element("body", body_name), std::string("must be a child of ") + mj_id2name(m, mjOBJ_BODY, parent));
    }
    parent = body;
    arm.body[j] = body;

    const std::string joint_name = prefix + kJointSuffixes[j];
    const int joint = RequireId(m, mjOBJ_JOINT, joint_name, path);
    if (m->jnt_type[joint] != mjJNT_HINGE || m->jnt_bodyid[joint] != body) {
      throw InputError(path, Element("joint", joint_name), "must be a hinge of " + body_name);
    }
    arm.joint[j] = joint;
    arm.qpos_adr[j] = m->jnt_qposadr[joint];
    arm.dof_adr[j] = m->jnt_dofadr[joint];

    const int motor = OptionalId(m, mjOBJ_ACTUATOR, joint_name);
    if (motor < 0) throw InputError(path, Element("motor", joint_name), "not found: every arm joint needs a motor of its name");
    if (m->actuator_trntype[motor] != mjTRN_JOINT || m->actuator_trnid[2 * motor] != joint) {
      throw InputError(path, Element("motor", joint_name), "must drive joint " + joint_name);
    }
    arm.actuator[j] = motor;
  }
  arm.shin_body = parent;

  arm.tip_site = RequireId(m, mjOBJ_SITE, prefix + "tip", path);
  arm.tip_marker = OptionalId(m, mjOBJ_SITE, prefix + "tip_marker");
  for (const int site : {arm.tip_site, arm.tip_marker}) {
    if (site >= 0 && m->site_bodyid[site] != arm.shin_body) {
      throw InputError(path, Element("site", mj_id2name(m, mjOBJ_SITE, site)), "must be on " + prefix + "shin");
    }
  }
  arm.tip_geom = OptionalId(m, mjOBJ_GEOM, prefix + "tip");
  const std::string crank = "phantom:" + prefix + "crank_moment";
  arm.crank_numeric = OptionalId(m, mjOBJ_NUMERIC, crank);
  if (arm.crank_numeric >= 0 && m->numeric_size[arm.crank_numeric] != 1) {
    throw InputError(path, Element("numeric", crank), "must hold one number (kg m)");
  }
  arm.base_markers = MarkerSites(m, prefix + "base_marker", arm.base_body, path);
  return arm;
}

// The index of a joint named arm{k}_yaw, or -1.
int YawJointIndex(const char* name) {
  const std::string_view s(name);
  if (s.size() < 8 || s.substr(0, 3) != "arm" || s.substr(s.size() - 4) != "_yaw") return -1;
  const std::string_view digits = s.substr(3, s.size() - 7);
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return -1;
  return std::atoi(std::string(digits).c_str());
}

std::string ArmJointName(int arm, int j) { return "arm" + std::to_string(arm) + "_" + kJointSuffixes.at(j); }

int CountArms(const mjModel* m) {
  int n = 0;
  while (OptionalId(m, mjOBJ_JOINT, ArmJointName(n, 0)) >= 0) ++n;
  return n;
}

std::vector<ModelArm> FindArms(const mjModel* m, const std::string& path) {
  std::vector<ModelArm> arms;
  for (int i = 0; i < CountArms(m); ++i) arms.push_back(ReadArm(m, i, path));
  for (int j = 0; j < m->njnt; ++j) {
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    if (name && YawJointIndex(name) >= static_cast<int>(arms.size())) {
      throw InputError(path, Element("joint", name),
                       "arms are numbered from 0 without gaps, and arm" + std::to_string(arms.size()) + "_yaw is missing");
    }
  }
  return arms;
}

std::optional<ModelObject> FindObject(const mjModel* m, const std::string& path) {
  const int body = OptionalId(m, mjOBJ_BODY, "object");
  if (body < 0) return std::nullopt;
  ModelObject object;
  object.body = body;
  object.joint = OptionalId(m, mjOBJ_JOINT, "object");
  if (object.joint < 0 || m->jnt_type[object.joint] != mjJNT_FREE || m->jnt_bodyid[object.joint] != body) {
    throw InputError(path, Element("joint", "object"), "the body \"object\" needs a free joint of that name");
  }
  object.qpos_adr = m->jnt_qposadr[object.joint];
  object.dof_adr = m->jnt_dofadr[object.joint];
  object.markers = MarkerSites(m, "object_marker", body, path);
  object.center_site = OptionalId(m, mjOBJ_SITE, "object_center");
  if (object.center_site >= 0 && m->site_bodyid[object.center_site] != body) {
    throw InputError(path, Element("site", "object_center"), "must be on body 'object'");
  }
  object.radius = ObjectRadius::Find(m, body);
  return object;
}

}  // namespace

Platform::Platform(const mjModel* m, std::string path)
    : path_(std::move(path)), arms_(FindArms(m, path_)), object_(FindObject(m, path_)) {
  target_body_ = OptionalId(m, mjOBJ_BODY, "target");
  if (target_body_ >= 0) {
    target_mocap_ = m->body_mocapid[target_body_];
    if (target_mocap_ < 0) throw InputError(path_, Element("body", "target"), "must be a mocap body");
  }
}

const std::vector<ModelArm>& Platform::RequireArms(std::string_view who) const {
  if (arms_.empty()) {
    throw InputError(path_, Element("joint", "arm0_yaw"),
                     "not found: " + std::string(who) +
                         " needs arms, and the model has none (arms are named arm0_, arm1_, ...: see core/platform.h)");
  }
  return arms_;
}

const ModelObject& Platform::RequireObject(std::string_view who) const {
  if (!object_) {
    throw InputError(path_, Element("joint", "object"),
                     "not found: " + std::string(who) + " needs the object (a body and free joint \"object\")");
  }
  return *object_;
}

std::vector<int> Platform::TipSites() const {
  std::vector<int> tips;
  for (const ModelArm& arm : arms_) tips.push_back(arm.tip_site);
  return tips;
}

}  // namespace dexmpc
