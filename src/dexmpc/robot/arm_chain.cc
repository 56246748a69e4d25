#include "dexmpc/robot/arm_chain.h"

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"

namespace dexmpc {
namespace {

Eigen::Matrix3d QuatToMatrix(const mjtNum* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix(); }

}  // namespace

ArmChain ReadArmChain(const mjModel* m, const ModelArm& arm, const std::string& path) {
  ArmChain chain;
  chain.arm = arm;
  if (!arm.turntable_on_base) {
    throw InputError(path, "<body name=\"" + arm.name + "_turntable\">", "must be a child of " + arm.name + "_base");
  }
  if (arm.tip_marker < 0) throw InputError(path, "<site name=\"" + arm.name + "_tip_marker\">", "not found");
  chain.base_pos = Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * arm.base_body);
  chain.base_rot = QuatToMatrix(m->body_quat + 4 * arm.base_body);
  const std::array<int, kArmJoints> bodies = {arm.turntable_body, m->body_parentid[arm.shin_body], arm.shin_body};
  for (int k = 0; k < kArmJoints; ++k) {
    const int body = bodies[k], joint = arm.joint[k];
    if (m->body_jntnum[body] != 1) {
      throw InputError(path, "<body name=\"" + std::string(mj_id2name(m, mjOBJ_BODY, body)) + "\">", "must have one joint");
    }
    ArmChainLink& link = chain.link[k];
    link.pos = Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * body);
    link.rot = QuatToMatrix(m->body_quat + 4 * body);
    link.axis = Eigen::Map<const Eigen::Vector3d>(m->jnt_axis + 3 * joint).normalized();
    link.anchor = Eigen::Map<const Eigen::Vector3d>(m->jnt_pos + 3 * joint);
  }
  chain.tip = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * arm.tip_site);
  chain.tip_marker = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * arm.tip_marker);
  return chain;
}

std::vector<ArmChain> ReadArmChains(const mjModel* m, const Platform& platform) {
  std::vector<ArmChain> chains;
  for (const ModelArm& arm : platform.arms()) chains.push_back(ReadArmChain(m, arm, platform.path()));
  return chains;
}

}  // namespace dexmpc
