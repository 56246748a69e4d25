#include "python/csv_table.h"

#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "dexmpc/core/error.h"

namespace dexmpc::python {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t'; }

// One field as it is read: its text and, when it began with a quote, how much of it the quotes
// hold (trailing whitespace is trimmed only after that).
struct Field {
  std::string text;
  bool quoted = false;
  size_t quoted_length = 0;

  std::string Finish() const {
    size_t begin = 0, end = text.size();
    if (!quoted) {
      while (begin < end && IsSpace(text[begin])) ++begin;
    }
    while (end > std::max(begin, quoted_length) && IsSpace(text[end - 1])) --end;
    return text.substr(begin, end - begin);
  }
};

}  // namespace

CsvTable ReadCsvTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 byte order mark

  CsvTable table;
  std::vector<std::string> record;
  bool record_has_text = false;
  Field field;
  bool in_quotes = false;
  int line = 1, record_line = 1;

  auto end_field = [&] {
    record.push_back(field.Finish());
    record_has_text = record_has_text || field.quoted || !record.back().empty();
    field = Field{};
  };
  auto end_record = [&] {
    end_field();
    if (record_has_text) {
      if (table.columns.empty()) {
        std::set<std::string> seen;
        for (const std::string& name : record) {
          if (name.empty()) throw InputError(path, "header", "empty column name");
          if (!seen.insert(name).second) throw InputError(path, "header", "repeated column " + name);
        }
        table.columns = record;
        table.cells.resize(record.size());
      } else if (record.size() != table.columns.size()) {
        throw InputError(path, "line " + std::to_string(record_line),
                         std::to_string(record.size()) + " fields, but the header has " +
                             std::to_string(table.columns.size()));
      } else {
        for (size_t i = 0; i < record.size(); ++i) table.cells[i].push_back(std::move(record[i]));
      }
    }
    record.clear();
    record_has_text = false;
    record_line = line;
  };

  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field.text += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
        field.quoted_length = field.text.size();
      } else {
        if (c == '\n') ++line;
        field.text += c;
      }
    } else if (c == '"' && !field.quoted && field.Finish().empty()) {
      field.text.clear();
      field.quoted = true;
      in_quotes = true;
    } else if (c == ',') {
      end_field();
    } else if (c == '\n') {
      ++line;
      end_record();
    } else if (c != '\r') {
      field.text += c;
    }
  }
  if (in_quotes) throw InputError(path, "line " + std::to_string(record_line), "unterminated quote");
  end_record();
  if (table.columns.empty()) throw InputError(path, "", "empty file (no header row)");
  return table;
}

bool ParseNumbers(const std::vector<std::string>& fields, std::vector<double>* values, const std::string& path,
                  const std::string& column) {
  values->resize(fields.size());
  int numbers = 0;
  int bad = -1;  // the first field that is no number
  bool cut = false;
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string& f = fields[i];
    const char* end = f.data() + f.size();
    const auto [ptr, ec] = std::from_chars(f.data(), end, (*values)[i]);
    if (!f.empty() && ec == std::errc() && ptr == end) {
      ++numbers;
      continue;
    }
    if (bad < 0) bad = static_cast<int>(i);
    // a number cut after its exponent's mark: what is left is "e", "e+" or "e-"
    const std::string_view rest(ptr, end - ptr);
    if (ec == std::errc() && ptr != f.data() && (rest[0] == 'e' || rest[0] == 'E') &&
        rest.find_first_not_of("+-", 1) == std::string_view::npos) {
      bad = static_cast<int>(i);
      cut = true;
      break;
    }
  }
  if (bad < 0) return true;
  if (numbers == 0 && !cut) return false;  // a column of text
  throw InputError(path, "row " + std::to_string(bad + 1) + ", column " + column, "'" + fields[bad] + "' is not a number");
}

}  // namespace dexmpc::python
