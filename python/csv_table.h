// A CSV file as the log format writes them (docs/log-format.md): a header row, fields separated by
// commas, whitespace around a field ignored, a field with a comma or a quote quoted ("" for a
// quote), blank lines ignored, every row as many fields as the header.
#pragma once

#include <string>
#include <vector>

namespace dexmpc::python {

struct CsvTable {
  std::vector<std::string> columns;             // the header's names
  std::vector<std::vector<std::string>> cells;  // per column, its fields, row by row
};

// Throws InputError naming the file (and the line): unreadable, no header row, an empty or
// repeated column name, a row of another width, an unterminated quote.
CsvTable ReadCsvTable(const std::string& path);

// The fields as numbers when every one of them is one (C locale; nan and inf included).
bool ParseNumbers(const std::vector<std::string>& fields, std::vector<double>* values);

}  // namespace dexmpc::python
