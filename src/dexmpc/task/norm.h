/// \file
/// Norms that turn a residual vector r into a scalar cost n(r), with derivatives.
///
/// ```
///   quadratic     n = r'r
///   smooth_l2     n = sqrt(r'r + p^2) - p                      (~|r| away from 0, smooth at 0)
///   smooth_abs    n = sum_i sqrt(r_i^2 + p^2) - p              (~sum |r_i|)
///   smooth_angle  n = atan2(sqrt(r0^2 + r1^2 + p^2) - p, r2)   (r in R^3: the angle between r and
///                                                               the axis of its last component;
///                 n = atan2(sqrt(r0^2 + p^2) - p, r1)          r in R^2 likewise, in the plane)
/// ```
/// docs/task-format.md is the contract for these formulas.
#pragma once

#include <optional>
#include <string_view>

namespace dexmpc {

enum class NormType { kQuadratic, kSmoothL2, kSmoothAbs, kSmoothAngle };

std::optional<NormType> ParseNorm(std::string_view name);
const char* NormName(NormType type);

/// True when the norm needs a smoothing parameter p > 0.
bool NormIsSmoothed(NormType type);

/// Whether a norm takes a residual of dimension n, and the dimensions it takes, for errors.
bool NormAcceptsDim(NormType type, int n);
const char* NormDimRequirement(NormType type);

/// Returns n(r) for r of dimension n. When gradient is not null, writes dn/dr (n values); when
/// hessian is not null, writes d2n/dr2 (n x n, row-major). Needs n <= kMaxNormDim.
double EvaluateNorm(NormType type, double p, const double* r, int n, double* gradient,
                    double* hessian);

inline constexpr int kMaxNormDim = 64;

}  // namespace dexmpc
