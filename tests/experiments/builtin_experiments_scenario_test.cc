// The built-in experiments run from their files through the command line (`dexmpc experiment NAME
// --hidden-errors none --threads 1`, lockstep) on three seeds: each run passes the experiment's
// own checks (summary.json's `checks`), and each figure stays under bounds derived from the
// figures measured over seeds 1-8. The runs are chaotic (contacts), so a change to the controller
// or the platform gives another draw of the same distribution; the bounds judge the distribution,
// not the bits:
//   - the median over the three seeds under 1.25 x the largest of seeds 1-8 (two of three runs
//     would have to be worse than any of the eight), and
//   - every seed under 2 x the largest of seeds 1-8.
// The experiments' own checks (e.g. lift-drop's holds under 5 mm RMS) are looser still; these
// bounds catch a controller that got worse by half or more well before it fails them.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/temp_path.h"

namespace dexmpc {
namespace {

// Seeds 1-3: any three draws do; these three's figures sit at 0.71-0.77 of the eight seeds'
// largest on average. Each run takes about 6 s of one core (one planner thread; rotate-90 about
// 10): three seeds of five experiments, about 105 s.
constexpr unsigned kSeeds[] = {1, 2, 3};
constexpr double kMedianMargin = 1.25;
constexpr double kEachMargin = 2.0;

// A figure of a summary and the largest it was over seeds 1-8 (the command above). The identified
// mass is judged by its error, |identified_mass_kg - object_mass_kg|. Figures that were 0 on all
// eight (recovered_after_s, the radius changes) are left to the experiments' checks.
struct Figure {
  const char* name;
  double largest_over_seeds_1_to_8;
};

struct Experiment {
  const char* name;
  std::vector<Figure> figures;
};

void PrintTo(const Experiment& experiment, std::ostream* out) { *out << experiment.name; }

const std::vector<Experiment>& Experiments() {
  static const std::vector<Experiment> experiments = {
      {"lift-drop",
       {{"error_rms_mm", 1.082},
        {"hold1_rms_mm", 1.082},
        {"hold1_max_mm", 1.55},
        {"hold2_rms_mm", 0.6866},
        {"hold2_max_mm", 1.693},
        {"hold1_tilt_max_deg", 3.357},
        {"settle_s", 0.54},
        {"estimate_position_rms_mm", 0.6645},
        {"estimate_orientation_rms_deg", 1.027},
        {"identified_mass_error_kg", 0.04572}}},
      {"track",
       {{"track_planar_rms_mm", 1.322},
        {"track_planar_max_mm", 3.928},
        {"track_height_rms_mm", 0.7659},
        {"track_height_max_mm", 2.23},
        {"estimate_position_rms_mm", 0.6546},
        {"estimate_orientation_rms_deg", 0.8954},
        {"identified_mass_error_kg", 0.0454}}},
      {"move-bases",
       {{"error_rms_mm", 1.699},
        {"error_max_mm", 3.179},
        {"estimate_position_rms_mm", 0.7281},
        {"estimate_orientation_rms_deg", 1.099},
        {"identified_mass_error_kg", 0.0459}}},
      {"push",
       {{"error_rms_mm", 1.25},
        {"arm_push_error_max_mm", 1.947},
        {"object_push_error_max_mm", 2.335},
        {"estimate_position_rms_mm", 0.6776},
        {"estimate_orientation_rms_deg", 0.983},
        {"identified_mass_error_kg", 0.04487}}},
      {"rotate-90",
       {{"yaw_hold_rms_deg", 2.157},
        {"yaw_turn_rms_deg", 3.367},
        {"height_turn_rms_mm", 0.9532},
        {"height_max_mm", 2.22},
        {"error_rms_mm", 2.085},
        {"estimate_position_rms_mm", 0.6289},
        {"estimate_orientation_rms_deg", 1.008},
        {"identified_mass_error_kg", 0.05342}}},
  };
  return experiments;
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return in ? nlohmann::json::parse(in) : nlohmann::json::object();
}

double FigureOf(const nlohmann::json& summary, const std::string& name) {
  if (name == "identified_mass_error_kg") {
    return std::abs(summary.at("identified_mass_kg").get<double>() - summary.at("object_mass_kg").get<double>());
  }
  return summary.at(name).get<double>();
}

// One run's summary, after checking that the run passed the experiment's own checks.
nlohmann::json RunExperiment(const std::string& name, unsigned seed) {
  const std::filesystem::path log = testing::TestTempPath("builtin-" + std::to_string(seed));
  std::filesystem::remove_all(log);
  const std::string command = std::string(DEXMPC_BINARY_DIR) + "/dexmpc experiment " + name +
                              " --hidden-errors none --threads 1 --no-report --seed " + std::to_string(seed) +
                              " --log " + log.string() + " > " + log.string() + ".out 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  const nlohmann::json summary = ReadJson(log / "summary.json");
  EXPECT_EQ(summary.value("experiment", ""), name);
  EXPECT_TRUE(summary.contains("checks") && summary["checks"].is_object() && !summary["checks"].empty())
      << name << " seed " << seed << ": no checks in " << summary.dump();
  if (summary.contains("checks")) {
    for (const auto& [check, result] : summary["checks"].items()) {
      EXPECT_TRUE(result.value("met", false)) << name << " seed " << seed << ": check " << check << " " << result.dump();
    }
  }
  EXPECT_TRUE(summary.value("passed", false)) << name << " seed " << seed;
  std::filesystem::remove_all(log);
  std::filesystem::remove(log.string() + ".out");
  return summary;
}

class BuiltInExperiment : public ::testing::TestWithParam<Experiment> {};

TEST_P(BuiltInExperiment, PassesItsChecksAndStaysUnderItsFiguresBoundsOverThreeSeeds) {
  const Experiment& experiment = GetParam();
  std::vector<nlohmann::json> summaries;
  for (const unsigned seed : kSeeds) summaries.push_back(RunExperiment(experiment.name, seed));
  if (HasFailure()) return;
  for (const Figure& figure : experiment.figures) {
    std::vector<double> values;
    for (size_t k = 0; k < summaries.size(); ++k) {
      ASSERT_TRUE(figure.name == std::string("identified_mass_error_kg") || summaries[k].contains(figure.name))
          << experiment.name << ": " << figure.name << " missing from " << summaries[k].dump();
      values.push_back(FigureOf(summaries[k], figure.name));
      EXPECT_LT(values.back(), kEachMargin * figure.largest_over_seeds_1_to_8)
          << experiment.name << " seed " << kSeeds[k] << ": " << figure.name;
    }
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    EXPECT_LT(values[values.size() / 2], kMedianMargin * figure.largest_over_seeds_1_to_8)
        << experiment.name << ": median of " << figure.name;
  }
}

// --set EVENT.KEY=VALUE: a malformed one, and one for an event the experiment does not have, stop
// the command before the run with a message that says what is wrong.
TEST(ExperimentCommand, RefusesBadEventSettings) {
  const auto run = [](const std::string& set, const std::string& expected) {
    const std::filesystem::path out = testing::TestTempPath("set", ".out");
    const std::string command = std::string(DEXMPC_BINARY_DIR) + "/dexmpc experiment push --no-report --log " +
                                out.string() + ".log --set '" + set + "' > " + out.string() + " 2>&1";
    EXPECT_NE(std::system(command.c_str()), 0) << command;
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(expected), std::string::npos) << set << ": " << text;
    std::filesystem::remove(out);
  };
  run("object-push.force", "is not EVENT.KEY=NUMBER");
  run("object-push.force=strong", "is not EVENT.KEY=NUMBER");
  run("shove.force=1", "event 'shove': no event has this id");
  run("object-push.force=-1", "event[0].force: must be a finite number");
}

INSTANTIATE_TEST_SUITE_P(Files, BuiltInExperiment, ::testing::ValuesIn(Experiments()), [](const auto& info) {
  std::string n = info.param.name;
  n.erase(std::remove(n.begin(), n.end(), '-'), n.end());
  return n;
});

}  // namespace
}  // namespace dexmpc
