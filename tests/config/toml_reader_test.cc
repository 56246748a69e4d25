#include "dexmpc/config/toml_reader.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "../common/input_error.h"

namespace dexmpc {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("dexmpc_toml_reader_" + name + ".toml")).string();
  std::ofstream(path) << text;
  return path;
}

using testing::InputErrorOf;

TEST(TomlReader, ReadsRequiredAndOptionalKeysOfNestedTables) {
  const std::string path = Write("good", "name = \"a\"\nruns = 3\n[gains]\nkd = [0.6, 0.6, 0.15]\non = true\n");
  const toml::table root = ParseTomlFile(path);
  TomlTable top(path, &root);
  EXPECT_EQ(top.RequireString("name"), "a");
  EXPECT_EQ(top.RequireInteger("runs", 1, 10), 3);
  double absent = 7;
  EXPECT_FALSE(top.ReadNumber("rate", &absent));
  EXPECT_EQ(absent, 7);  // untouched
  TomlTable gains = top.Table("gains");
  EXPECT_EQ(gains.RequireNumbers("kd", 3), (std::vector<double>{0.6, 0.6, 0.15}));
  EXPECT_TRUE(gains.RequireBoolean("on"));
  EXPECT_EQ(gains.Key("kd"), "gains.kd");
  EXPECT_NO_THROW(gains.RejectUnreadKeys());
  EXPECT_NO_THROW(top.RejectUnreadKeys());
  // a table the file does not have: every key absent
  TomlTable none = top.Table("faults");
  EXPECT_EQ(none.table(), nullptr);
  EXPECT_FALSE(none.ReadNumber("loss", &absent));
}

TEST(TomlReader, ErrorsNameTheFileTheKeyAndItsLine) {
  const std::string path = Write("bad", "runs = 0\nrate = \"fast\"\n[gains]\nkd = [1, 2]\n");
  const toml::table root = ParseTomlFile(path);
  TomlTable top(path, &root);
  EXPECT_EQ(InputErrorOf([&] { top.RequireInteger("runs", 1, 10); }), path + ": runs: must be an integer in [1, 10] (line 1)");
  EXPECT_EQ(InputErrorOf([&] { top.RequireNumber("rate", 0, 5); }), path + ": rate: must be a finite number in [0, 5] (line 2)");
  EXPECT_EQ(InputErrorOf([&] { top.RequireString("name"); }), path + ": name: missing");
  EXPECT_EQ(InputErrorOf([&] { top.Table("runs"); }), path + ": runs: must be a table [runs] (line 1)");
  TomlTable gains = top.Table("gains");
  EXPECT_EQ(InputErrorOf([&] { gains.RequireNumbers("kd", 3); }), path + ": gains.kd: must be a list of 3 numbers (line 4)");
}

TEST(TomlReader, AKeyNobodyReadIsAnError) {
  const std::string path = Write("unread", "runs = 2\nrusn = 3\n");
  const toml::table root = ParseTomlFile(path);
  TomlTable top(path, &root);
  top.RequireInteger("runs", 1, 10);
  const std::string e = InputErrorOf([&] { top.RejectUnreadKeys(); });
  EXPECT_NE(e.find(path + ": rusn: unknown key (line 2; known: runs)"), std::string::npos) << e;
}

TEST(TomlReader, SyntaxErrorsAndMissingFiles) {
  const std::string bad = Write("syntax", "a = 1\nb = = 2\n");
  const std::string e = InputErrorOf([&] { ParseTomlFile(bad); });
  EXPECT_NE(e.find(bad + ": line 2: "), std::string::npos) << e;
  const std::string missing = InputErrorOf([] { ParseTomlFile("/nonexistent/x.toml"); });
  EXPECT_NE(missing.find("/nonexistent/x.toml: cannot be read"), std::string::npos) << missing;
}

}  // namespace
}  // namespace dexmpc
