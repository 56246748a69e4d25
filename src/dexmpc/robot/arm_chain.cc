#include "dexmpc/robot/arm_chain.h"

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"

namespace dexmpc {
namespace {

constexpr std::array<const char*, kArmJoints> kBodies = {"turntable", "thigh", "shin"};
constexpr std::array<const char*, kArmJoints> kJoints = {"yaw", "thigh", "shin"};

Eigen::Matrix3d QuatToMatrix(const mjtNum* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix(); }

}  // namespace

int CountArms(const mjModel* m) {
  int n = 0;
  while (mj_name2id(m, mjOBJ_JOINT, ("arm" + std::to_string(n) + "_yaw").c_str()) >= 0) ++n;
  return n;
}

ArmChain ReadArmChain(const mjModel* m, int arm, const std::string& path) {
  ArmChain chain;
  chain.name = "arm" + std::to_string(arm);
  const std::string prefix = chain.name + "_";
  const int base = RequireId(m, mjOBJ_BODY, prefix + "base", path);
  const int mocap = m->body_mocapid[base];
  if (mocap < 0) throw InputError(path, "<body name=\"" + prefix + "base\">", "must be a mocap body");
  chain.base_pos = Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * base);
  chain.base_rot = QuatToMatrix(m->body_quat + 4 * base);
  int parent = base;
  for (int k = 0; k < kArmJoints; ++k) {
    const std::string body_name = prefix + kBodies[k];
    const int body = RequireId(m, mjOBJ_BODY, body_name, path);
    if (m->body_parentid[body] != parent) {
      throw InputError(path, "<body name=\"" + body_name + "\">",
                       std::string("must be a child of ") + mj_id2name(m, mjOBJ_BODY, parent));
    }
    const std::string joint_name = prefix + kJoints[k];
    const int joint = RequireId(m, mjOBJ_JOINT, joint_name, path);
    if (m->jnt_type[joint] != mjJNT_HINGE || m->jnt_bodyid[joint] != body || m->body_jntnum[body] != 1) {
      throw InputError(path, "<joint name=\"" + joint_name + "\">", "must be the only joint of " + body_name + ", a hinge");
    }
    ArmChainLink& link = chain.link[k];
    link.pos = Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * body);
    link.rot = QuatToMatrix(m->body_quat + 4 * body);
    link.axis = Eigen::Map<const Eigen::Vector3d>(m->jnt_axis + 3 * joint).normalized();
    link.anchor = Eigen::Map<const Eigen::Vector3d>(m->jnt_pos + 3 * joint);
    chain.qpos_adr[k] = m->jnt_qposadr[joint];
    chain.dof_adr[k] = m->jnt_dofadr[joint];
    parent = body;
  }
  for (const char* name : {"tip", "tip_marker"}) {
    const std::string site_name = prefix + name;
    const int site = RequireId(m, mjOBJ_SITE, site_name, path);
    if (m->site_bodyid[site] != parent) {
      throw InputError(path, "<site name=\"" + site_name + "\">", "must be on " + prefix + "shin");
    }
    (std::string(name) == "tip" ? chain.tip : chain.tip_marker) = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * site);
  }
  return chain;
}

}  // namespace dexmpc
