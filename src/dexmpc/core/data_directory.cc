#include "dexmpc/core/data_directory.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

namespace dexmpc {
namespace {

namespace fs = std::filesystem;

// The installed data folder of a binary at `binary`, or empty: the prefix is the binary's folder's
// parent for P/bin, three folders up for P/lib/python3/dist-packages.
std::string InstalledDataDirectory(const fs::path& binary) {
  std::error_code error;
  const fs::path resolved = fs::canonical(binary, error);
  if (error) return {};
  const fs::path folder = resolved.parent_path();
  std::vector<fs::path> prefixes = {folder.parent_path()};
  if (folder.filename() == "dist-packages" && folder.parent_path().filename() == "python3") {
    prefixes.push_back(folder.parent_path().parent_path().parent_path());
  }
  for (const fs::path& prefix : prefixes) {
    const fs::path data = prefix / "share" / "dexmpc";
    if (fs::is_directory(data / "models", error)) return data.string();
  }
  return {};
}

std::string FindDataDirectory() {
  if (const char* given = std::getenv("DEXMPC_DATA_DIR"); given && *given) return given;
  // The object that holds this function: the Python module when it is loaded into python3, else
  // the program (whose name dladdr gives as argv[0]: /proc/self/exe is its real path).
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&FindDataDirectory), &info) != 0 && info.dli_fname &&
      std::string_view(info.dli_fname).find('/') != std::string_view::npos) {
    if (std::string data = InstalledDataDirectory(info.dli_fname); !data.empty()) return data;
  }
  if (std::string data = InstalledDataDirectory("/proc/self/exe"); !data.empty()) return data;
  return DEXMPC_SOURCE_DIR;
}

}  // namespace

const std::string& DataDirectory() {
  static const std::string directory = FindDataDirectory();
  return directory;
}

std::string DataPath(std::string_view relative) {
  std::string path = DataDirectory();
  path += '/';
  path += relative;
  return path;
}

}  // namespace dexmpc
