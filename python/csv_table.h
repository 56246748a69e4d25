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

// The fields as numbers when every one of them is one (C locale; nan and inf included): true.
// False for a column of text (an event's): no field is a number. A column of numbers with a field
// that is not one, or a field that is a number cut short after its exponent's mark ("0.1e",
// "2e-"), throws InputError(path, "row K, column NAME", "'0.1e' is not a number"): a log cut
// mid-number is refused, not read as text.
bool ParseNumbers(const std::vector<std::string>& fields, std::vector<double>* values, const std::string& path,
                  const std::string& column);

}  // namespace dexmpc::python
