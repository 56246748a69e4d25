#include "dexmpc/calibration/kinematic_calibration.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "dexmpc/config/toml_reader.h"
#include "dexmpc/core/checked_file.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/robot/arm_dynamics.h"
#include "dexmpc/robot/arm_gravity.h"

namespace dexmpc {
namespace {

constexpr int kFormatVersion = 1;
constexpr double kDeg = std::numbers::pi / 180;
constexpr double kMm = 1e-3;
constexpr double kGramMm = 1e-6;  // kg m

// ---- writing: by hand, every number with 17 significant digits, so that what is read back is
// what was written but for the rounding of its unit's conversion ----

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

template <typename Vector>
std::string List(const Vector& v, double unit, int n) {
  std::string s = "[";
  for (int k = 0; k < n; ++k) s += (k ? ", " : "") + Number(v[k] / unit);
  return s + "]";
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Strings(const std::vector<std::string>& list) {
  if (list.empty()) return "[]";
  std::string s = "[\n";
  for (const std::string& item : list) s += "  " + Quoted(item) + ",\n";
  return s + "]";
}

// ---- reading ----

// n numbers, each within [lo, hi] (in the file's unit, named by `unit_name`), times unit.
template <typename Vector>
void ReadList(TomlTable& t, const char* key, double unit, int n, Vector* out, double lo, double hi,
              const char* unit_name) {
  const std::vector<double> values = t.RequireNumbers(key, n);
  for (int k = 0; k < n; ++k) {
    if (!(values[k] >= lo && values[k] <= hi)) {
      const std::string unit_text = unit_name[0] ? std::string(" ") + unit_name : "";
      char text[160];
      std::snprintf(text, sizeof text, "%g%s (entry %d) is outside the physical bounds %g to %g%s", values[k],
                    unit_text.c_str(), k, lo, hi, unit_text.c_str());
      throw InputError(t.path(), t.Key(key), text);
    }
    (*out)[k] = values[k] * unit;
  }
}

int Count(TomlTable& t, const char* key) { return static_cast<int>(t.RequireInteger(key, 0, 1 << 30)); }

void RequireVersion(const std::string& path, TomlTable& top, int version) {
  const int64_t found = top.RequireInteger("version", 0, 1 << 30);
  if (found != version) {
    throw InputError(path, "version", "is " + std::to_string(found) + "; this dexmpc reads version " + std::to_string(version));
  }
}

// The file's [[arm]] tables, after the top level's own keys were read: its unknown ones are
// refused here.
std::vector<TomlTable> ArmTables(const std::string& path, TomlTable& top) {
  const toml::array* arms = top.Find("arm") ? top.Find("arm")->as_array() : nullptr;
  if (!arms || arms->empty()) throw InputError(path, "arm", "missing: the file has no [[arm]] table");
  top.RejectUnreadKeys();
  std::vector<TomlTable> tables;
  for (size_t i = 0; i < arms->size(); ++i) {
    const std::string where = "arm[" + std::to_string(i) + "]";
    if (!(*arms)[i].is_table()) throw InputError(path, where, "must be a table ([[arm]])");
    tables.emplace_back(path, (*arms)[i].as_table(), where);
  }
  return tables;
}

}  // namespace

void CheckCalibrationModel(const KinematicCalibration& c, const Platform& platform, const std::string& path) {
  namespace fs = std::filesystem;
  const auto name = [](const std::string& file) {
    const fs::path p = fs::path(file).lexically_normal();
    return (p.parent_path().filename() / p.filename()).string();
  };
  if (name(c.model) != name(platform.path())) {
    throw InputError(path, "model", "was fitted for " + c.model + ", not for the task's model " + platform.path() +
                                        ": calibrate this task's arms (dexmpc calibrate kinematics --task TASK)");
  }
}

const ArmKinematicCalibration* KinematicCalibration::arm(const std::string& name) const {
  for (const ArmKinematicCalibration& a : arms) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

ArmCalibration EncoderCalibrationFor(const ArmCalibration& nominal, const ArmKinematicCalibration& arm) {
  // p = jig + o + ((counts - zero) / cpr - jig) / k  =  (counts - zero') / (k cpr)
  // with zero' = zero + jig cpr - (jig + o) k cpr
  ArmCalibration calibrated = nominal;
  for (int j = 0; j < kArmJoints; ++j) {
    const double cpr = nominal[j].CountsPerRadian();
    const double k = arm.ratio_scale[j];
    calibrated[j].cable_ratio *= k;
    calibrated[j].zero_counts += arm.jig[j] * cpr - (arm.jig[j] + arm.encoder_offset[j]) * k * cpr;
  }
  return calibrated;
}

namespace {

void RequireSameArms(const KinematicCalibration& calibration, const std::vector<ModelArm>& arms, const std::string& path) {
  if (calibration.arms.size() != arms.size()) {
    throw InputError(path, "arm", "has " + std::to_string(calibration.arms.size()) + " arms; the model has " +
                                      std::to_string(arms.size()) + ": a calibration of another model?");
  }
  for (const ModelArm& arm : arms) {
    if (!calibration.arm(arm.name)) {
      throw InputError(path, "arm", "has no arm named " + arm.name + ": a calibration of another model?");
    }
  }
}

}  // namespace

std::vector<ArmCalibration> EncoderCalibrations(const KinematicCalibration& calibration, const std::vector<ModelArm>& arms,
                                                const std::string& path) {
  RequireSameArms(calibration, arms, path);
  std::vector<ArmCalibration> out;
  for (const ModelArm& arm : arms) out.push_back(EncoderCalibrationFor(NominalCalibration(arm.phantom), *calibration.arm(arm.name)));
  return out;
}

void ApplyToModel(const KinematicCalibration& calibration, mjModel* m, const Platform& platform, const std::string& path) {
  RequireSameArms(calibration, platform.RequireArms("a kinematic calibration"), path);
  const std::vector<ArmChain> chains = ReadArmChains(m, platform);
  for (const ArmChain& chain : chains) {
    const ArmKinematicCalibration& arm = *calibration.arm(chain.arm.name);
    const int tip_site = chain.arm.tip_site, marker = chain.arm.tip_marker, tip_geom = chain.arm.tip_geom;
    Eigen::Map<Eigen::Vector3d>(m->site_pos + 3 * tip_site) = arm.fingertip;
    Eigen::Map<Eigen::Vector3d>(m->site_pos + 3 * marker) = arm.tip_marker;
    if (tip_geom >= 0) Eigen::Map<Eigen::Vector3d>(m->geom_pos + 3 * tip_geom) = arm.fingertip;
    AddArmGravityMoments(m, chain.arm, arm.gravity_moment, path);
    // the turntable in its base's frame: offset + R_tilt pos, R_tilt rot (arm_chain.h)
    const Eigen::Matrix3d tilt = AxisRotation<double>(Eigen::Vector3d::UnitX(), arm.base_tilt.x()) *
                                 AxisRotation<double>(Eigen::Vector3d::UnitY(), arm.base_tilt.y());
    const int turntable = chain.arm.turntable_body;
    Eigen::Map<Eigen::Vector3d>(m->body_pos + 3 * turntable) = arm.base_offset + tilt * chain.link[0].pos;
    const Eigen::Quaterniond q(tilt * chain.link[0].rot);
    mjtNum* quat = m->body_quat + 4 * turntable;
    quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
  }
}

void WriteKinematicCalibration(const std::string& path, const KinematicCalibration& c) {
  std::ostringstream out;
  out << "# dexmpc kinematic calibration (docs/calibration.md); written by `dexmpc calibrate kinematics`\n"
      << "# p_true = jig + encoder_offset + (p_read - jig) / ratio_scale, Phantom joints\n"
      << "version = " << kFormatVersion << "\n"
      << "model = " << Quoted(c.model) << "\n"
      << "mocap_latency_ms = " << Number(c.mocap_latency / 1e-3) << "\n"
      << "mocap_latency_std_ms = " << Number(c.mocap_latency_std / 1e-3) << "\n"
      << "latency_fitted = " << (c.latency_fitted ? "true" : "false") << "\n"
      << "iterations = " << c.iterations << "\n";
  for (const ArmKinematicCalibration& a : c.arms) {
    out << "\n[[arm]]\n"
        << "name = " << Quoted(a.name) << "\n"
        << "jig_deg = " << List(a.jig, kDeg, 3) << "\n"
        << "encoder_offset_deg = " << List(a.encoder_offset, kDeg, 3) << "\n"
        << "encoder_offset_std_deg = " << List(a.encoder_offset_std, kDeg, 3) << "\n"
        << "ratio_scale = " << List(a.ratio_scale, 1, 3) << "\n"
        << "ratio_scale_std = " << List(a.ratio_scale_std, 1, 3) << "\n"
        << "tip_marker_mm = " << List(a.tip_marker, kMm, 3) << "\n"
        << "tip_marker_std_mm = " << List(a.tip_marker_std, kMm, 3) << "\n"
        << "fingertip_mm = " << List(a.fingertip, kMm, 3) << "\n"
        << "base_offset_mm = " << List(a.base_offset, kMm, 3) << "\n"
        << "base_offset_std_mm = " << List(a.base_offset_std, kMm, 3) << "\n"
        << "base_tilt_deg = " << List(a.base_tilt, kDeg, 2) << "\n"
        << "base_tilt_std_deg = " << List(a.base_tilt_std, kDeg, 2) << "\n"
        << "gravity_moment_g_mm = " << List(a.gravity_moment, kGramMm, kArmGravityMoments) << "\n"
        << "gravity_moment_std_g_mm = " << List(a.gravity_moment_std, kGramMm, kArmGravityMoments) << "\n"
        << "gravity_residual_mNm = " << Number(a.gravity_residual_rms / 1e-3) << "\n"
        << "residual_rms_mm = " << Number(a.residual_rms / kMm) << "\n"
        << "validation_rms_mm = " << Number(a.validation_rms / kMm) << "\n"
        << "validation_max_mm = " << Number(a.validation_max / kMm) << "\n"
        << "nominal_validation_rms_mm = " << Number(a.nominal_validation_rms / kMm) << "\n"
        << "validation_noise_mm = " << Number(a.validation_noise / kMm) << "\n"
        << "validation_kinematic_rms_mm = " << Number(a.validation_kinematic_rms / kMm) << "\n"
        << "fit_observations = " << a.fit_observations << "\n"
        << "validation_observations = " << a.validation_observations << "\n"
        << "outliers = " << a.outliers << "\n"
        << "fixed = " << Strings(a.fixed) << "\n"
        << "warnings = " << Strings(a.warnings) << "\n";
  }
  WriteTextFile(path, out.str());
}

KinematicCalibration ReadKinematicCalibration(const std::string& path) {
  const toml::table table = ParseTomlFile(path);
  TomlTable top(path, &table);
  KinematicCalibration c;
  RequireVersion(path, top, kFormatVersion);
  c.model = top.RequireString("model");
  c.mocap_latency = top.RequireNumber("mocap_latency_ms") * 1e-3;
  c.mocap_latency_std = top.RequireNumber("mocap_latency_std_ms") * 1e-3;
  c.latency_fitted = top.RequireBoolean("latency_fitted");
  c.iterations = Count(top, "iterations");
  for (TomlTable& r : ArmTables(path, top)) {
    ArmKinematicCalibration a;
    a.name = r.RequireString("name");
    if (c.arm(a.name)) throw InputError(path, r.Key("name"), "\"" + a.name + "\" appears twice");
    // the bounds (docs/calibration.md): what a zeroing on the jig, a cable, a fingertip's
    // mounting and a base's can be off by, with room to spare; beyond them a file is not a
    // calibration of this platform
    const CalibrationBounds& b = kCalibrationBounds;
    ReadList(r, "jig_deg", kDeg, 3, &a.jig, -180, 180, "deg");
    ReadList(r, "encoder_offset_deg", kDeg, 3, &a.encoder_offset, -b.encoder_offset_deg, b.encoder_offset_deg, "deg");
    ReadList(r, "encoder_offset_std_deg", kDeg, 3, &a.encoder_offset_std, 0, b.encoder_offset_deg, "deg");
    ReadList(r, "ratio_scale", 1, 3, &a.ratio_scale, 1 - b.ratio_scale_error, 1 + b.ratio_scale_error, "");
    ReadList(r, "ratio_scale_std", 1, 3, &a.ratio_scale_std, 0, b.ratio_scale_error, "");
    ReadList(r, "tip_marker_mm", kMm, 3, &a.tip_marker, -b.shin_point_mm, b.shin_point_mm, "mm");
    ReadList(r, "tip_marker_std_mm", kMm, 3, &a.tip_marker_std, 0, b.tip_error_mm, "mm");
    ReadList(r, "fingertip_mm", kMm, 3, &a.fingertip, -b.shin_point_mm, b.shin_point_mm, "mm");
    ReadList(r, "base_offset_mm", kMm, 3, &a.base_offset, -b.base_offset_mm, b.base_offset_mm, "mm");
    ReadList(r, "base_offset_std_mm", kMm, 3, &a.base_offset_std, 0, b.base_offset_mm, "mm");
    ReadList(r, "base_tilt_deg", kDeg, 2, &a.base_tilt, -b.base_tilt_deg, b.base_tilt_deg, "deg");
    ReadList(r, "base_tilt_std_deg", kDeg, 2, &a.base_tilt_std, 0, b.base_tilt_deg, "deg");
    // (a file without the gravity moments leaves the planning model's as they are)
    if (r.Find("gravity_moment_g_mm")) {
      // 50 000 g mm: 50 g at a metre, far beyond a Phantom's links
      ReadList(r, "gravity_moment_g_mm", kGramMm, kArmGravityMoments, &a.gravity_moment, -50000, 50000, "g mm");
      ReadList(r, "gravity_moment_std_g_mm", kGramMm, kArmGravityMoments, &a.gravity_moment_std, 0, 50000, "g mm");
      a.gravity_residual_rms = r.RequireNumber("gravity_residual_mNm", 0) * 1e-3;
    }
    a.residual_rms = r.RequireNumber("residual_rms_mm") * kMm;
    a.validation_rms = r.RequireNumber("validation_rms_mm") * kMm;
    a.validation_max = r.RequireNumber("validation_max_mm") * kMm;
    a.nominal_validation_rms = r.RequireNumber("nominal_validation_rms_mm") * kMm;
    a.validation_noise = r.RequireNumber("validation_noise_mm") * kMm;
    a.validation_kinematic_rms = r.RequireNumber("validation_kinematic_rms_mm") * kMm;
    a.fit_observations = Count(r, "fit_observations");
    a.validation_observations = Count(r, "validation_observations");
    a.outliers = Count(r, "outliers");
    a.fixed = r.RequireStrings("fixed");
    a.warnings = r.RequireStrings("warnings");
    r.RejectUnreadKeys();
    c.arms.push_back(std::move(a));
  }
  return c;
}

// ---- the dynamics file ----

namespace {

constexpr int kDynamicsFormatVersion = 1;

std::string Names(const std::vector<std::string>& list) {
  std::string s = "[";
  for (size_t k = 0; k < list.size(); ++k) s += (k ? ", " : "") + Quoted(list[k]);
  return s + "]";
}

std::string Values(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + Number(v[k]);
  return s + "]";
}

int ParameterIndex(const std::string& name) {
  for (int k = 0; k < kArmDynamicsParameters; ++k) {
    if (ArmDynamicsParameterName(k) == name) return k;
  }
  return -1;
}

}  // namespace

ArmDynamicsParameters ArmDynamicsCalibration::Parameters() const {
  ArmDynamicsParameters pi = ArmDynamicsParameters::Zero();
  for (size_t i = 0; i < parameters.size(); ++i) pi[ParameterIndex(parameters[i])] = value[i];
  return pi;
}

const ArmDynamicsCalibration* DynamicsCalibration::arm(const std::string& name) const {
  for (const ArmDynamicsCalibration& a : arms) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

void WriteDynamicsCalibration(const std::string& path, const DynamicsCalibration& c) {
  std::ostringstream out;
  out << "# dexmpc dynamics calibration (docs/calibration.md); written by `dexmpc calibrate dynamics`\n"
      << "# per arm the identifiable combinations of the parameters of robot/arm_dynamics.h, SI units\n"
      << "kind = \"dynamics\"\n"
      << "version = " << kDynamicsFormatVersion << "\n"
      << "model = " << Quoted(c.model) << "\n"
      << "kinematic_calibration = " << Quoted(c.kinematic_calibration) << "\n"
      << "period_s = " << Number(c.period) << "\n";
  for (const ArmDynamicsCalibration& a : c.arms) {
    out << "\n[[arm]]\n"
        << "name = " << Quoted(a.name) << "\n"
        << "parameters = " << Names(a.parameters) << "\n"
        << "value = " << Values(a.value) << "\n"
        << "std = " << Values(a.std) << "\n"
        << "definitions = " << Strings(a.definitions) << "\n"
        << "variance_explained = " << List(a.variance_explained, 1, 3) << "\n"
        << "validation_rms_mNm = " << List(a.validation_rms, 1e-3, 3) << "\n"
        << "fit_rms_mNm = " << List(a.fit_rms, 1e-3, 3) << "\n"
        << "fit_samples = " << a.fit_samples << "\n"
        << "validation_samples = " << a.validation_samples << "\n";
  }
  std::ofstream file(path);
  file << out.str();
  if (!file.good()) throw InputError(path, "", "cannot be written");
}

namespace {

DynamicsCalibration ReadDynamics(const std::string& path, TomlTable& top) {
  DynamicsCalibration c;
  RequireVersion(path, top, kDynamicsFormatVersion);
  c.model = top.RequireString("model");
  c.kinematic_calibration = top.RequireString("kinematic_calibration");
  c.period = top.RequireNumber("period_s", 1e-3, 1e3);
  for (TomlTable& r : ArmTables(path, top)) {
    ArmDynamicsCalibration a;
    a.name = r.RequireString("name");
    if (c.arm(a.name)) throw InputError(path, r.Key("name"), "\"" + a.name + "\" appears twice");
    a.parameters = r.RequireStrings("parameters");
    std::vector<bool> seen(kArmDynamicsParameters, false);
    for (const std::string& name : a.parameters) {
      const int k = ParameterIndex(name);
      if (k < 0) throw InputError(path, r.Key("parameters"), "unknown parameter \"" + name + "\" (robot/arm_dynamics.h names them)");
      if (seen[k]) throw InputError(path, r.Key("parameters"), "\"" + name + "\" appears twice");
      seen[k] = true;
    }
    a.value = r.RequireNumbers("value", a.parameters.size());
    a.std = r.RequireNumbers("std", a.parameters.size());
    for (double v : a.std) {
      if (!(v >= 0)) throw InputError(path, r.Key("std"), "must be >= 0");
    }
    a.definitions = r.RequireStrings("definitions");
    if (a.definitions.size() != a.parameters.size()) {
      throw InputError(path, r.Key("definitions"), "must have one entry per parameter (" + std::to_string(a.parameters.size()) + ")");
    }
    // a fraction of the variance (1: all of it; below 0 a fit worse than none), errors up to the
    // motors' peak torques
    ReadList(r, "variance_explained", 1, 3, &a.variance_explained, -1e3, 1, "");
    ReadList(r, "validation_rms_mNm", 1e-3, 3, &a.validation_rms, 0, 1e4, "mN m");
    ReadList(r, "fit_rms_mNm", 1e-3, 3, &a.fit_rms, 0, 1e4, "mN m");
    a.fit_samples = Count(r, "fit_samples");
    a.validation_samples = Count(r, "validation_samples");
    r.RejectUnreadKeys();
    c.arms.push_back(std::move(a));
  }
  return c;
}

}  // namespace

DynamicsCalibration ReadDynamicsCalibration(const std::string& path) {
  const toml::table table = ParseTomlFile(path);
  TomlTable top(path, &table);
  std::string kind;
  if (!top.ReadString("kind", &kind) || kind != "dynamics") throw InputError(path, "kind", "must be \"dynamics\"");
  return ReadDynamics(path, top);
}

void ApplyIdentifiedGravity(const DynamicsCalibration& c, mjModel* m, const Platform& platform, const std::string& path) {
  // Poses drawn over the joints' ranges: enough that the four moments are well determined and the
  // fit does not follow one region of the workspace.
  constexpr int kPoses = 200;
  const DataPtr data = MakeData(m);
  mjData* d = data.get();
  std::vector<double> jacobian(3 * m->nv);
  for (const ModelArm& arm : platform.RequireArms("a dynamics calibration")) {
    const ArmDynamicsCalibration* identified = c.arm(arm.name);
    if (!identified) throw InputError(path, "arm", "has no arm \"" + arm.name + "\" of the model");
    // gravity alone: the regressor at rest (friction and inertia make no torque there)
    const ArmDynamicsParameters difference = identified->Parameters() - ArmDynamicsParametersOf(m, arm);
    Eigen::Matrix<double, 3 * kPoses, kArmGravityMoments> a;
    Eigen::Matrix<double, 3 * kPoses, 1> b;
    std::mt19937 rng(1);
    mj_resetData(m, d);
    for (int pose = 0; pose < kPoses; ++pose) {
      for (int j = 0; j < kArmJoints; ++j) {
        const int joint = arm.joint[j];
        const bool limited = m->jnt_limited[joint] != 0;
        std::uniform_real_distribution<double> angle(limited ? m->jnt_range[2 * joint] : -std::numbers::pi,
                                                     limited ? m->jnt_range[2 * joint + 1] : std::numbers::pi);
        d->qpos[arm.qpos_adr[j]] = angle(rng);
      }
      mj_kinematics(m, d);
      mj_comPos(m, d);
      b.segment<3>(3 * pose) = ComputeArmDynamicsRegressor(m, d, arm, JointArray{}, JointArray{}) * difference;
      ArmGravityRegressor y;
      ComputeArmGravityRegressor(m, d, arm, jacobian.data(), &y);
      a.block<3, kArmGravityMoments>(3 * pose, 0) = y;
    }
    const Eigen::Matrix<double, kArmGravityMoments, 1> moments = a.colPivHouseholderQr().solve(b);
    AddArmGravityMoments(m, arm, {moments[0], moments[1], moments[2], moments[3]}, path);
  }
}

Calibration ReadCalibration(const std::string& path) {
  Calibration c;
  const toml::table table = ParseTomlFile(path);
  TomlTable top(path, &table);
  std::string kind;
  if (!top.ReadString("kind", &kind)) {
    c.kinematic = ReadKinematicCalibration(path);
    c.kinematic_path = path;
    return c;
  }
  if (kind != "dynamics") throw InputError(path, "kind", "is \"" + kind + "\"; a calibration file is kinematic (no kind) or \"dynamics\"");
  c.dynamics = ReadDynamics(path, top);
  if (!c.dynamics->kinematic_calibration.empty()) {
    const std::filesystem::path own(path);
    c.kinematic_path = (own.parent_path() / c.dynamics->kinematic_calibration).string();
    c.kinematic = ReadKinematicCalibration(c.kinematic_path);
  }
  return c;
}

}  // namespace dexmpc
