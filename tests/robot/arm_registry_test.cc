#include "dexmpc/robot/arm_registry.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

const std::string kModels = std::string(DEXMPC_SOURCE_DIR) + "/models/";

// A model of `arms` arms named prefix{i}_..., each a base, three hinges with their motors and a
// fingertip site; `extra` goes into the model's top level.
std::string ArmsXml(int arms, const std::string& prefix = "arm", const std::string& extra = "") {
  std::string bodies, motors;
  for (int i = 0; i < arms; ++i) {
    const std::string p = prefix + std::to_string(i) + "_";
    bodies += "<body name=\"" + p + "base\" mocap=\"true\" pos=\"" + std::to_string(0.2 * i) + " 0 0\">"
              "<body name=\"" + p + "turntable\"><joint name=\"" + p + "yaw\" axis=\"0 0 1\"/>"
              "<geom size=\"0.01\" mass=\"0.1\"/>"
              "<body name=\"" + p + "thigh\" pos=\"0 0 0.16\"><joint name=\"" + p + "thigh\" axis=\"0 -1 0\"/>"
              "<geom size=\"0.01\" mass=\"0.1\"/>"
              "<body name=\"" + p + "shin\" pos=\"0.14 0 0\"><joint name=\"" + p + "shin\" axis=\"0 1 0\"/>"
              "<geom size=\"0.01\" mass=\"0.1\"/><site name=\"" + p + "tip\" pos=\"0.14 0 0.03\"/>"
              "</body></body></body></body>";
    for (const char* j : {"yaw", "thigh", "shin"}) motors += "<motor name=\"" + p + j + "\" joint=\"" + p + j + "\"/>";
  }
  return "<mujoco><worldbody>" + bodies + "</worldbody><actuator>" + motors + "</actuator>" + extra + "</mujoco>";
}

class ArmRegistryTest : public ::testing::Test {
 protected:
  // Loads xml (written to a file of the test's own) and returns FindArms' error, or "".
  std::string ErrorOf(const std::string& xml) {
    const std::string path = testing::TestTempPath("arm_registry", ".xml").string();
    std::ofstream(path) << xml;
    model_ = LoadModel(path);
    try {
      FindArms(model_.get(), "arms.xml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  ModelPtr model_;
};

TEST_F(ArmRegistryTest, FindsThePlatformsArmsTheirAddressesAndKinds) {
  const ModelPtr m = LoadModel(kModels + "phantom/planning.xml");
  const std::vector<ModelArm> arms = FindArms(m.get(), "planning.xml");
  ASSERT_EQ(arms.size(), 4u);
  EXPECT_EQ(CountArms(m.get()), 4);
  for (const ModelArm& arm : arms) {
    EXPECT_EQ(arm.name, "arm" + std::to_string(arm.index));
    EXPECT_EQ(arm.phantom, arm.index == 3 ? PhantomModel::kPremium15 : PhantomModel::kPremium10) << arm.name;
    for (int j = 0; j < kArmJoints; ++j) {
      EXPECT_EQ(mj_id2name(m.get(), mjOBJ_JOINT, arm.joint[j]), ArmJointName(arm.index, j));
      EXPECT_EQ(m->jnt_qposadr[arm.joint[j]], arm.qpos_adr[j]);
      EXPECT_EQ(m->actuator_trnid[2 * arm.actuator[j]], arm.joint[j]);
    }
    EXPECT_EQ(m->body_mocapid[arm.base_body], arm.base_mocap);
    EXPECT_TRUE(arm.turntable_on_base);
    EXPECT_EQ(m->site_bodyid[arm.tip_site], arm.shin_body);
    EXPECT_GE(arm.tip_marker, 0);
    EXPECT_EQ(m->geom_type[arm.tip_geom], mjGEOM_SPHERE);
  }
  const ModelPtr three = LoadModel(kModels + "phantom3/world.xml");
  EXPECT_EQ(FindArms(three.get(), "world.xml").size(), 3u);
}

TEST_F(ArmRegistryTest, AnyNumberOfArmsWithoutTheOptionalElements) {
  EXPECT_EQ(ErrorOf(ArmsXml(6)), "");
  const std::vector<ModelArm> arms = FindArms(model_.get(), "arms.xml");
  ASSERT_EQ(arms.size(), 6u);
  EXPECT_EQ(arms[5].tip_marker, -1);
  EXPECT_EQ(arms[5].tip_geom, -1);
  EXPECT_EQ(arms[5].actuator[2], 17);
  EXPECT_EQ(arms[5].phantom, PhantomModel::kPremium10);  // no phantom:arm5 text
}

TEST_F(ArmRegistryTest, ArmsNamedOtherwiseAreNoArms) {
  const std::string e = ErrorOf(ArmsXml(2, "finger"));
  EXPECT_NE(e.find("arms.xml: <joint name=\"arm0_yaw\">: not found: the model has no arm"), std::string::npos) << e;
  EXPECT_EQ(CountArms(model_.get()), 0);
}

TEST_F(ArmRegistryTest, AMissingMotorIsNamed) {
  std::string xml = ArmsXml(2);
  const std::string motor = "<motor name=\"arm1_shin\" joint=\"arm1_shin\"/>";
  xml.erase(xml.find(motor), motor.size());
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("arms.xml: <motor name=\"arm1_shin\">: not found"), std::string::npos) << e;
}

TEST_F(ArmRegistryTest, AMotorOnAnotherJointIsNamed) {
  std::string xml = ArmsXml(1);
  const std::string motor = "<motor name=\"arm0_thigh\" joint=\"arm0_thigh\"/>";
  xml.replace(xml.find(motor), motor.size(), "<motor name=\"arm0_thigh\" joint=\"arm0_shin\"/>");
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("<motor name=\"arm0_thigh\">: must drive joint arm0_thigh"), std::string::npos) << e;
}

TEST_F(ArmRegistryTest, ArmsNumberedWithAGapAreRefused) {
  // arm0 and arm1, then arm1 renamed arm2: arm2 would silently be left out
  std::string xml = ArmsXml(2);
  for (size_t at; (at = xml.find("arm1_")) != std::string::npos;) xml.replace(at, 5, "arm2_");
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("<joint name=\"arm2_yaw\">: arms are numbered from 0 without gaps, and arm1_yaw is missing"),
            std::string::npos)
      << e;
}

TEST_F(ArmRegistryTest, AnUnknownPhantomModelIsNamed) {
  const std::string e = ErrorOf(ArmsXml(1, "arm", "<custom><text name=\"phantom:arm0\" data=\"omni\"/></custom>"));
  EXPECT_NE(e.find("<text name=\"phantom:arm0\">: unknown Phantom model \"omni\""), std::string::npos) << e;
  EXPECT_EQ(ErrorOf(ArmsXml(1, "arm", "<custom><text name=\"phantom:arm0\" data=\"premium_1.5\"/></custom>")), "");
  EXPECT_EQ(FindArms(model_.get(), "arms.xml")[0].phantom, PhantomModel::kPremium15);
}

TEST_F(ArmRegistryTest, ABodyOutOfTheChainsOrderIsNamed) {
  // the shin hung from the world instead of the thigh
  std::string xml = ArmsXml(1);
  const std::string shin_start = "<body name=\"arm0_shin\"";
  const size_t start = xml.find(shin_start), end = xml.find("</body>", start) + 7;
  const std::string shin = xml.substr(start, end - start);
  xml.erase(start, end - start);
  xml.insert(xml.find("</worldbody>"), shin);
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("<body name=\"arm0_shin\">: must be a child of arm0_thigh"), std::string::npos) << e;
}

}  // namespace
}  // namespace dexmpc
