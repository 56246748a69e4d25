#include "dexmpc/calibration/kinematic_calibration.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include <toml++/toml.h>

#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"

namespace dexmpc {
namespace {

constexpr int kFormatVersion = 1;
constexpr double kDeg = std::numbers::pi / 180;
constexpr double kMm = 1e-3;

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

class Reader {
 public:
  Reader(const std::string& path, const toml::table& table, std::string where)
      : path_(path), table_(table), where_(std::move(where)) {}

  const toml::node& Node(const char* key) const {
    const toml::node* node = table_.get(key);
    if (!node) throw InputError(path_, Key(key), "missing");
    return *node;
  }
  double Scalar(const char* key, double unit) const {
    const toml::node& node = Node(key);
    const std::optional<double> v = node.value<double>();
    if (!v || !std::isfinite(*v)) throw InputError(path_, Key(key), "must be a finite number (" + Line(node) + ")");
    return *v * unit;
  }
  int Integer(const char* key) const {
    const toml::node& node = Node(key);
    const std::optional<int64_t> v = node.value<int64_t>();
    if (!v || *v < 0) throw InputError(path_, Key(key), "must be a non-negative integer (" + Line(node) + ")");
    return static_cast<int>(*v);
  }
  std::string String(const char* key) const {
    const toml::node& node = Node(key);
    const std::optional<std::string> v = node.value<std::string>();
    if (!v) throw InputError(path_, Key(key), "must be a string (" + Line(node) + ")");
    return *v;
  }
  bool Boolean(const char* key) const {
    const toml::node& node = Node(key);
    const std::optional<bool> v = node.value<bool>();
    if (!v) throw InputError(path_, Key(key), "must be true or false (" + Line(node) + ")");
    return *v;
  }
  template <typename Vector>
  void Numbers(const char* key, double unit, int n, Vector* out) const {
    const toml::node& node = Node(key);
    const toml::array* array = node.as_array();
    if (!array || static_cast<int>(array->size()) != n) {
      throw InputError(path_, Key(key), "must be a list of " + std::to_string(n) + " numbers (" + Line(node) + ")");
    }
    for (int k = 0; k < n; ++k) {
      const std::optional<double> v = (*array)[k].value<double>();
      if (!v || !std::isfinite(*v)) throw InputError(path_, Key(key), "must hold finite numbers (" + Line(node) + ")");
      (*out)[k] = *v * unit;
    }
  }
  std::vector<std::string> StringList(const char* key) const {
    const toml::node& node = Node(key);
    const toml::array* array = node.as_array();
    if (!array) throw InputError(path_, Key(key), "must be a list of strings (" + Line(node) + ")");
    std::vector<std::string> out;
    for (const toml::node& item : *array) {
      const std::optional<std::string> v = item.value<std::string>();
      if (!v) throw InputError(path_, Key(key), "must be a list of strings (" + Line(node) + ")");
      out.push_back(*v);
    }
    return out;
  }
  std::string Key(const char* key) const { return where_.empty() ? key : where_ + "." + key; }

 private:
  static std::string Line(const toml::node& node) { return "line " + std::to_string(node.source().begin.line); }
  const std::string& path_;
  const toml::table& table_;
  std::string where_;
};

}  // namespace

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

void RequireSameArms(const KinematicCalibration& calibration, int num_arms, const std::string& path) {
  if (static_cast<int>(calibration.arms.size()) != num_arms) {
    throw InputError(path, "arm", "has " + std::to_string(calibration.arms.size()) + " arms; the model has " +
                                      std::to_string(num_arms) + ": a calibration of another model?");
  }
  for (int i = 0; i < num_arms; ++i) {
    const std::string name = "arm" + std::to_string(i);
    if (!calibration.arm(name)) {
      throw InputError(path, "arm", "has no arm named " + name + ": a calibration of another model?");
    }
  }
}

}  // namespace

std::vector<ArmCalibration> EncoderCalibrations(const KinematicCalibration& calibration, int num_arms,
                                                const std::string& path) {
  RequireSameArms(calibration, num_arms, path);
  std::vector<ArmCalibration> out;
  for (int i = 0; i < num_arms; ++i) {
    out.push_back(EncoderCalibrationFor(PlatformCalibration(i), *calibration.arm("arm" + std::to_string(i))));
  }
  return out;
}

void ApplyToModel(const KinematicCalibration& calibration, mjModel* m, const std::string& path) {
  const int num_arms = CountArms(m);
  RequireSameArms(calibration, num_arms, path);
  for (int i = 0; i < num_arms; ++i) {
    const ArmKinematicCalibration& arm = *calibration.arm("arm" + std::to_string(i));
    const ArmChain chain = ReadArmChain(m, i, path);
    const std::string prefix = arm.name + "_";
    const int tip_site = mj_name2id(m, mjOBJ_SITE, (prefix + "tip").c_str());
    const int marker = mj_name2id(m, mjOBJ_SITE, (prefix + "tip_marker").c_str());
    const int tip_geom = mj_name2id(m, mjOBJ_GEOM, (prefix + "tip").c_str());
    Eigen::Map<Eigen::Vector3d>(m->site_pos + 3 * tip_site) = arm.fingertip;
    Eigen::Map<Eigen::Vector3d>(m->site_pos + 3 * marker) = arm.tip_marker;
    if (tip_geom >= 0) Eigen::Map<Eigen::Vector3d>(m->geom_pos + 3 * tip_geom) = arm.fingertip;
    // the turntable in its base's frame: offset + R_tilt pos, R_tilt rot (arm_chain.h)
    const Eigen::Matrix3d tilt = AxisRotation<double>(Eigen::Vector3d::UnitX(), arm.base_tilt.x()) *
                                 AxisRotation<double>(Eigen::Vector3d::UnitY(), arm.base_tilt.y());
    const int turntable = mj_name2id(m, mjOBJ_BODY, (prefix + "turntable").c_str());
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
  std::ofstream file(path);
  file << out.str();
  if (!file.good()) throw InputError(path, "", "cannot be written");
}

KinematicCalibration ReadKinematicCalibration(const std::string& path) {
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const std::string problem(e.description());
    if (problem.find("File could not be opened") != std::string::npos) throw InputError(path, "", "cannot be read");
    throw InputError(path, "line " + std::to_string(e.source().begin.line), problem);
  }
  const Reader top(path, table, "");
  KinematicCalibration c;
  const int version = top.Integer("version");
  if (version != kFormatVersion) {
    throw InputError(path, "version", "is " + std::to_string(version) + "; this dexmpc reads version " +
                                          std::to_string(kFormatVersion));
  }
  c.model = top.String("model");
  c.mocap_latency = top.Scalar("mocap_latency_ms", 1e-3);
  c.mocap_latency_std = top.Scalar("mocap_latency_std_ms", 1e-3);
  c.latency_fitted = top.Boolean("latency_fitted");
  c.iterations = top.Integer("iterations");
  const toml::array* arms = table.get("arm") ? table.get("arm")->as_array() : nullptr;
  if (!arms || arms->empty()) throw InputError(path, "arm", "missing: the file has no [[arm]] table");
  for (size_t i = 0; i < arms->size(); ++i) {
    const toml::table* t = (*arms)[i].as_table();
    const std::string where = "arm[" + std::to_string(i) + "]";
    if (!t) throw InputError(path, where, "must be a table ([[arm]])");
    const Reader r(path, *t, where);
    ArmKinematicCalibration a;
    a.name = r.String("name");
    if (c.arm(a.name)) throw InputError(path, r.Key("name"), "\"" + a.name + "\" appears twice");
    r.Numbers("jig_deg", kDeg, 3, &a.jig);
    r.Numbers("encoder_offset_deg", kDeg, 3, &a.encoder_offset);
    r.Numbers("encoder_offset_std_deg", kDeg, 3, &a.encoder_offset_std);
    r.Numbers("ratio_scale", 1, 3, &a.ratio_scale);
    for (double k : a.ratio_scale) {
      if (!(k > 0.5 && k < 2)) throw InputError(path, r.Key("ratio_scale"), "must lie in (0.5, 2)");
    }
    r.Numbers("ratio_scale_std", 1, 3, &a.ratio_scale_std);
    r.Numbers("tip_marker_mm", kMm, 3, &a.tip_marker);
    r.Numbers("tip_marker_std_mm", kMm, 3, &a.tip_marker_std);
    r.Numbers("fingertip_mm", kMm, 3, &a.fingertip);
    r.Numbers("base_offset_mm", kMm, 3, &a.base_offset);
    r.Numbers("base_offset_std_mm", kMm, 3, &a.base_offset_std);
    r.Numbers("base_tilt_deg", kDeg, 2, &a.base_tilt);
    r.Numbers("base_tilt_std_deg", kDeg, 2, &a.base_tilt_std);
    a.residual_rms = r.Scalar("residual_rms_mm", kMm);
    a.validation_rms = r.Scalar("validation_rms_mm", kMm);
    a.validation_max = r.Scalar("validation_max_mm", kMm);
    a.nominal_validation_rms = r.Scalar("nominal_validation_rms_mm", kMm);
    a.validation_noise = r.Scalar("validation_noise_mm", kMm);
    a.validation_kinematic_rms = r.Scalar("validation_kinematic_rms_mm", kMm);
    a.fit_observations = r.Integer("fit_observations");
    a.validation_observations = r.Integer("validation_observations");
    a.outliers = r.Integer("outliers");
    a.fixed = r.StringList("fixed");
    a.warnings = r.StringList("warnings");
    c.arms.push_back(std::move(a));
  }
  return c;
}

}  // namespace dexmpc
