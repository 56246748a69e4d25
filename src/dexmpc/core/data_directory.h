/// \file
/// Where dexmpc's data is read from: models/ (the tasks, worlds and built-in experiments), configs/,
/// sweeps/ and tools/report/ (the report's scripts).
#pragma once

#include <string>
#include <string_view>

namespace dexmpc {

/// The folder that holds models/, configs/, sweeps/ and tools/report/, found once per process, in
/// this order:
///   1. $DEXMPC_DATA_DIR, when it is set and not empty (a moved install, or a lab's own models);
///   2. the installed tree of the binary this code is linked into: P/share/dexmpc for the program
///      P/bin/dexmpc or the Python module P/lib/python3/dist-packages/dexmpc*.so, when that folder
///      has models/ (`cmake --install BUILD --prefix P` puts them there);
///   3. the source tree the library was built from (a build tree's program, its tests, and a
///      program of a lab's own that links the libraries).
///
/// Thread-safe. Never throws: a path that does not exist is reported by whoever opens a file in it.
const std::string& DataDirectory();

/// DataDirectory() + "/" + relative, e.g. DataPath("models/phantom_lift/task.xml").
std::string DataPath(std::string_view relative);

}  // namespace dexmpc
