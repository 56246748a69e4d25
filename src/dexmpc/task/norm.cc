#include "dexmpc/task/norm.h"

#include <cmath>

namespace dexmpc {

std::optional<NormType> ParseNorm(std::string_view name) {
  if (name == "quadratic") return NormType::kQuadratic;
  if (name == "smooth_l2") return NormType::kSmoothL2;
  if (name == "smooth_abs") return NormType::kSmoothAbs;
  if (name == "smooth_angle") return NormType::kSmoothAngle;
  return std::nullopt;
}

const char* NormName(NormType type) {
  switch (type) {
    case NormType::kQuadratic: return "quadratic";
    case NormType::kSmoothL2: return "smooth_l2";
    case NormType::kSmoothAbs: return "smooth_abs";
    case NormType::kSmoothAngle: return "smooth_angle";
  }
  return "unknown";
}

bool NormIsSmoothed(NormType type) { return type != NormType::kQuadratic; }

bool NormAcceptsDim(NormType type, int n) {
  if (type == NormType::kSmoothAngle) return n == 2 || n == 3;
  return n >= 1;
}

const char* NormDimRequirement(NormType type) { return type == NormType::kSmoothAngle ? "2 or 3" : "at least 1"; }

namespace {

double Quadratic(const double* r, int n, double* g, double* h) {
  double value = 0;
  for (int i = 0; i < n; ++i) value += r[i] * r[i];
  if (g) {
    for (int i = 0; i < n; ++i) g[i] = 2 * r[i];
  }
  if (h) {
    for (int i = 0; i < n * n; ++i) h[i] = 0;
    for (int i = 0; i < n; ++i) h[i * n + i] = 2;
  }
  return value;
}

double SmoothL2(double p, const double* r, int n, double* g, double* h) {
  double sq = p * p;
  for (int i = 0; i < n; ++i) sq += r[i] * r[i];
  const double s = std::sqrt(sq);
  if (g) {
    for (int i = 0; i < n; ++i) g[i] = r[i] / s;
  }
  if (h) {
    // (I - r r' / s^2) / s
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) h[i * n + j] = ((i == j ? 1.0 : 0.0) - r[i] * r[j] / sq) / s;
    }
  }
  return s - p;
}

double SmoothAbs(double p, const double* r, int n, double* g, double* h) {
  double value = 0;
  if (h) {
    for (int i = 0; i < n * n; ++i) h[i] = 0;
  }
  for (int i = 0; i < n; ++i) {
    const double s = std::sqrt(r[i] * r[i] + p * p);
    value += s - p;
    if (g) g[i] = r[i] / s;
    if (h) h[i * n + i] = p * p / (s * s * s);
  }
  return value;
}

double SmoothAngle3(double p, const double* r, double* g, double* h) {
  // theta = atan2(a, b), a = sqrt(r0^2 + r1^2 + p^2) - p, b = r2
  const double s = std::sqrt(r[0] * r[0] + r[1] * r[1] + p * p);
  const double a = s - p;
  const double b = r[2];
  const double q = a * a + b * b;
  const double theta = std::atan2(a, b);
  if (!g && !h) return theta;
  // first derivatives of theta in (a, b), and of a in (r0, r1)
  const double ta = b / q;
  const double tb = -a / q;
  const double a0 = r[0] / s;
  const double a1 = r[1] / s;
  if (g) {
    g[0] = ta * a0;
    g[1] = ta * a1;
    g[2] = tb;
  }
  if (h) {
    // second derivatives of theta in (a, b) and of a in (r0, r1)
    const double taa = -2 * a * b / (q * q);
    const double tbb = 2 * a * b / (q * q);
    const double tab = (a * a - b * b) / (q * q);
    const double a00 = (1 - a0 * a0) / s;
    const double a11 = (1 - a1 * a1) / s;
    const double a01 = -a0 * a1 / s;
    h[0] = taa * a0 * a0 + ta * a00;
    h[1] = taa * a0 * a1 + ta * a01;
    h[2] = tab * a0;
    h[3] = h[1];
    h[4] = taa * a1 * a1 + ta * a11;
    h[5] = tab * a1;
    h[6] = h[2];
    h[7] = h[5];
    h[8] = tbb;
  }
  return theta;
}

// n = 2 is n = 3 with the middle component zero: atan2(sqrt(r0^2 + p^2) - p, r1).
double SmoothAngle(double p, const double* r, int n, double* g, double* h) {
  if (n == 3) return SmoothAngle3(p, r, g, h);
  const double r3[3] = {r[0], 0.0, r[1]};
  double g3[3], h3[9];
  const double theta = SmoothAngle3(p, r3, g ? g3 : nullptr, h ? h3 : nullptr);
  if (g) {
    g[0] = g3[0];
    g[1] = g3[2];
  }
  if (h) {
    h[0] = h3[0];
    h[1] = h3[2];
    h[2] = h3[6];
    h[3] = h3[8];
  }
  return theta;
}

}  // namespace

double EvaluateNorm(NormType type, double p, const double* r, int n, double* gradient,
                    double* hessian) {
  switch (type) {
    case NormType::kQuadratic: return Quadratic(r, n, gradient, hessian);
    case NormType::kSmoothL2: return SmoothL2(p, r, n, gradient, hessian);
    case NormType::kSmoothAbs: return SmoothAbs(p, r, n, gradient, hessian);
    case NormType::kSmoothAngle: return SmoothAngle(p, r, n, gradient, hessian);
  }
  return 0;
}

}  // namespace dexmpc
