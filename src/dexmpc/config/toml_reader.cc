#include "dexmpc/config/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

std::string Format(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

// " in [lo, hi]" when bounded, else "".
std::string Range(double lo, double hi) {
  if (lo == -TomlTable::kInf && hi == TomlTable::kInf) return "";
  return " in [" + Format(lo) + ", " + Format(hi) + "]";
}

}  // namespace

toml::table ParseTomlFile(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const std::string problem(e.description());
    if (e.source().begin.line == 0 || problem.find("could not be opened") != std::string::npos) {
      throw InputError(path, "", "cannot be read (" + problem + ")");
    }
    throw InputError(path, "line " + std::to_string(e.source().begin.line), problem);
  }
}

std::string TomlLine(const toml::node& node) { return "line " + std::to_string(node.source().begin.line); }

TomlTable::TomlTable(std::string path, const toml::table* table, std::string where)
    : path_(std::move(path)), table_(table), where_(std::move(where)) {}

TomlTable TomlTable::Table(const char* key) {
  const toml::node* node = Find(key);
  if (node && !node->is_table()) throw InputError(path_, Key(key), "must be a table [" + Key(key) + "] (" + TomlLine(*node) + ")");
  return TomlTable(path_, node ? node->as_table() : nullptr, Key(key));
}

const toml::node* TomlTable::Find(const char* key) {
  if (std::find(read_.begin(), read_.end(), key) == read_.end()) read_.emplace_back(key);
  return table_ ? table_->get(key) : nullptr;
}

const toml::node& TomlTable::Require(const char* key) {
  const toml::node* node = Find(key);
  if (!node) throw InputError(path_, Key(key), "missing");
  return *node;
}

double TomlTable::NumberOf(const toml::node& node, const std::string& key, double lo, double hi) const {
  const std::optional<double> v = node.value<double>();
  if (!v || !std::isfinite(*v) || *v < lo || *v > hi) {
    throw InputError(path_, Key(key), "must be a finite number" + Range(lo, hi) + " (" + TomlLine(node) + ")");
  }
  return *v;
}

int64_t TomlTable::IntegerOf(const toml::node& node, const std::string& key, int64_t lo, int64_t hi) const {
  const std::optional<int64_t> v = node.is_integer() ? node.value<int64_t>() : std::nullopt;
  if (!v || *v < lo || *v > hi) {
    throw InputError(path_, Key(key), "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (" +
                                          TomlLine(node) + ")");
  }
  return *v;
}

double TomlTable::RequireNumber(const char* key, double lo, double hi) { return NumberOf(Require(key), key, lo, hi); }

bool TomlTable::ReadNumber(const char* key, double* out, double lo, double hi) {
  const toml::node* node = Find(key);
  if (node) *out = NumberOf(*node, key, lo, hi);
  return node != nullptr;
}

int64_t TomlTable::RequireInteger(const char* key, int64_t lo, int64_t hi) { return IntegerOf(Require(key), key, lo, hi); }

bool TomlTable::ReadInteger(const char* key, int64_t* out, int64_t lo, int64_t hi) {
  const toml::node* node = Find(key);
  if (node) *out = IntegerOf(*node, key, lo, hi);
  return node != nullptr;
}

std::string TomlTable::RequireString(const char* key) {
  Require(key);
  std::string out;
  ReadString(key, &out);
  return out;
}

bool TomlTable::ReadString(const char* key, std::string* out) {
  const toml::node* node = Find(key);
  if (!node) return false;
  const std::optional<std::string> v = node->value<std::string>();
  if (!v) throw InputError(path_, Key(key), "must be a string (" + TomlLine(*node) + ")");
  *out = *v;
  return true;
}

bool TomlTable::RequireBoolean(const char* key) {
  const toml::node& node = Require(key);
  const std::optional<bool> v = node.value<bool>();
  if (!v) throw InputError(path_, Key(key), "must be true or false (" + TomlLine(node) + ")");
  return *v;
}

std::vector<double> TomlTable::RequireNumbers(const char* key, size_t size) {
  const toml::node& node = Require(key);
  const toml::array* array = node.as_array();
  const std::string count = size ? std::to_string(size) + " " : "";
  if (!array || (size && array->size() != size)) {
    throw InputError(path_, Key(key), "must be a list of " + count + "numbers (" + TomlLine(node) + ")");
  }
  std::vector<double> out;
  for (const toml::node& item : *array) {
    const std::optional<double> v = item.value<double>();
    if (!v || !std::isfinite(*v)) throw InputError(path_, Key(key), "must hold finite numbers (" + TomlLine(item) + ")");
    out.push_back(*v);
  }
  return out;
}

std::vector<std::string> TomlTable::RequireStrings(const char* key) {
  Require(key);
  std::vector<std::string> out;
  ReadStrings(key, &out);
  return out;
}

bool TomlTable::ReadStrings(const char* key, std::vector<std::string>* out) {
  const toml::node* node = Find(key);
  if (!node) return false;
  const toml::array* array = node->as_array();
  if (!array) throw InputError(path_, Key(key), "must be a list of strings (" + TomlLine(*node) + ")");
  out->clear();
  for (const toml::node& item : *array) {
    const std::optional<std::string> v = item.value<std::string>();
    if (!v) throw InputError(path_, Key(key), "must be a list of strings (" + TomlLine(item) + ")");
    out->push_back(*v);
  }
  return true;
}

void TomlTable::RejectUnreadKeys(const char* kind) const {
  if (!table_) return;
  for (const auto& [key, node] : *table_) {
    const std::string name(key.str());
    if (std::find(read_.begin(), read_.end(), name) == read_.end()) {
      std::string known;
      for (const std::string& k : read_) known += (known.empty() ? "" : ", ") + k;
      throw InputError(path_, Key(name), std::string(kind) + " (" + TomlLine(node) + "; known: " + known + ")");
    }
  }
}

std::string TomlTable::Key(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

}  // namespace dexmpc
