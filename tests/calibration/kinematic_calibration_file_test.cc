// The calibration file: what is written is read back; bad files and files of another model fail
// with the file, the key and the problem.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>

#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/calibration/kinematic_calibration.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "../common/platform_arms.h"
#include "../common/input_error.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

const std::string kPlanning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";

class CalibrationFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestTempPath("calibration_file");
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  // bad.toml: the file `name` with its first `from` replaced by `to`
  std::string Edited(const std::string& name, const std::string& from, const std::string& to) const {
    std::stringstream good;
    good << std::ifstream(Path(name)).rdbuf();
    std::string text = good.str();
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return Write("bad.toml", at == std::string::npos ? text : text.replace(at, from.size(), to));
  }
  static KinematicCalibration Sample(int arms) {
    KinematicCalibration c;
    c.model = "models/phantom/planning.xml";
    c.mocap_latency = 0.0112;
    c.mocap_latency_std = 1.5e-5;
    c.latency_fitted = true;
    c.iterations = 7;
    for (int i = 0; i < arms; ++i) {
      ArmKinematicCalibration a;
      a.name = "arm" + std::to_string(i);
      a.jig = {0, 0.4, 1.6};
      a.encoder_offset = {0.01 * i, -0.02, 0};
      a.encoder_offset_std = {1e-4, 2e-4, 0};
      a.ratio_scale = {1.01, 0.99, 1.0 + 0.001 * i};
      a.ratio_scale_std = {1e-4, 1e-4, 2e-4};
      a.tip_marker = {0.1401234567, -0.0012, 0.0451};
      a.tip_marker_std = {3e-5, 2e-5, 3e-5};
      a.fingertip = {0.1401234567, -0.0012, 0.0301};
      a.base_offset = {1e-5, -2e-5, 3e-5};
      a.base_tilt = {1e-5, -1e-5};
      a.gravity_moment = {1.05e-3, -4e-6, 3.5e-4 + 1e-5 * i, 2e-7};
      a.gravity_moment_std = {5e-6, 6e-6, 4e-6, 2e-6};
      a.gravity_residual_rms = 4e-5;
      a.residual_rms = 5.2e-4;
      a.validation_rms = 5.3e-4;
      a.validation_kinematic_rms = 1e-5;
      a.fit_observations = 11000;
      a.fixed = {"encoder_offset[shin]: \"held\" at 0"};
      a.warnings = {};
      c.arms.push_back(a);
    }
    return c;
  }
  std::filesystem::path dir_;
};

using testing::InputErrorOf;

TEST_F(CalibrationFile, WhatIsWrittenIsReadBack) {
  const KinematicCalibration c = Sample(4);
  WriteKinematicCalibration(Path("c.toml"), c);
  const KinematicCalibration r = ReadKinematicCalibration(Path("c.toml"));
  EXPECT_EQ(r.model, c.model);
  EXPECT_NEAR(r.mocap_latency, c.mocap_latency, 1e-12);
  EXPECT_TRUE(r.latency_fitted);
  EXPECT_EQ(r.iterations, 7);
  ASSERT_EQ(r.arms.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const ArmKinematicCalibration &a = c.arms[i], &b = r.arms[i];
    EXPECT_EQ(b.name, a.name);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(b.encoder_offset[j], a.encoder_offset[j], 1e-10);
      EXPECT_NEAR(b.ratio_scale[j], a.ratio_scale[j], 1e-9);
      EXPECT_NEAR(b.jig[j], a.jig[j], 1e-10);
    }
    EXPECT_LT((b.tip_marker - a.tip_marker).norm(), 1e-12);
    EXPECT_LT((b.fingertip - a.fingertip).norm(), 1e-12);
    EXPECT_LT((b.base_offset - a.base_offset).norm(), 1e-14);
    for (int k = 0; k < kArmGravityMoments; ++k) {
      EXPECT_NEAR(b.gravity_moment[k], a.gravity_moment[k], 1e-18);
      EXPECT_NEAR(b.gravity_moment_std[k], a.gravity_moment_std[k], 1e-18);
    }
    EXPECT_NEAR(b.gravity_residual_rms, a.gravity_residual_rms, 1e-18);
    EXPECT_EQ(b.fit_observations, 11000);
    EXPECT_EQ(b.fixed, a.fixed);
  }
}

TEST_F(CalibrationFile, BadFilesNameTheKeyAndTheProblem) {
  WriteKinematicCalibration(Path("good.toml"), Sample(1));
  const auto edited = [&](const std::string& from, const std::string& to) { return Edited("good.toml", from, to); };
  std::string e = InputErrorOf([&] { ReadKinematicCalibration(edited("version = 1", "version = 9")); });
  EXPECT_NE(e.find("bad.toml: version: is 9"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("ratio_scale = [1.01", "ratio_scale = [7")); });
  EXPECT_NE(e.find("arm[0].ratio_scale: 7 (entry 0) is outside the physical bounds 0.8 to 1.2"), std::string::npos) << e;
  // an encoder zeroed a quarter turn off is no calibration of this platform
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("encoder_offset_deg = [0", "encoder_offset_deg = [90")); });
  EXPECT_NE(e.find("arm[0].encoder_offset_deg: 90 deg (entry 0) is outside the physical bounds -10 to 10 deg"),
            std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("base_offset_mm = [", "base_offset_mm = [80, ")); });
  EXPECT_NE(e.find("arm[0].base_offset_mm"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("base_tilt_deg = [", "base_tilt_deg = [45, ")); });
  EXPECT_NE(e.find("arm[0].base_tilt_deg"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("fingertip_mm = [", "fingertip_mm = [900, ")); });
  EXPECT_NE(e.find("arm[0].fingertip_mm"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("tip_marker_mm = [", "tip_marker_mm = [1, ")); });
  EXPECT_NE(e.find("arm[0].tip_marker_mm: must be a list of 3 numbers"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("name = \"arm0\"\n", "")); });
  EXPECT_NE(e.find("arm[0].name: missing"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("outliers = 0", "outliers = [")); });
  EXPECT_NE(e.find("bad.toml: line "), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("gravity_moment_g_mm = [", "gravity_moment_g_mm = [9e9, ")); });
  EXPECT_NE(e.find("arm[0].gravity_moment_g_mm: must be a list of 4 numbers"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(edited("gravity_moment_g_mm = [1050", "gravity_moment_g_mm = [90000")); });
  EXPECT_NE(e.find("arm[0].gravity_moment_g_mm: 90000 g mm (entry 0) is outside the physical bounds"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(Write("empty.toml", "version = 1\n")); });
  EXPECT_NE(e.find("empty.toml: model: missing"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadKinematicCalibration(Path("absent.toml")); });
  EXPECT_NE(e.find("absent.toml"), std::string::npos) << e;
}

// A file written before the arms' gravity was calibrated reads with none: the model's own.
TEST_F(CalibrationFile, AFileWithoutTheArmsGravityReadsAsNone) {
  WriteKinematicCalibration(Path("good.toml"), Sample(1));
  std::ifstream in(Path("good.toml"));
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.rfind("gravity_", 0) != 0) text += line + "\n";
  }
  const KinematicCalibration r = ReadKinematicCalibration(Write("old.toml", text));
  ASSERT_EQ(r.arms.size(), 1u);
  EXPECT_EQ(r.arms[0].gravity_moment, ArmGravityMoments{});
  EXPECT_EQ(r.arms[0].gravity_residual_rms, 0);
}

TEST_F(CalibrationFile, ACalibrationOfAnotherModelIsRefused) {
  ModelPtr m = LoadModel(kPlanning);
  const Platform platform(m.get(), kPlanning);
  std::string e = InputErrorOf([&] { ApplyToModel(Sample(3), m.get(), platform, "three.toml"); });
  EXPECT_NE(e.find("three.toml: arm: has 3 arms; the model has 4"), std::string::npos) << e;
  KinematicCalibration renamed = Sample(4);
  renamed.arms[2].name = "finger2";
  e = InputErrorOf([&] { EncoderCalibrations(renamed, platform.arms(), "renamed.toml"); });
  EXPECT_NE(e.find("renamed.toml: arm: has no arm named arm2"), std::string::npos) << e;
  // the model it names must be the task's: the same file in the same folder, wherever the checkout is
  KinematicCalibration c = Sample(4);
  c.model = "/elsewhere/models/phantom/planning.xml";
  EXPECT_NO_THROW(CheckCalibrationModel(c, platform, "moved.toml"));
  c.model = "models/phantom_lift/task.xml";
  e = InputErrorOf([&] { CheckCalibrationModel(c, platform, "lift.toml"); });
  EXPECT_NE(e.find("lift.toml: model: was fitted for models/phantom_lift/task.xml"), std::string::npos) << e;
}

TEST_F(CalibrationFile, ApplyingItMovesThePlanningModelsFingertipsAndDecoding) {
  ModelPtr m = LoadModel(kPlanning);
  const Platform platform(m.get(), kPlanning);
  const KinematicCalibration c = Sample(4);
  ApplyToModel(c, m.get(), platform, "c.toml");
  const int geom = mj_name2id(m.get(), mjOBJ_GEOM, "arm1_tip");
  const int marker = mj_name2id(m.get(), mjOBJ_SITE, "arm1_tip_marker");
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * geom) - c.arms[1].fingertip).norm(), 1e-15);
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * marker) - c.arms[1].tip_marker).norm(), 1e-15);
  const std::vector<ArmCalibration> decoding = EncoderCalibrations(c, platform.arms(), "c.toml");
  ASSERT_EQ(decoding.size(), 4u);
  EXPECT_NEAR(decoding[3][2].cable_ratio, testing::PlatformCalibration(3)[2].cable_ratio * c.arms[3].ratio_scale[2], 1e-12);
  // and the links' centres of mass by the moments (the planning model's links weigh 1 kg)
  ModelPtr nominal = LoadModel(kPlanning);
  const ModelArm& arm = platform.arm(2);
  const int thigh = m->dof_bodyid[arm.dof_adr[1]], shin = m->dof_bodyid[arm.dof_adr[2]];
  EXPECT_NEAR(m->body_ipos[3 * thigh] - nominal->body_ipos[3 * thigh], c.arms[2].gravity_moment[0] / m->body_mass[thigh], 1e-15);
  EXPECT_NEAR(m->body_ipos[3 * shin + 2] - nominal->body_ipos[3 * shin + 2], c.arms[2].gravity_moment[3] / m->body_mass[shin], 1e-15);
}

// ---- the dynamics file ----

DynamicsCalibration DynamicsSample() {
  DynamicsCalibration c;
  c.model = "models/phantom_lift/task.xml";
  c.kinematic_calibration = "kinematics.toml";
  c.period = 2;
  for (int i = 0; i < 2; ++i) {
    ArmDynamicsCalibration a;
    a.name = "arm" + std::to_string(i);
    a.parameters = {"yaw.armature", "shin.coulomb", "crank.moment", "shin.Iyy"};
    a.definitions = {"yaw.armature + shin.Izz + thigh.Ixx + turntable.Izz", "shin.coulomb", "crank.moment", "shin.Iyy"};
    a.value = {1.0825123456789e-3 + 1e-5 * i, 0.0108864963757, -6.936e-3, 6.2522e-4};
    a.std = {3.4e-5, 4.7e-4, 3.6e-4, 3.0e-5};
    a.variance_explained = {0.9962, 0.9955, 0.9822};
    a.validation_rms = {1.31e-3, 1.29e-3, 2.14e-3};
    a.fit_rms = {1.27e-3, 1.24e-3, 1.40e-3};
    a.fit_samples = 120000;
    a.validation_samples = 30000;
    c.arms.push_back(a);
  }
  return c;
}

TEST_F(CalibrationFile, ADynamicsFileReadsBackWhatWasWrittenWithItsKinematicFile) {
  WriteKinematicCalibration(Path("kinematics.toml"), Sample(2));
  const DynamicsCalibration a = DynamicsSample();
  WriteDynamicsCalibration(Path("dynamics.toml"), a);
  const DynamicsCalibration b = ReadDynamicsCalibration(Path("dynamics.toml"));
  EXPECT_EQ(b.model, a.model);
  EXPECT_EQ(b.kinematic_calibration, a.kinematic_calibration);
  EXPECT_EQ(b.period, a.period);
  ASSERT_EQ(b.arms.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(b.arms[i].name, a.arms[i].name);
    EXPECT_EQ(b.arms[i].parameters, a.arms[i].parameters);
    EXPECT_EQ(b.arms[i].definitions, a.arms[i].definitions);
    EXPECT_EQ(b.arms[i].value, a.arms[i].value);  // 17 digits: exactly
    EXPECT_EQ(b.arms[i].std, a.arms[i].std);
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(b.arms[i].variance_explained[j], a.arms[i].variance_explained[j]);
      EXPECT_NEAR(b.arms[i].validation_rms[j], a.arms[i].validation_rms[j], 1e-18);
    }
    EXPECT_EQ(b.arms[i].fit_samples, a.arms[i].fit_samples);
  }
  // the parameters in robot/arm_dynamics.h's order, the others 0
  const ArmDynamicsParameters pi = b.arms[1].Parameters();
  EXPECT_EQ(pi[kArmatureParameter], a.arms[1].value[0]);
  EXPECT_EQ(pi[kCoulombParameter + 2], a.arms[1].value[1]);
  EXPECT_EQ(pi[kCrankParameter], a.arms[1].value[2]);
  EXPECT_EQ(pi[2 * kBodyParameters + 5], a.arms[1].value[3]);
  EXPECT_EQ(pi.cwiseAbs().sum(), std::abs(a.arms[1].value[0]) + std::abs(a.arms[1].value[1]) +
                                     std::abs(a.arms[1].value[2]) + std::abs(a.arms[1].value[3]));
  // --calibration's reading: the dynamics file brings the kinematic one it names, beside it
  const Calibration both = ReadCalibration(Path("dynamics.toml"));
  ASSERT_TRUE(both.dynamics && both.kinematic);
  EXPECT_EQ(both.kinematic_path, Path("kinematics.toml"));
  EXPECT_EQ(both.kinematic->arms.size(), 2u);
  const Calibration kinematic = ReadCalibration(Path("kinematics.toml"));
  EXPECT_TRUE(kinematic.kinematic && !kinematic.dynamics);
}

TEST_F(CalibrationFile, BadDynamicsFilesNameTheKeyAndTheProblem) {
  WriteDynamicsCalibration(Path("good.toml"), DynamicsSample());
  const auto edited = [&](const std::string& from, const std::string& to) { return Edited("good.toml", from, to); };
  std::string e = InputErrorOf([&] { ReadDynamicsCalibration(edited("version = 1", "version = 3")); });
  EXPECT_NE(e.find("bad.toml: version: is 3"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("\"shin.coulomb\", \"crank", "\"shin.friction\", \"crank")); });
  EXPECT_NE(e.find("bad.toml: arm[0].parameters: unknown parameter \"shin.friction\""), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("\"shin.coulomb\", \"crank", "\"shin.Iyy\", \"crank")); });
  EXPECT_NE(e.find("arm[0].parameters: \"shin.Iyy\" appears twice"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("value = [", "value = [1, ")); });
  EXPECT_NE(e.find("arm[0].value: must be a list of 4 numbers"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("std = [", "std = [-1, ")); });
  EXPECT_NE(e.find("arm[0].std"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("variance_explained = [0.99", "variance_explained = [1.99")); });
  EXPECT_NE(e.find("arm[0].variance_explained: 1.9962 (entry 0) is outside the physical bounds"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("validation_rms_mNm = [1.", "validation_rms_mNm = [-1.")); });
  EXPECT_NE(e.find("arm[0].validation_rms_mNm: -1.31 mN m (entry 0) is outside the physical bounds"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("fit_samples = 120000", "fit_samples = 120000\ncolour = 3")); });
  EXPECT_NE(e.find("arm[0].colour: unknown key"), std::string::npos) << e;
  e = InputErrorOf([&] { ReadDynamicsCalibration(edited("kind = \"dynamics\"", "kind = \"dynamic\"")); });
  EXPECT_NE(e.find("bad.toml: kind: must be \"dynamics\""), std::string::npos) << e;
  e = InputErrorOf([&] { ReadCalibration(edited("kind = \"dynamics\"", "kind = \"dynamic\"")); });
  EXPECT_NE(e.find("bad.toml: kind: is \"dynamic\""), std::string::npos) << e;
  // the kinematic file it names must be there: the error names that file
  e = InputErrorOf([&] { ReadCalibration(Path("good.toml")); });
  EXPECT_NE(e.find("kinematics.toml"), std::string::npos) << e;
}

}  // namespace
}  // namespace dexmpc
