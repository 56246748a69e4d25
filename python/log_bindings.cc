// dexmpc.load_log: a log directory (docs/log-format.md) as Python values: each CSV file a dict of
// its columns (numpy arrays; a column with text, such as an event's, a list of str) and
// summary.json parsed.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dexmpc/core/error.h"
#include "python/bindings.h"
#include "python/csv_table.h"

namespace dexmpc::python {
namespace {

py::dict TableDict(const CsvTable& table, const std::string& path) {
  py::dict d;
  std::vector<double> numbers;
  for (size_t i = 0; i < table.columns.size(); ++i) {
    const std::vector<std::string>& cells = table.cells[i];
    if (ParseNumbers(cells, &numbers, path, table.columns[i])) {
      d[py::str(table.columns[i])] = ToArray(numbers.data(), {static_cast<py::ssize_t>(numbers.size())});
    } else {
      d[py::str(table.columns[i])] = py::cast(cells);
    }
  }
  return d;
}

py::dict LoadLog(const py::object& path) {
  namespace fs = std::filesystem;
  const std::string directory = PathString(path);
  if (!fs::is_directory(directory)) throw InputError(directory, "", "not a log directory (no such directory)");
  const fs::path dir(directory);
  if (!fs::is_regular_file(dir / "run.csv")) throw InputError((dir / "run.csv").string(), "", "required file is missing");
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, CsvTable>> tables;
  std::string summary;
  bool has_summary = false;
  {
    py::gil_scoped_release release;
    for (const fs::path& file : files) tables.emplace_back(file.stem().string(), ReadCsvTable(file.string()));
    if (fs::is_regular_file(dir / "summary.json")) {
      std::ifstream in(dir / "summary.json");
      std::stringstream text;
      text << in.rdbuf();
      summary = text.str();
      has_summary = true;
    }
  }
  py::dict log;
  for (const auto& [name, table] : tables) log[py::str(name)] = TableDict(table, (dir / (name + ".csv")).string());
  log["summary"] = py::none();
  if (has_summary) {
    try {
      log["summary"] = py::module_::import("json").attr("loads")(summary);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ValueError)) throw;
      throw InputError((dir / "summary.json").string(), "", std::string("not JSON (") + py::str(e.value()).cast<std::string>() + ")");
    }
  }
  return log;
}

}  // namespace

void BindLogLoading(py::module_& m) {
  m.def("load_log", &LoadLog, py::arg("directory"),
        R"(Reads a log directory (docs/log-format.md): a dict with one entry per CSV file, by name
without .csv ("run", "plans", "planner", "events", ...), each a dict of column name -> numpy
float array (nan where the log has nan) or, for a column with text (events' "event"), a list
of str; and "summary": summary.json as a dict, None when the directory has none.
InputError names the file when the directory, run.csv or a file's format is wrong.)");
}

}  // namespace dexmpc::python
