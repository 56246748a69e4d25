#include "dexmpc/sweep/sweep_spec.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

using ::testing::HasSubstr;

std::string WriteSpec(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("dexmpc_spec_" + name + ".toml")).string();
  std::ofstream(path) << text;
  return path;
}

const char* kSpec = R"(
experiment = "push"
runs = 50
seed = 7
timeout_s = 60
args = ["--threads", "1"]
[parameters]
object_mass_kg = [0.1, 0.4]
planner_latency_ms = [10, 40]
fingertip_friction = 1.5
arm_push_arm = { choice = [0, 2] }
)";

TEST(SweepSpec, ReadsEveryKey) {
  const SweepSpec spec = ReadSweepSpec(WriteSpec("full", kSpec));
  EXPECT_EQ(spec.experiment, "push");
  EXPECT_EQ(spec.runs, 50);
  EXPECT_EQ(spec.seed, 7u);
  EXPECT_EQ(spec.timeout_s, 60);
  EXPECT_EQ(spec.args, (std::vector<std::string>{"--threads", "1"}));
  ASSERT_EQ(spec.parameters.size(), 4u);
  // sorted by name, as TOML tables are
  EXPECT_EQ(spec.parameters[0].name, "arm_push_arm");
  EXPECT_EQ(spec.parameters[0].choice, (std::vector<double>{0, 2}));
  EXPECT_EQ(spec.parameters[1].name, "fingertip_friction");
  EXPECT_EQ(spec.parameters[1].low, 1.5);
  EXPECT_EQ(spec.parameters[1].high, 1.5);
  EXPECT_EQ(spec.parameters[2].name, "object_mass_kg");
  EXPECT_EQ(spec.parameters[2].low, 0.1);
  EXPECT_EQ(spec.parameters[2].high, 0.4);
}

TEST(SweepSpec, DrawsAreReproducibleInRangeAndIndependentOfOtherParameters) {
  const SweepSpec spec = ReadSweepSpec(WriteSpec("draws", kSpec));
  SweepSpec fewer = spec;
  fewer.parameters.erase(fewer.parameters.begin() + 1);  // without fingertip_friction
  bool saw_choice[2] = {false, false};
  double mass_min = 1, mass_max = 0;
  for (int run = 0; run < spec.runs; ++run) {
    const std::vector<double> a = DrawRun(spec, run), b = DrawRun(spec, run);
    EXPECT_EQ(a, b);
    EXPECT_TRUE(a[0] == 0 || a[0] == 2) << a[0];
    saw_choice[a[0] == 2] = true;
    EXPECT_EQ(a[1], 1.5);
    EXPECT_GE(a[2], 0.1);
    EXPECT_LE(a[2], 0.4);
    EXPECT_GE(a[3], 10);
    EXPECT_LE(a[3], 40);
    mass_min = std::min(mass_min, a[2]);
    mass_max = std::max(mass_max, a[2]);
    const std::vector<double> c = DrawRun(fewer, run);
    EXPECT_EQ(c[0], a[0]);
    EXPECT_EQ(c[1], a[2]);
    EXPECT_EQ(c[2], a[3]);
  }
  EXPECT_TRUE(saw_choice[0] && saw_choice[1]);
  // 50 draws spread over the range
  EXPECT_LT(mass_min, 0.16);
  EXPECT_GT(mass_max, 0.34);
  // another seed draws other values
  SweepSpec reseeded = spec;
  reseeded.seed = 8;
  EXPECT_NE(DrawRun(reseeded, 0)[2], DrawRun(spec, 0)[2]);
  EXPECT_NE(DrawRun(spec, 1)[2], DrawRun(spec, 0)[2]);
}

TEST(SweepSpec, ArgumentsConvertUnits) {
  EXPECT_EQ(ParameterArguments("planner_latency_ms", 25), (std::vector<std::string>{"--latency", "0.025"}));
  EXPECT_EQ(ParameterArguments("object_radius_delta_mm", -2), (std::vector<std::string>{"--object-radius-delta", "-0.002"}));
  EXPECT_EQ(ParameterArguments("object_mass_kg", 0.3), (std::vector<std::string>{"--object-mass", "0.3"}));
  EXPECT_EQ(ParameterArguments("fingertip_friction", 0.7), (std::vector<std::string>{"--fingertip-friction", "0.7"}));
  EXPECT_EQ(ParameterArguments("mocap_noise_mm", 0.5), (std::vector<std::string>{"--mocap-noise", "0.0005"}));
  EXPECT_EQ(ParameterArguments("mocap_latency_ms", 30), (std::vector<std::string>{"--mocap-latency", "0.03"}));
  EXPECT_EQ(ParameterArguments("pd_gain_scale", 2), (std::vector<std::string>{"--pd-gain-scale", "2"}));
  EXPECT_EQ(ParameterArguments("object_push_n", 3), (std::vector<std::string>{"--object-push-force", "3"}));
  EXPECT_EQ(ParameterArguments("arm_push_arm", 2), (std::vector<std::string>{"--arm-push-arm", "2"}));
  EXPECT_EQ(SweepParameterNames().size(), 16u);
}

void ExpectError(const std::string& name, const std::string& text, const std::string& element,
                 const std::string& problem) {
  const std::string path = WriteSpec(name, text);
  try {
    ReadSweepSpec(path);
    ADD_FAILURE() << "no error for " << name;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_THAT(e.element(), HasSubstr(element)) << e.what();
    EXPECT_THAT(e.problem(), HasSubstr(problem)) << e.what();
  }
}

TEST(SweepSpec, BadFilesNameTheKeyAndProblem) {
  ExpectError("syntax", "experiment = \"push\"\nruns = = 3\n", "line 2", "");
  ExpectError("unknown_key", "experiment = \"push\"\nruns = 3\ncolour = 1\n", "colour", "unknown key");
  ExpectError("unknown_param", "experiment = \"push\"\nruns = 3\n[parameters]\nwind = [0, 1]\n", "parameters.wind",
              "unknown parameter");
  ExpectError("reversed", "experiment = \"push\"\nruns = 3\n[parameters]\nobject_mass_kg = [0.4, 0.1]\n",
              "parameters.object_mass_kg", "low end above");
  // a run option's range is its row's (experiments/run_options.h), in the option's unit
  ExpectError("outside", "experiment = \"push\"\nruns = 3\n[parameters]\nobject_mass_kg = [0, 0.1]\n",
              "parameters.object_mass_kg", "value 0: object_mass: 0 kg is below its minimum 0.001 kg");
  ExpectError("outside_mm", "experiment = \"push\"\nruns = 3\n[parameters]\nmocap_latency_ms = [0, 250]\n",
              "parameters.mocap_latency_ms", "value 250: mocap_latency: 0.25 s is above its maximum 0.2 s");
  ExpectError("outside_event", "experiment = \"push\"\nruns = 3\n[parameters]\nobject_push_n = [0, 101]\n",
              "parameters.object_push_n", "outside");
  ExpectError("push_only", "experiment = \"lift-drop\"\nruns = 3\n[parameters]\nobject_push_n = [1, 2]\n",
              "parameters.object_push_n", "push experiment only");
  ExpectError("integer", "experiment = \"push\"\nruns = 3\n[parameters]\narm_push_arm = [0, 3]\n",
              "parameters.arm_push_arm", "integer");
  ExpectError("no_runs", "experiment = \"push\"\n", "runs", "missing");
  ExpectError("timeout", "experiment = \"push\"\nruns = 2\ntimeout_s = 1e9\n", "timeout_s", "[1, 604800]");
  ExpectError("no_timeout", "experiment = \"push\"\nruns = 2\ntimeout_s = 0\n", "timeout_s", "[1, 604800]");
  ExpectError("runs_type", "experiment = \"push\"\nruns = \"many\"\n", "runs", "integer");
  ExpectError("args_type", "experiment = \"push\"\nruns = 2\nargs = [1]\n", "args", "strings");
  EXPECT_THROW(ReadSweepSpec("/nonexistent/spec.toml"), InputError);
}

}  // namespace
}  // namespace dexmpc
