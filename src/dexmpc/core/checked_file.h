/// \file
/// Files written with every write checked: a failed write (a full disk, a lost device) is an error
/// naming the file, never a log that silently ends early.
#pragma once

#include <cstdio>
#include <string>

namespace dexmpc {

/// A file open for writing, owned. Printf and Close throw InputError ("PATH: write failed:
/// REASON") when the C library reports a failed write; stdio buffers, so a failure may surface at
/// a later Printf or at Close. The destructor closes without throwing (a caller that must know
/// calls Close). Not thread-safe.
class CheckedFile {
 public:
  CheckedFile() = default;
  /// Opens (truncates) path; throws InputError "PATH: cannot open for writing: REASON".
  explicit CheckedFile(const std::string& path);
  ~CheckedFile();
  CheckedFile(CheckedFile&& other) noexcept;
  CheckedFile& operator=(CheckedFile&& other) noexcept;
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

  /// fprintf to the file, then checks it (nothing when closed).
  [[gnu::format(printf, 2, 3)]] void Printf(const char* format, ...);
  /// Flushes and closes; throws when the flush or any earlier write failed. Nothing after.
  void Close();

 private:
  void Fail(int error);
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// Writes `text` to path (replacing it), checked; throws InputError naming path.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace dexmpc
