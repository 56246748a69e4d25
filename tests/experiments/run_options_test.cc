// The run options' table: every enum's names round-trip, a value outside a row's range or choices
// is refused naming the option and the bound, and the arguments the launcher forwards read back to
// the options they came from.
#include <algorithm>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dexmpc/experiments/run_options.h"
#include "../common/run_options_values.h"

namespace dexmpc {
namespace {

using ::testing::HasSubstr;

template <typename E>
void ExpectNamesRoundTrip() {
  std::set<std::string> seen;
  for (const auto& [value, name] : EnumNames<E>::kNames) {
    EXPECT_TRUE(seen.insert(name).second) << name << " names two values";
    EXPECT_TRUE(FromName<E>(name) == value) << name;
    EXPECT_STREQ(NameOf(value), name);
  }
  EXPECT_FALSE(FromName<E>("no-such-name").has_value());
  EXPECT_FALSE(FromName<E>("").has_value());
}

TEST(RunOptions, EveryEnumsNamesRoundTrip) {
  ExpectNamesRoundTrip<PlantKind>();
  ExpectNamesRoundTrip<StateSource>();
  ExpectNamesRoundTrip<WorldHiddenErrors>();
  ExpectNamesRoundTrip<SphereCylinderCollider>();
  ExpectNamesRoundTrip<AgentMode>();
}

TEST(RunOptions, EveryRowHasOneNameAndAFlagDerivedFromIt) {
  std::set<std::string> names, flags;
  for (const RunOption& r : RunOptionTable()) {
    EXPECT_TRUE(names.insert(r.name).second) << r.name;
    EXPECT_TRUE(flags.insert(CommandLineFlag(r)).second) << r.name;
    EXPECT_EQ(FindRunOption(r.name), &r);
    if (r.kind == RunOptionKind::kNumber || r.kind == RunOptionKind::kInteger) {
      EXPECT_LT(r.min, r.max) << r.name;
    }
  }
  EXPECT_EQ(CommandLineFlag(*FindRunOption("object_mass")), "--object-mass");
  EXPECT_EQ(CommandLineFlag(*FindRunOption("mass_identification")), "--no-mass-identification");
  EXPECT_EQ(FindRunOption("object-mass"), nullptr);
}

// The message SetRunOptionText throws for `text` ("" when it takes it).
std::string ErrorOf(const char* name, const std::string& text) {
  RunOptions o;
  try {
    SetRunOptionText(*FindRunOption(name), text, &o);
  } catch (const RunOptionError& e) {
    return e.what();
  }
  return "";
}

TEST(RunOptions, AValueOutsideTheRowIsRefusedNamingTheOptionAndTheBound) {
  EXPECT_EQ(ErrorOf("object_mass", "20"), "object_mass: 20 kg is above its maximum 10 kg");
  EXPECT_EQ(ErrorOf("object_mass", "0"), "object_mass: 0 kg is below its minimum 0.001 kg");
  EXPECT_EQ(ErrorOf("object_mass", "10"), "");
  EXPECT_EQ(ErrorOf("mocap_latency", "-0.001"), "mocap_latency: -0.001 s is below its minimum 0 s");
  EXPECT_EQ(ErrorOf("feedforward", "1.5"), "feedforward: 1.5 is above its maximum 1");
  EXPECT_EQ(ErrorOf("object_mass", "0.3kg"), "object_mass: '0.3kg' is not a number");
  EXPECT_EQ(ErrorOf("object_mass", "nan"), "object_mass: expected a number");
  EXPECT_EQ(ErrorOf("threads", "1.5"), "threads: 1.5 is not an integer");
  EXPECT_EQ(ErrorOf("threads", "0"), "threads: 0 is below its minimum 1");
  EXPECT_EQ(ErrorOf("plant", "wrold"), "plant: 'wrold' is none of world, planning, distributed");
  EXPECT_EQ(ErrorOf("mode", "fast"), "mode: 'fast' is none of lockstep, realtime");
  RunOptions o;
  EXPECT_THROW(SetRunOption(*FindRunOption("state"), 1.0, &o), RunOptionError);
  EXPECT_THROW(SetRunOption(*FindRunOption("object_mass"), std::string("1"), &o), RunOptionError);
}

TEST(RunOptions, ASetValueIsReadBackAsTheEnumItNames) {
  RunOptions o;
  SetRunOptionText(*FindRunOption("plant"), "distributed", &o);
  SetRunOptionText(*FindRunOption("state"), "truth", &o);
  SetRunOptionText(*FindRunOption("hidden_errors"), "none", &o);
  SetRunOptionText(*FindRunOption("sphere_cylinder"), "mujoco", &o);
  SetRunOptionText(*FindRunOption("mode"), "realtime", &o);
  SetRunOptionText(*FindRunOption("object_mass"), "0.25", &o);
  EXPECT_EQ(o.plant.plant, PlantKind::kDistributed);
  EXPECT_EQ(o.plant.state, StateSource::kTruth);
  EXPECT_EQ(o.plant.hidden_errors, WorldHiddenErrors::kNone);
  EXPECT_EQ(o.plant.sphere_cylinder, SphereCylinderCollider::kMuJoCo);
  EXPECT_TRUE(o.loop.mode == AgentMode::kRealTime);
  EXPECT_EQ(o.plant.variation.object_mass, 0.25);
}

TEST(RunOptions, ForwardedArgumentsReadBackToTheOptions) {
  const RunOptions given = EveryRunOptionOffItsDefault();
  const RunOptions defaults;
  for (const RunOption& r : RunOptionTable()) {
    EXPECT_NE(RunOptionText(r, given), RunOptionText(r, defaults)) << r.name << " is not set by its row";
  }
  RunOptions read;
  ReadRunOptionArguments(RunOptionArguments(given, kAllRunOptions), &read);
  EXPECT_EQ(read, given);
  EXPECT_EQ(read.plant.variation.object_mass, given.plant.variation.object_mass);  // to the bit
  EXPECT_FALSE(read.plant.identify_mass);
}

TEST(RunOptions, ValuesLeftToTheirSourceAreNotForwarded) {
  const RunOptions defaults;
  const std::vector<std::string> arguments = RunOptionArguments(defaults, kAllRunOptions);
  for (const char* absent : {"--object-mass", "--fingertip-friction", "--latency", "--mode", "--world",
                             "--no-mass-identification"}) {
    EXPECT_EQ(std::count(arguments.begin(), arguments.end(), absent), 0) << absent;
  }
  RunOptions read;
  ReadRunOptionArguments(arguments, &read);
  EXPECT_EQ(read, defaults);
  EXPECT_TRUE(std::isnan(read.plant.variation.object_mass));
  EXPECT_FALSE(read.loop.mode.has_value());
}

TEST(RunOptions, ArgumentsThatAreNoOptionAreRefused) {
  RunOptions o;
  EXPECT_THAT([&] { ReadRunOptionArguments({"--object-mas", "1"}, &o); },
              ::testing::ThrowsMessage<RunOptionError>(HasSubstr("--object-mas")));
  EXPECT_THAT([&] { ReadRunOptionArguments({"--object-mass"}, &o); },
              ::testing::ThrowsMessage<RunOptionError>(HasSubstr("missing")));
  EXPECT_THAT([&] { ReadRunOptionArguments({"--object-mass", "11"}, &o); },
              ::testing::ThrowsMessage<RunOptionError>(HasSubstr("above its maximum 10 kg")));
}

}  // namespace
}  // namespace dexmpc
