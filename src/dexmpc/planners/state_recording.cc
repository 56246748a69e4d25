#include "dexmpc/planners/state_recording.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "dexmpc/core/error.h"

namespace dexmpc {

void WritePlannerStates(const std::string& path, const std::string& comment, const std::vector<PlannerState>& states) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw InputError(path, "", "cannot write the file");
  std::fprintf(f, "# %s\n", comment.c_str());
  for (const PlannerState& s : states) {
    std::fprintf(f, "%.17g", s.time);
    for (const std::vector<double>* v : {&s.state, &s.mocap_pos, &s.mocap_quat}) {
      for (double x : *v) std::fprintf(f, ",%.17g", x);
    }
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

std::vector<PlannerState> ReadPlannerStates(const mjModel* m, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot read the file");
  PlannerState layout;
  layout.Allocate(m);
  const size_t expected = 1 + layout.state.size() + layout.mocap_pos.size() + layout.mocap_quat.size();
  std::vector<PlannerState> states;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) {
      size_t used = 0;
      try {
        values.push_back(std::stod(field, &used));
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != field.size()) throw InputError(path, "line " + std::to_string(number), "not a number: '" + field + "'");
    }
    if (values.size() != expected) {
      throw InputError(path, "line " + std::to_string(number),
                       std::to_string(values.size()) + " values where the model needs " + std::to_string(expected));
    }
    PlannerState s = layout;
    s.time = values[0];
    const double* v = values.data() + 1;
    for (std::vector<double>* out : {&s.state, &s.mocap_pos, &s.mocap_quat}) {
      std::copy(v, v + out->size(), out->begin());
      v += out->size();
    }
    states.push_back(std::move(s));
  }
  if (states.empty()) throw InputError(path, "", "no states");
  return states;
}

}  // namespace dexmpc
