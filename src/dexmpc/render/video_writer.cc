#include "dexmpc/render/video_writer.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "dexmpc/render/render_error.h"

extern char** environ;

namespace dexmpc {
namespace {

std::string Errno(int error) { return std::strerror(error); }

}  // namespace

VideoWriter::VideoWriter(const std::string& path, const VideoSettings& settings)
    : path_(path), settings_(settings) {
  const auto fail = [&](const std::string& problem) {
    throw RenderError("video " + path + ": " + problem);
  };
  if (settings.width <= 0 || settings.height <= 0 || settings.width % 2 || settings.height % 2) {
    fail("the frame size must be positive and even (yuv420p), not " +
         std::to_string(settings.width) + "x" + std::to_string(settings.height));
  }
  if (!(settings.fps > 0)) fail("fps must be positive");
  {
    // a clear error now rather than ffmpeg's later
    std::FILE* probe = std::fopen(path.c_str(), "wb");
    if (!probe) fail("cannot write the file: " + Errno(errno));
    std::fclose(probe);
  }

  std::ostringstream size, fps;
  size << settings.width << "x" << settings.height;
  fps << settings.fps;
  const std::vector<std::string> args = {settings.ffmpeg,
                                         "-y",
                                         "-hide_banner",
                                         "-nostats",
                                         "-loglevel",
                                         "error",
                                         "-f",
                                         "rawvideo",
                                         "-pix_fmt",
                                         "rgb24",
                                         "-s",
                                         size.str(),
                                         "-r",
                                         fps.str(),
                                         "-i",
                                         "-",
                                         "-an",
                                         "-pix_fmt",
                                         "yuv420p",
                                         "-c:v",
                                         "libx264",
                                         "-preset",
                                         settings.preset,
                                         "-crf",
                                         std::to_string(settings.crf),
                                         "-movflags",
                                         "+faststart",
                                         path};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  // ffmpeg's stdin is a socket rather than a pipe: send(MSG_NOSIGNAL) then reports a stopped
  // ffmpeg as EPIPE without raising SIGPIPE in this process
  int sockets[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sockets) != 0) {
    fail("socketpair: " + Errno(errno));
  }
  char stderr_path[] = "/tmp/dexmpc_ffmpeg_XXXXXX";
  stderr_ = mkostemp(stderr_path, O_CLOEXEC);
  if (stderr_ < 0) {
    const int error = errno;
    close(sockets[0]);
    close(sockets[1]);
    fail("cannot create a file for ffmpeg's messages: " + Errno(error));
  }
  unlink(stderr_path);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, sockets[1], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, stderr_, STDERR_FILENO);
  const int spawned =
      posix_spawnp(&pid_, settings.ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(sockets[1]);
  if (spawned != 0) {
    pid_ = -1;
    close(sockets[0]);
    close(stderr_);
    stderr_ = -1;
    fail("cannot run '" + settings.ffmpeg + "' (" + Errno(spawned) +
         (spawned == ENOENT ? "): ffmpeg is not installed or not on PATH (apt-get install ffmpeg)"
                            : ")"));
  }
  input_ = sockets[0];
}

VideoWriter::~VideoWriter() {
  try {
    Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
}

void VideoWriter::Write(const std::vector<unsigned char>& rgb) {
  const size_t expected = static_cast<size_t>(3) * settings_.width * settings_.height;
  if (rgb.size() != expected) {
    throw RenderError("video " + path_ + ": a frame of " + std::to_string(rgb.size()) +
                      " bytes, not " + std::to_string(expected) + " (" +
                      std::to_string(settings_.width) + "x" + std::to_string(settings_.height) +
                      " RGB)");
  }
  Write(rgb.data());
}

void VideoWriter::Write(const unsigned char* rgb) {
  if (input_ < 0) throw RenderError("video " + path_ + ": written after Close");
  size_t left = static_cast<size_t>(3) * settings_.width * settings_.height;
  while (left > 0) {
    const ssize_t n = send(input_, rgb, left, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      close(input_);
      input_ = -1;
      std::string message = Wait();
      if (message.empty()) message = "ffmpeg stopped reading (" + Errno(error) + ")";
      throw RenderError("video " + path_ + ": frame " + std::to_string(frames_) + ": " + message);
    }
    rgb += n;
    left -= static_cast<size_t>(n);
  }
  ++frames_;
}

void VideoWriter::Close() {
  if (input_ >= 0) {
    close(input_);
    input_ = -1;
  }
  const std::string message = Wait();
  if (!message.empty()) throw RenderError("video " + path_ + ": " + message);
}

std::string VideoWriter::Wait() {
  if (pid_ < 0) return "";
  int status = 0;
  pid_t waited;
  do {
    waited = waitpid(pid_, &status, 0);
  } while (waited < 0 && errno == EINTR);
  pid_ = -1;
  std::string message;
  if (waited < 0) {
    message = "cannot wait for ffmpeg: " + Errno(errno);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    message = "ffmpeg failed with exit status " + std::to_string(WEXITSTATUS(status));
  } else if (WIFSIGNALED(status)) {
    message = "ffmpeg was killed by signal " + std::to_string(WTERMSIG(status));
  }
  if (!message.empty()) {
    const std::string output = FfmpegOutput();
    if (!output.empty()) message += ": " + output;
  }
  if (stderr_ >= 0) {
    close(stderr_);
    stderr_ = -1;
  }
  return message;
}

std::string VideoWriter::FfmpegOutput() const {
  if (stderr_ < 0) return "";
  const off_t size = lseek(stderr_, 0, SEEK_END);
  if (size <= 0) return "";
  const off_t tail = size > 2000 ? 2000 : size;
  std::string text(static_cast<size_t>(tail), '\0');
  const ssize_t n = pread(stderr_, text.data(), text.size(), size - tail);
  text.resize(n > 0 ? static_cast<size_t>(n) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

}  // namespace dexmpc
