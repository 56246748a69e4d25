// For the tests that run the built `dexmpc` program: where it is, and a file it wrote as text.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dexmpc::testing {

// The program of this build tree.
inline const std::string kDexmpcProgram = std::string(DEXMPC_BINARY_DIR) + "/dexmpc";

// A file's whole text ("" when it cannot be read).
inline std::string ReadText(const std::filesystem::path& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

}  // namespace dexmpc::testing
