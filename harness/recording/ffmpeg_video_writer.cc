#include "harness/recording/ffmpeg_video_writer.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "harness/recording/recording_error.h"

extern char** environ;

namespace sage {
namespace {

std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

// Reserves a unique name beside `path` (mkstemp) and returns it; the file exists, empty.
std::string ReserveName(const std::string& path, const char* suffix) {
  std::string name = path + suffix + ".XXXXXX";
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw RecordingError(path + ": cannot write video: " + std::strerror(errno));
  }
  close(fd);
  return name;
}

std::string LastLine(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last.empty() ? "no message" : last;
}

// Owns posix_spawn's file actions.
class SpawnActions {
 public:
  SpawnActions() { posix_spawn_file_actions_init(&actions_); }
  ~SpawnActions() { posix_spawn_file_actions_destroy(&actions_); }
  SpawnActions(const SpawnActions&) = delete;
  SpawnActions& operator=(const SpawnActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

}  // namespace

std::string FindProgram(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return "";
}

FfmpegVideoWriter::FfmpegVideoWriter(const std::string& mp4_path, const VideoSettings& settings)
    : path_(mp4_path), settings_(settings) {
  const auto fail = [&](const std::string& reason) {
    return RecordingError(mp4_path + ": cannot write video: " + reason);
  };
  if (settings.width <= 0 || settings.height <= 0 || settings.width % 2 != 0 ||
      settings.height % 2 != 0) {
    throw fail("H.264 in yuv420p needs a positive even width and height, got " +
               std::to_string(settings.width) + "x" + std::to_string(settings.height));
  }
  if (!(settings.fps > 0.0) || !std::isfinite(settings.fps)) {
    throw fail("fps must be positive, got " + FormatNumber(settings.fps));
  }
  const std::string program = FindProgram(settings.ffmpeg);
  if (program.empty()) {
    throw fail("the program \"" + settings.ffmpeg +
               "\" was not found (install ffmpeg, or record PNG frames only)");
  }

  partial_path_ = ReserveName(mp4_path, ".partial");
  try {
    log_path_ = ReserveName(mp4_path, ".ffmpeg-log");
  } catch (...) {
    RemoveTemporaries();
    throw;
  }

  // A socket rather than a pipe, so that a dead ffmpeg shows up as EPIPE from
  // send(MSG_NOSIGNAL) instead of a SIGPIPE that would end this process.
  int ends[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) {
    RemoveTemporaries();
    throw fail(std::string("socketpair: ") + std::strerror(errno));
  }
  const std::string size = std::to_string(settings.width) + "x" + std::to_string(settings.height);
  std::vector<std::string> args = {program,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-s",
                                   size,
                                   "-r",
                                   FormatNumber(settings.fps),
                                   "-i",
                                   "-",
                                   "-an",
                                   "-c:v",
                                   "libx264",
                                   "-preset",
                                   settings.preset,
                                   "-crf",
                                   std::to_string(settings.crf),
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-movflags",
                                   "+faststart",
                                   "-f",
                                   "mp4",
                                   partial_path_};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);

  SpawnActions actions;
  posix_spawn_file_actions_adddup2(actions.get(), ends[1], STDIN_FILENO);
  posix_spawn_file_actions_addopen(actions.get(), STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(actions.get(), STDERR_FILENO, log_path_.c_str(),
                                   O_WRONLY | O_TRUNC, 0);
  const int spawned =
      posix_spawn(&pid_, program.c_str(), actions.get(), nullptr, argv.data(), environ);
  close(ends[1]);
  if (spawned != 0) {
    close(ends[0]);
    pid_ = -1;
    RemoveTemporaries();
    throw fail("cannot start " + program + ": " + std::strerror(spawned));
  }
  socket_ = ends[0];
}

FfmpegVideoWriter::~FfmpegVideoWriter() {
  if (socket_ >= 0) close(socket_);
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    Wait();
  }
  RemoveTemporaries();
}

void FfmpegVideoWriter::WriteFrame(const unsigned char* rgb) {
  if (socket_ < 0) throw RecordingError(path_ + ": cannot write video: already finished");
  const size_t bytes = 3 * static_cast<size_t>(settings_.width) * settings_.height;
  size_t sent = 0;
  while (sent < bytes) {
    const ssize_t n = send(socket_, rgb + sent, bytes - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      FailWithLog("ffmpeg stopped reading frames (" + std::string(std::strerror(errno)) + ")");
    }
    sent += static_cast<size_t>(n);
  }
  ++frames_;
}

void FfmpegVideoWriter::Finish() {
  if (socket_ < 0 && pid_ < 0) return;
  close(socket_);
  socket_ = -1;
  const int status = Wait();
  if (status != 0) {
    FailWithLog("ffmpeg exited with status " + std::to_string(status));
  }
  if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    RemoveTemporaries();
    throw RecordingError(path_ + ": cannot write video: " + std::strerror(error));
  }
  partial_path_.clear();
  RemoveTemporaries();
}

void FfmpegVideoWriter::FailWithLog(const std::string& what) {
  if (socket_ >= 0) close(socket_);
  socket_ = -1;
  if (pid_ > 0) Wait();
  const std::string message = path_ + ": cannot write video: " + what + ": " + LastLine(log_path_);
  RemoveTemporaries();
  throw RecordingError(message);
}

int FfmpegVideoWriter::Wait() {
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) {
      status = -1;
      break;
    }
  }
  pid_ = -1;
  return status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void FfmpegVideoWriter::RemoveTemporaries() noexcept {
  if (!partial_path_.empty()) unlink(partial_path_.c_str());
  if (!log_path_.empty()) unlink(log_path_.c_str());
  partial_path_.clear();
  log_path_.clear();
}

}  // namespace sage
