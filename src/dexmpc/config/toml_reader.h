/// \file
/// Reading dexmpc's TOML files (process configs, sweep specs, kinematic calibrations) through
/// toml++ with one kind of error: InputError(file, key's dotted path, problem and its line).
///
/// A TomlTable reads one table of a file by key. It remembers every key it was asked for, so that
/// RejectUnreadKeys() can refuse the ones nobody reads: a misspelt key is an error, not a setting
/// silently left at its default. Require* reads a key that must be there; Read* one that may be
/// absent (false, *out untouched). Numbers are finite and within [lo, hi].
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace dexmpc {

/// The file's tables. Throws InputError(path, "", "cannot be read") for a file that cannot be
/// opened, InputError(path, "line N", problem) for one that does not parse.
toml::table ParseTomlFile(const std::string& path);

/// "line N" of a node in its file.
std::string TomlLine(const toml::node& node);

class TomlTable {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// `table` may be null: a table the file does not have, whose every key is absent. `where` is the
  /// table's dotted path in the file ("" for the top level, "arm[2]", "faults").
  TomlTable(std::string path, const toml::table* table, std::string where = "");

  /// The sub-table `key` (absent: a table without keys). Throws when the key is not a table.
  TomlTable Table(const char* key);

  const toml::node* Find(const char* key);     ///< null when absent
  const toml::node& Require(const char* key);  ///< throws "missing" when absent

  double RequireNumber(const char* key, double lo = -kInf, double hi = kInf);
  bool ReadNumber(const char* key, double* out, double lo = -kInf, double hi = kInf);
  int64_t RequireInteger(const char* key, int64_t lo, int64_t hi);
  bool ReadInteger(const char* key, int64_t* out, int64_t lo, int64_t hi);
  std::string RequireString(const char* key);
  bool ReadString(const char* key, std::string* out);
  bool RequireBoolean(const char* key);
  /// A list of `size` finite numbers (size 0: any length).
  std::vector<double> RequireNumbers(const char* key, size_t size = 0);
  std::vector<std::string> RequireStrings(const char* key);
  bool ReadStrings(const char* key, std::vector<std::string>* out);

  /// The same checks on a node found otherwise (a list's item, a value of a free-form table),
  /// errors naming `key`.
  double NumberOf(const toml::node& node, const std::string& key, double lo = -kInf, double hi = kInf) const;
  int64_t IntegerOf(const toml::node& node, const std::string& key, int64_t lo, int64_t hi) const;

  /// Throws "unknown key" (or `kind`, e.g. "unknown section") naming the first key never asked for.
  void RejectUnreadKeys(const char* kind = "unknown key") const;

  /// The dotted path of a key of this table, as errors name it.
  std::string Key(const std::string& key) const;
  const std::string& path() const { return path_; }
  const toml::table* table() const { return table_; }

 private:
  std::string path_;
  const toml::table* table_;
  std::string where_;
  std::vector<std::string> read_;
};

}  // namespace dexmpc
