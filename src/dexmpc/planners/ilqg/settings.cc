#include "dexmpc/planners/ilqg/settings.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "dexmpc/core/error.h"
#include "dexmpc/task/custom_fields.h"

namespace dexmpc {
namespace {

struct Field {
  const char* key;
  std::function<void(double)> set;
  double min, max;
};

}  // namespace

std::vector<int> DifferentiatedKnots(int horizon, int skip) {
  std::vector<int> knots;
  if (horizon < 1) return knots;
  skip = std::max(1, skip);
  const int last = horizon - 1;
  for (int t = 0; t < last; t += skip) {
    if (t == 0 || last - t >= 0.5 * skip) knots.push_back(t);
  }
  knots.push_back(last);
  return knots;
}

IlqgSettings ReadIlqgSettings(const mjModel* m, const std::string& file) {
  IlqgSettings s;
  const std::vector<Field> fields = {
      {"horizon", [&](double v) { s.horizon = static_cast<int>(v); }, 2, 10000},
      {"timestep", [&](double v) { s.timestep = v; }, 0, 1},
      {"iterations", [&](double v) { s.iterations = static_cast<int>(v); }, 1, 1000},
      {"regularization_init", [&](double v) { s.regularization_init = v; }, 0, 1e12},
      {"regularization_min", [&](double v) { s.regularization_min = v; }, 0, 1e12},
      {"regularization_max", [&](double v) { s.regularization_max = v; }, 0, 1e20},
      {"regularization_factor", [&](double v) { s.regularization_factor = v; }, 1.0001, 100},
      {"line_search_steps", [&](double v) { s.line_search_steps = static_cast<int>(v); }, 1, 64},
      {"line_search_min_exponent", [&](double v) { s.line_search_min_exponent = v; }, -20, 0},
      {"line_search_batch", [&](double v) { s.line_search_batch = static_cast<int>(v); }, 0, 64},
      {"accept_ratio", [&](double v) { s.accept_ratio = v; }, -1, 1},
      {"fd_epsilon", [&](double v) { s.fd_epsilon = v; }, 1e-12, 1e-1},
      {"fd_centered", [&](double v) { s.fd_centered = static_cast<int>(v); }, 0, 1},
      {"mpr_tolerance", [&](double v) { s.mpr_tolerance = v; }, 0, 1},
      {"feedback_scale", [&](double v) { s.feedback_scale = v; }, 0, 10},
      {"derivative_skip", [&](double v) { s.derivative_skip = static_cast<int>(v); }, 1, 100},
      {"analytic_sphere_cylinder", [&](double v) { s.analytic_sphere_cylinder = v != 0; }, 0, 1},
  };
  std::vector<std::string> known;
  for (const Field& f : fields) known.push_back(std::string("planner:") + f.key);
  CheckNumericFields(m, "planner:", known, file);
  for (const Field& f : fields) {
    const std::string name = std::string("planner:") + f.key;
    const auto value = FindNumeric(m, name);
    if (!value) continue;
    if (!std::isfinite(*value) || *value < f.min || *value > f.max) {
      throw InputError(file, "<numeric name=\"" + name + "\">",
                       "value " + std::to_string(*value) + " is outside [" + std::to_string(f.min) +
                           ", " + std::to_string(f.max) + "]");
    }
    f.set(*value);
  }
  return s;
}

}  // namespace dexmpc
