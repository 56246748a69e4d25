#include "dexmpc/core/checked_file.h"

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <utility>

#include "dexmpc/core/error.h"

namespace dexmpc {

CheckedFile::CheckedFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
  if (!file_) throw InputError(path, "", std::string("cannot open for writing: ") + std::strerror(errno));
}

CheckedFile::~CheckedFile() {
  if (file_) std::fclose(file_);
}

CheckedFile::CheckedFile(CheckedFile&& other) noexcept
    : path_(std::move(other.path_)), file_(std::exchange(other.file_, nullptr)) {}

CheckedFile& CheckedFile::operator=(CheckedFile&& other) noexcept {
  if (this != &other) {
    if (file_) std::fclose(file_);
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, nullptr);
  }
  return *this;
}

void CheckedFile::Fail(int error) {
  std::fclose(file_);
  file_ = nullptr;  // nothing more goes to a file that lost data
  throw InputError(path_, "", std::string("write failed: ") + std::strerror(error ? error : EIO));
}

void CheckedFile::Printf(const char* format, ...) {
  if (!file_) return;
  va_list args;
  va_start(args, format);
  errno = 0;
  const int written = std::vfprintf(file_, format, args);
  va_end(args);
  if (written < 0 || std::ferror(file_)) Fail(errno);
}

void CheckedFile::Close() {
  if (!file_) return;
  errno = 0;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_);
  const int error = errno;
  if (failed) Fail(error);
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0) throw InputError(path_, "", std::string("write failed: ") + std::strerror(errno));
}

void WriteTextFile(const std::string& path, const std::string& text) {
  CheckedFile file(path);
  file.Printf("%s", text.c_str());
  file.Close();
}

}  // namespace dexmpc
