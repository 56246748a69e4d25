#include "dexmpc/core/platform.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "../common/input_error.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

using testing::InputErrorOf;

const std::string kModels = std::string(DEXMPC_SOURCE_DIR) + "/models/";

std::string Name(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name ? name : "";
}

// A model of `arms` arms named prefix{i}_..., each a base, three hinges with their motors and a
// fingertip site; `world` goes into the world body, `extra` into the model's top level.
std::string ArmsXml(int arms, const std::string& prefix = "arm", const std::string& extra = "",
                    const std::string& world = "") {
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
  return "<mujoco><worldbody>" + bodies + world + "</worldbody><actuator>" + motors + "</actuator>" + extra +
         "</mujoco>";
}

// A body "object" at 0.3 0 0.05 with the joint `joint` (empty: none), a cylinder and `inside`.
std::string ObjectXml(const std::string& joint = "<freejoint name=\"object\"/>", const std::string& inside = "") {
  return "<body name=\"object\" pos=\"0.3 0 0.05\">" + joint +
         "<geom name=\"object_body\" type=\"cylinder\" size=\"0.03 0.05\" mass=\"0.2\"/>" + inside + "</body>";
}

class PlatformTest : public ::testing::Test {
 protected:
  // Loads xml (written to a file of the test's own) into model_ and returns the error of
  // building its Platform (kept in platform_), or "".
  std::string ErrorOf(const std::string& xml) {
    const std::string path = testing::TestTempPath("platform", ".xml").string();
    std::ofstream(path) << xml;
    model_ = LoadModel(path);
    platform_ = Platform();
    return InputErrorOf([&] { platform_ = Platform(model_.get(), "arms.xml"); });
  }
  ModelPtr model_;
  Platform platform_;
};

TEST_F(PlatformTest, FindsThePlatformsArmsTheirAddressesAndKinds) {
  const std::string path = kModels + "phantom/planning.xml";
  const ModelPtr m = LoadModel(path);
  const Platform platform(m.get(), path);
  EXPECT_EQ(platform.path(), path);
  ASSERT_EQ(platform.num_arms(), 4);
  const std::vector<int> tips = platform.TipSites();
  ASSERT_EQ(tips.size(), 4u);
  for (const ModelArm& arm : platform.arms()) {
    EXPECT_EQ(arm.name, "arm" + std::to_string(arm.index));
    EXPECT_EQ(&platform.arm(arm.index), &arm);
    EXPECT_EQ(arm.phantom, arm.index == 3 ? PhantomModel::kPremium15 : PhantomModel::kPremium10) << arm.name;
    const char* joints[kArmJoints] = {"_yaw", "_thigh", "_shin"};
    for (int j = 0; j < kArmJoints; ++j) {
      EXPECT_EQ(Name(m.get(), mjOBJ_JOINT, arm.joint[j]), arm.name + joints[j]);
      EXPECT_EQ(m->jnt_qposadr[arm.joint[j]], arm.qpos_adr[j]);
      EXPECT_EQ(m->jnt_dofadr[arm.joint[j]], arm.dof_adr[j]);
      EXPECT_EQ(m->actuator_trnid[2 * arm.actuator[j]], arm.joint[j]);
    }
    EXPECT_EQ(Name(m.get(), mjOBJ_BODY, arm.base_body), arm.name + "_base");
    EXPECT_EQ(m->body_mocapid[arm.base_body], arm.base_mocap);
    EXPECT_TRUE(arm.turntable_on_base);
    EXPECT_EQ(Name(m.get(), mjOBJ_SITE, arm.tip_site), arm.name + "_tip");
    EXPECT_EQ(tips[arm.index], arm.tip_site);
    EXPECT_EQ(m->site_bodyid[arm.tip_site], arm.shin_body);
    EXPECT_EQ(Name(m.get(), mjOBJ_SITE, arm.tip_marker), arm.name + "_tip_marker");
    EXPECT_EQ(m->geom_type[arm.tip_geom], mjGEOM_SPHERE);
    // the base's markers, each arm its own, in the order of their names
    ASSERT_EQ(arm.base_markers.size(), 3u) << arm.name;
    for (size_t k = 0; k < arm.base_markers.size(); ++k) {
      EXPECT_EQ(Name(m.get(), mjOBJ_SITE, arm.base_markers[k]), arm.name + "_base_marker" + std::to_string(k));
      EXPECT_EQ(m->site_bodyid[arm.base_markers[k]], arm.base_body);
    }
  }
  EXPECT_EQ(platform.RequireArms("the test").data(), platform.arms().data());
  const std::string three_path = kModels + "phantom3/world.xml";
  const ModelPtr three = LoadModel(three_path);
  EXPECT_EQ(Platform(three.get(), three_path).num_arms(), 3);
}

TEST_F(PlatformTest, FindsTheObjectItsAddressesMarkersAndRadius) {
  const std::string path = kModels + "phantom/planning.xml";
  const ModelPtr m = LoadModel(path);
  const Platform platform(m.get(), path);
  ASSERT_NE(platform.object(), nullptr);
  const ModelObject& object = *platform.object();
  EXPECT_EQ(&platform.RequireObject("the test"), &object);
  EXPECT_EQ(Name(m.get(), mjOBJ_BODY, object.body), "object");
  EXPECT_EQ(Name(m.get(), mjOBJ_JOINT, object.joint), "object");
  EXPECT_EQ(m->jnt_type[object.joint], mjJNT_FREE);
  EXPECT_EQ(object.qpos_adr, m->jnt_qposadr[object.joint]);
  EXPECT_EQ(object.dof_adr, m->jnt_dofadr[object.joint]);
  ASSERT_EQ(object.markers.size(), 4u);
  for (size_t k = 0; k < object.markers.size(); ++k) {
    EXPECT_EQ(Name(m.get(), mjOBJ_SITE, object.markers[k]), "object_marker" + std::to_string(k));
  }
  EXPECT_EQ(Name(m.get(), mjOBJ_SITE, object.center_site), "object_center");
  ASSERT_TRUE(object.radius.has_value());
  EXPECT_EQ(object.radius->body(), object.body);
  EXPECT_EQ(Name(m.get(), mjOBJ_GEOM, object.radius->main_cylinder()), "object_body");
  EXPECT_DOUBLE_EQ(object.radius->radius(), 0.035);
  // the planning model has no target; the task that includes it has
  EXPECT_EQ(platform.target_body(), -1);
  EXPECT_EQ(platform.target_mocap(), -1);
  const std::string task_path = kModels + "phantom_lift/task.xml";
  const ModelPtr task = LoadModel(task_path);
  const Platform task_platform(task.get(), task_path);
  EXPECT_EQ(Name(task.get(), mjOBJ_BODY, task_platform.target_body()), "target");
  ASSERT_GE(task_platform.target_mocap(), 0);
  EXPECT_EQ(task->body_mocapid[task_platform.target_body()], task_platform.target_mocap());
  EXPECT_NE(task_platform.target_mocap(), task_platform.arm(0).base_mocap);
}

TEST_F(PlatformTest, AnyNumberOfArmsWithoutTheOptionalElements) {
  EXPECT_EQ(ErrorOf(ArmsXml(6)), "");
  ASSERT_EQ(platform_.num_arms(), 6);
  const ModelArm& arm = platform_.arm(5);
  EXPECT_EQ(arm.tip_marker, -1);
  EXPECT_EQ(arm.tip_geom, -1);
  EXPECT_TRUE(arm.base_markers.empty());
  EXPECT_EQ(arm.actuator[2], 17);
  EXPECT_EQ(arm.phantom, PhantomModel::kPremium10);  // no phantom:arm5 text
}

TEST_F(PlatformTest, AModelWithoutObjectOrTargetHasNone) {
  EXPECT_EQ(ErrorOf(ArmsXml(2)), "");
  EXPECT_EQ(platform_.object(), nullptr);
  EXPECT_EQ(platform_.target_body(), -1);
  EXPECT_EQ(platform_.target_mocap(), -1);
  const std::string e = InputErrorOf([&] { platform_.RequireObject("the held object's mass"); });
  EXPECT_NE(e.find("arms.xml: <joint name=\"object\">: not found: the held object's mass needs the object"),
            std::string::npos)
      << e;
  // a platform of nothing
  const Platform none;
  EXPECT_EQ(none.num_arms(), 0);
  EXPECT_EQ(none.object(), nullptr);
  EXPECT_EQ(none.target_mocap(), -1);
}

TEST_F(PlatformTest, ArmsNamedOtherwiseAreNoArms) {
  EXPECT_EQ(ErrorOf(ArmsXml(2, "finger", "", ObjectXml())), "");
  EXPECT_EQ(platform_.num_arms(), 0);
  EXPECT_TRUE(platform_.TipSites().empty());
  EXPECT_NE(platform_.object(), nullptr);  // the object is found without arms
  const std::string e = InputErrorOf([&] { platform_.RequireArms("the control node"); });
  EXPECT_NE(e.find("arms.xml: <joint name=\"arm0_yaw\">: not found: the control node needs arms"), std::string::npos)
      << e;
}

TEST_F(PlatformTest, AnObjectWithoutMarkersOrCylinderHasNone) {
  const std::string sphere = "<body name=\"object\" pos=\"0.3 0 0.05\"><freejoint name=\"object\"/>"
                             "<geom type=\"sphere\" size=\"0.03\" mass=\"0.2\"/></body>";
  EXPECT_EQ(ErrorOf(ArmsXml(1, "arm", "", sphere)), "");
  ASSERT_NE(platform_.object(), nullptr);
  EXPECT_TRUE(platform_.object()->markers.empty());
  EXPECT_EQ(platform_.object()->center_site, -1);
  EXPECT_FALSE(platform_.object()->radius.has_value());
}

TEST_F(PlatformTest, AnObjectWhoseJointIsNotFreeIsRefused) {
  // a slide, a free joint of another name, no joint
  for (const std::string joint :
       {"<joint name=\"object\" type=\"slide\" axis=\"0 0 1\"/>", "<freejoint name=\"lid\"/>", ""}) {
    const std::string e = ErrorOf(ArmsXml(1, "arm", "", ObjectXml(joint)));
    EXPECT_NE(e.find("arms.xml: <joint name=\"object\">: the body \"object\" needs a free joint of that name"),
              std::string::npos)
        << joint << ": " << e;
  }
  // the free joint "object" on another body
  const std::string other = "<body name=\"object\"><geom size=\"0.01\"/></body>"
                            "<body name=\"lid\"><freejoint name=\"object\"/><geom size=\"0.01\"/></body>";
  const std::string e = ErrorOf(ArmsXml(1, "arm", "", other));
  EXPECT_NE(e.find("<joint name=\"object\">: the body \"object\" needs a free joint"), std::string::npos) << e;
}

TEST_F(PlatformTest, AMarkerOnAnotherBodyIsRefused) {
  // object_marker1 on the world body
  const std::string marker0 = "<site name=\"object_marker0\" pos=\"0 0 0.05\"/>";
  std::string e = ErrorOf(ArmsXml(1, "arm", "", ObjectXml("<freejoint name=\"object\"/>", marker0) +
                                                    "<site name=\"object_marker1\" pos=\"0.3 0 0.1\"/>"));
  EXPECT_NE(e.find("arms.xml: <site name=\"object_marker1\">: must be on body 'object'"), std::string::npos) << e;
  // object_center on the world body
  e = ErrorOf(ArmsXml(1, "arm", "", ObjectXml() + "<site name=\"object_center\"/>"));
  EXPECT_NE(e.find("<site name=\"object_center\">: must be on body 'object'"), std::string::npos) << e;
  // a base marker on the arm's turntable
  std::string xml = ArmsXml(2);
  const std::string turntable = "<body name=\"arm1_turntable\">";
  xml.insert(xml.find(turntable) + turntable.size(), "<site name=\"arm1_base_marker0\"/>");
  e = ErrorOf(xml);
  EXPECT_NE(e.find("<site name=\"arm1_base_marker0\">: must be on body 'arm1_base'"), std::string::npos) << e;
}

TEST_F(PlatformTest, MarkersNumberedWithAGapAreRefused) {
  // object_marker0 and object_marker2: marker 2 is no marker silently left out
  const std::string markers = "<site name=\"object_marker0\" pos=\"0 0 0.05\"/><site name=\"object_marker2\" pos=\"0.01 0 0.05\"/>";
  const std::string e = ErrorOf(ArmsXml(1, "arm", "", ObjectXml("<freejoint name=\"object\"/>", markers)));
  EXPECT_NE(e.find("arms.xml: <site name=\"object_marker2\">: markers are numbered from 0 without gaps, and object_marker1 "
                   "is missing"),
            std::string::npos)
      << e;
}

TEST_F(PlatformTest, BaseMarkersAreEachArmsOwn) {
  std::string xml = ArmsXml(2);
  const std::string base1 = "<body name=\"arm1_base\" mocap=\"true\" pos=\"0.200000 0 0\">";
  ASSERT_NE(xml.find(base1), std::string::npos);
  xml.insert(xml.find(base1) + base1.size(),
             "<site name=\"arm1_base_marker0\" pos=\"0.03 0 0\"/><site name=\"arm1_base_marker1\" pos=\"0 0.03 0\"/>");
  EXPECT_EQ(ErrorOf(xml), "");
  EXPECT_TRUE(platform_.arm(0).base_markers.empty());
  ASSERT_EQ(platform_.arm(1).base_markers.size(), 2u);
  EXPECT_EQ(Name(model_.get(), mjOBJ_SITE, platform_.arm(1).base_markers[1]), "arm1_base_marker1");
}

TEST_F(PlatformTest, ATargetThatIsNotAMocapBodyIsRefused) {
  const std::string target = "<body name=\"target\" pos=\"0 0 0.1\"><geom size=\"0.01\" contype=\"0\"/></body>";
  const std::string e = ErrorOf(ArmsXml(1, "arm", "", target));
  EXPECT_NE(e.find("arms.xml: <body name=\"target\">: must be a mocap body"), std::string::npos) << e;
  EXPECT_EQ(ErrorOf(ArmsXml(1, "arm", "", "<body name=\"target\" mocap=\"true\"/>")), "");
  EXPECT_EQ(platform_.target_mocap(), 1);  // after arm0_base's
}

TEST_F(PlatformTest, AMissingMotorIsNamed) {
  std::string xml = ArmsXml(2);
  const std::string motor = "<motor name=\"arm1_shin\" joint=\"arm1_shin\"/>";
  xml.erase(xml.find(motor), motor.size());
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("arms.xml: <motor name=\"arm1_shin\">: not found"), std::string::npos) << e;
}

TEST_F(PlatformTest, AMotorOnAnotherJointIsNamed) {
  std::string xml = ArmsXml(1);
  const std::string motor = "<motor name=\"arm0_thigh\" joint=\"arm0_thigh\"/>";
  xml.replace(xml.find(motor), motor.size(), "<motor name=\"arm0_thigh\" joint=\"arm0_shin\"/>");
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("<motor name=\"arm0_thigh\">: must drive joint arm0_thigh"), std::string::npos) << e;
}

TEST_F(PlatformTest, ArmsNumberedWithAGapAreRefused) {
  // arm0 and arm1, then arm1 renamed arm2: arm2 would silently be left out
  std::string xml = ArmsXml(2);
  for (size_t at; (at = xml.find("arm1_")) != std::string::npos;) xml.replace(at, 5, "arm2_");
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("<joint name=\"arm2_yaw\">: arms are numbered from 0 without gaps, and arm1_yaw is missing"),
            std::string::npos)
      << e;
}

TEST_F(PlatformTest, AnUnknownPhantomModelIsNamed) {
  const std::string e = ErrorOf(ArmsXml(1, "arm", "<custom><text name=\"phantom:arm0\" data=\"omni\"/></custom>"));
  EXPECT_NE(e.find("<text name=\"phantom:arm0\">: unknown Phantom model \"omni\""), std::string::npos) << e;
  EXPECT_EQ(ErrorOf(ArmsXml(1, "arm", "<custom><text name=\"phantom:arm0\" data=\"premium_1.5\"/></custom>")), "");
  EXPECT_EQ(platform_.arm(0).phantom, PhantomModel::kPremium15);
}

TEST_F(PlatformTest, ABodyOutOfTheChainsOrderIsNamed) {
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
