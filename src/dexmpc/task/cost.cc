#include "dexmpc/task/cost.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "dexmpc/core/error.h"
#include "dexmpc/task/custom_fields.h"

namespace dexmpc {
namespace {

constexpr std::string_view kCostPrefix = "cost:";

std::string Trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t\n\r");
  if (begin == std::string_view::npos) return "";
  const auto end = s.find_last_not_of(" \t\n\r");
  return std::string(s.substr(begin, end - begin + 1));
}

std::vector<std::string> Split(std::string_view s, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t end = std::min(s.find(separator, start), s.size());
    parts.push_back(Trim(s.substr(start, end - start)));
    start = end + 1;
  }
  return parts;
}

// Parses the data string of one cost term; throws InputError on any problem.
class TermParser {
 public:
  TermParser(const mjModel* m, const std::string& file, std::string name, std::string data)
      : m_(m), file_(file), element_("<text name=\"cost:" + name + "\">") {
    term_.name = std::move(name);
    term_.description = std::move(data);
  }

  CostTerm Parse() {
    bool has_weight = false, has_norm = false, has_p = false;
    std::string sensor_spec;
    std::string components_spec;
    for (const std::string& item : Split(term_.description, ';')) {
      if (item.empty()) continue;
      const size_t eq = item.find('=');
      const std::string key = Trim(item.substr(0, eq));
      const std::string value = eq == std::string::npos ? "" : Trim(item.substr(eq + 1));
      if (key == "control") {
        if (eq != std::string::npos) Fail("'control' takes no value");
        term_.is_control = true;
      } else if (key == "sensor") {
        sensor_spec = value;
      } else if (key == "components") {
        components_spec = value;
      } else if (key == "norm") {
        const auto norm = ParseNorm(value);
        if (!norm) {
          Fail("unknown norm '" + value + "' (known: quadratic, smooth_l2, smooth_abs, smooth_angle)");
        }
        term_.norm = *norm;
        has_norm = true;
      } else if (key == "p") {
        term_.p = Number(key, value);
        has_p = true;
      } else if (key == "weight") {
        term_.weight = Number(key, value);
        has_weight = true;
      } else {
        Fail("unknown key '" + key + "' (known: sensor, control, components, norm, p, weight)");
      }
    }
    if (!has_weight) Fail("missing 'weight'");
    if (!(term_.weight >= 0) || !std::isfinite(term_.weight)) {
      Fail("weight must be a finite number >= 0, not " + Format(term_.weight));
    }
    if (!has_norm) term_.norm = NormType::kQuadratic;
    if (NormIsSmoothed(term_.norm)) {
      if (!has_p) Fail(std::string("norm ") + NormName(term_.norm) + " needs a smoothing 'p' > 0");
      if (!(term_.p > 0)) Fail("p must be > 0, not " + Format(term_.p));
    }
    if (term_.is_control == !sensor_spec.empty()) {
      Fail("give exactly one of 'sensor=NAME' (or 'sensor=A - B') and 'control'");
    }
    std::vector<int> available;  // indices into sensordata or ctrl
    std::vector<int> minus_available;
    if (term_.is_control) {
      for (int i = 0; i < m_->nu; ++i) available.push_back(i);
    } else {
      ParseSensors(sensor_spec, &available, &minus_available);
    }
    SelectComponents(components_spec, available, minus_available);
    if (!NormAcceptsDim(term_.norm, term_.dim())) {
      Fail(std::string("norm ") + NormName(term_.norm) + " needs a residual of dimension " +
           NormDimRequirement(term_.norm) + ", this one has " + std::to_string(term_.dim()));
    }
    if (term_.dim() > kMaxNormDim) Fail("residual dimension exceeds " + std::to_string(kMaxNormDim));
    return term_;
  }

 private:
  [[noreturn]] void Fail(const std::string& problem) const { throw InputError(file_, element_, problem); }

  static std::string Format(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  double Number(const std::string& key, const std::string& value) const {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0') Fail("'" + key + "' must be a number, not '" + value + "'");
    return v;
  }

  int Sensor(const std::string& name) const {
    const int id = mj_name2id(m_, mjOBJ_SENSOR, name.c_str());
    if (id < 0) Fail("sensor '" + name + "' is not in the model");
    return id;
  }

  void ParseSensors(const std::string& spec, std::vector<int>* available,
                    std::vector<int>* minus_available) {
    // "A" or "A - B"
    const size_t minus = spec.find(" - ");
    const std::string a = Trim(spec.substr(0, minus));
    term_.sensor = Sensor(a);
    for (int i = 0; i < m_->sensor_dim[term_.sensor]; ++i) {
      available->push_back(m_->sensor_adr[term_.sensor] + i);
    }
    if (minus == std::string::npos) return;
    const std::string b = Trim(spec.substr(minus + 3));
    term_.minus_sensor = Sensor(b);
    if (m_->sensor_dim[term_.minus_sensor] != m_->sensor_dim[term_.sensor]) {
      Fail("sensors '" + a + "' (dimension " + std::to_string(m_->sensor_dim[term_.sensor]) +
           ") and '" + b + "' (dimension " + std::to_string(m_->sensor_dim[term_.minus_sensor]) +
           ") cannot be subtracted");
    }
    for (int i = 0; i < m_->sensor_dim[term_.minus_sensor]; ++i) {
      minus_available->push_back(m_->sensor_adr[term_.minus_sensor] + i);
    }
  }

  void SelectComponents(const std::string& spec, const std::vector<int>& available,
                        const std::vector<int>& minus_available) {
    if (spec.empty()) {
      term_.indices = available;
      term_.minus_indices = minus_available;
      return;
    }
    std::istringstream in(spec);
    std::string token;
    while (in >> token) {
      char* end = nullptr;
      const long c = std::strtol(token.c_str(), &end, 10);
      if (*end != '\0') Fail("component '" + token + "' is not an integer");
      if (c < 0 || c >= static_cast<long>(available.size())) {
        Fail("component " + token + " is out of range: the residual has " +
             std::to_string(available.size()) + " components (0.." +
             std::to_string(static_cast<long>(available.size()) - 1) + ")");
      }
      term_.indices.push_back(available[c]);
      if (!minus_available.empty()) term_.minus_indices.push_back(minus_available[c]);
    }
  }

  const mjModel* m_;
  const std::string& file_;
  std::string element_;
  CostTerm term_;
};

}  // namespace

Cost Cost::FromModel(const mjModel* m, const std::string& file) {
  Cost cost;
  cost.nu_ = m->nu;
  for (const TextField& field : TextFields(m)) {
    if (field.name.rfind(kCostPrefix, 0) != 0) continue;
    const std::string name = field.name.substr(kCostPrefix.size());
    if (name.empty()) throw InputError(file, "<text name=\"cost:\">", "the cost term has no name");
    cost.terms_.push_back(TermParser(m, file, name, field.data).Parse());
    cost.offsets_.push_back(cost.residual_dim_);
    cost.residual_dim_ += cost.terms_.back().dim();
  }
  if (cost.terms_.empty()) {
    throw InputError(file, "<custom>", "the model declares no cost term (<text name=\"cost:NAME\" data=\"...\"/>)");
  }
  return cost;
}

void Cost::Residuals(const double* sensordata, const double* ctrl, double* residuals) const {
  for (size_t t = 0; t < terms_.size(); ++t) {
    const CostTerm& term = terms_[t];
    double* r = residuals + offsets_[t];
    const double* source = term.is_control ? ctrl : sensordata;
    for (int i = 0; i < term.dim(); ++i) {
      r[i] = source[term.indices[i]];
      if (!term.minus_indices.empty()) r[i] -= sensordata[term.minus_indices[i]];
    }
  }
}

double Cost::Value(const double* residuals, double* term_values) const {
  double total = 0;
  for (size_t t = 0; t < terms_.size(); ++t) {
    const CostTerm& term = terms_[t];
    const double v =
        term.weight * EvaluateNorm(term.norm, term.p, residuals + offsets_[t], term.dim(), nullptr, nullptr);
    if (term_values) term_values[t] = v;
    total += v;
  }
  return total;
}

double Cost::FinalValue(const double* residuals, double* term_values) const {
  double total = 0;
  for (size_t t = 0; t < terms_.size(); ++t) {
    const CostTerm& term = terms_[t];
    double v = 0;
    if (!term.is_control) {
      v = term.weight * EvaluateNorm(term.norm, term.p, residuals + offsets_[t], term.dim(), nullptr, nullptr);
    }
    if (term_values) term_values[t] = v;
    total += v;
  }
  return total;
}

void Cost::Derivatives(const double* residuals, const double* sensor_x, const double* sensor_u,
                       int nx, bool include_control, CostWorkspace* workspace,
                       Eigen::Ref<Eigen::VectorXd> cx, Eigen::Ref<Eigen::VectorXd> cu,
                       Eigen::Ref<Eigen::MatrixXd> cxx, Eigen::Ref<Eigen::MatrixXd> cuu,
                       Eigen::Ref<Eigen::MatrixXd> cux) const {
  cx.setZero();
  cu.setZero();
  cxx.setZero();
  cuu.setZero();
  cux.setZero();
  workspace->Allocate(nx, nu_);
  const bool with_u = sensor_u && include_control;
  double gradient[kMaxNormDim];
  double hessian[kMaxNormDim * kMaxNormDim];
  for (size_t t = 0; t < terms_.size(); ++t) {
    const CostTerm& term = terms_[t];
    if (term.is_control && !include_control) continue;
    const int n = term.dim();
    EvaluateNorm(term.norm, term.p, residuals + offsets_[t], n, gradient, hessian);
    auto g = workspace->g.head(n);
    auto h = workspace->h.topLeftCorner(n, n);
    for (int i = 0; i < n; ++i) {
      g[i] = term.weight * gradient[i];
      for (int j = 0; j < n; ++j) h(i, j) = term.weight * hessian[i * n + j];
    }
    if (term.norm == NormType::kSmoothAngle) {
      // keep the Gauss-Newton Hessian positive semidefinite
      // n is 2 or 3: fixed-capacity matrices, no allocation
      using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
      const Small hn = h;
      const Eigen::SelfAdjointEigenSolver<Small> eigen(hn);
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> values = eigen.eigenvalues().cwiseMax(0.0);
      h = eigen.eigenvectors() * values.asDiagonal() * eigen.eigenvectors().transpose();
    }
    if (term.is_control) {
      // the residual is a selection of controls: its Jacobian is rows of the identity
      for (int i = 0; i < n; ++i) {
        cu[term.indices[i]] += g[i];
        for (int j = 0; j < n; ++j) cuu(term.indices[i], term.indices[j]) += h(i, j);
      }
      continue;
    }
    // the residual's Jacobians: the sensor's rows, less the minus sensor's
    auto jx = workspace->jx.topRows(n);
    auto ju = workspace->ju.topRows(n);
    for (int i = 0; i < n; ++i) {
      jx.row(i) = Eigen::Map<const Eigen::RowVectorXd>(sensor_x + term.indices[i] * nx, nx);
      if (with_u) ju.row(i) = Eigen::Map<const Eigen::RowVectorXd>(sensor_u + term.indices[i] * nu_, nu_);
      if (!term.minus_indices.empty()) {
        jx.row(i) -= Eigen::Map<const Eigen::RowVectorXd>(sensor_x + term.minus_indices[i] * nx, nx);
        if (with_u) ju.row(i) -= Eigen::Map<const Eigen::RowVectorXd>(sensor_u + term.minus_indices[i] * nu_, nu_);
      }
    }
    auto hjx = workspace->hjx.topRows(n);
    hjx.noalias() = h * jx;
    cx.noalias() += jx.transpose() * g;
    cxx.noalias() += jx.transpose() * hjx;
    if (with_u) {
      cu.noalias() += ju.transpose() * g;
      auto hju = workspace->hju.topRows(n);
      hju.noalias() = h * ju;
      cuu.noalias() += ju.transpose() * hju;
      cux.noalias() += ju.transpose() * hjx;
    }
  }
}

void CostWorkspace::Allocate(int nx, int nu) {
  if (jx.cols() == nx && ju.cols() == nu) return;
  g.resize(kMaxNormDim);
  h.resize(kMaxNormDim, kMaxNormDim);
  jx.resize(kMaxNormDim, nx);
  ju.resize(kMaxNormDim, nu);
  hjx.resize(kMaxNormDim, nx);
  hju.resize(kMaxNormDim, nu);
}

}  // namespace dexmpc
