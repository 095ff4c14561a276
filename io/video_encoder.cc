#include "io/video_encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <spawn.h>

#include "io/cpu_time.h"
#include "io/output_file.h"

extern char** environ;

namespace spmtwin::io {
namespace {

bool IsExecutable(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && access(path.c_str(), X_OK) == 0;
}

// `name` on PATH, or "" when it is not there.
std::string OnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (IsExecutable(candidate)) return candidate;
  }
  return "";
}

// Runs `argv` with its standard output and error into a pipe; returns what it printed, and
// its exit status in `status` (-1: it could not start).
std::string Capture(const std::vector<std::string>& argv, int& status) {
  int out[2];
  status = -1;
  if (pipe(out) != 0) return "";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, out[1], 2);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  std::string text;
  if (spawned == 0) {
    char buffer[4096];
    for (ssize_t n; (n = read(out[0], buffer, sizeof buffer)) != 0;) {
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) break;
      text.append(buffer, static_cast<std::size_t>(n));
    }
    int wait_status = 0;
    while (waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
    }
    status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128;
  }
  close(out[0]);
  return text;
}

std::string FindEncoder() {
  const char* chosen = std::getenv("SPMTWIN_FFMPEG");
  std::string program;
  if (chosen != nullptr && *chosen != '\0') {
    program = chosen;
    if (!IsExecutable(program)) {
      throw std::runtime_error(fmt::format(
          "SPMTWIN_FFMPEG={} is not an executable file (unset it to use ffmpeg on PATH)", program));
    }
  } else {
    program = OnPath("ffmpeg");
    if (program.empty()) {
      throw std::runtime_error(
          "a video needs the ffmpeg program, which is not on PATH (Debian: apt-get install "
          "ffmpeg, or scripts/setup.sh; or set SPMTWIN_FFMPEG to its path)");
    }
  }
  int status = 0;
  const std::string help =
      Capture({program, "-hide_banner", "-loglevel", "error", "-h", "encoder=libx264"}, status);
  if (status != 0 || help.find("libx264") == std::string::npos ||
      help.find("not recognized") != std::string::npos) {
    throw std::runtime_error(fmt::format(
        "{} has no libx264 (H.264) encoder, which a video needs (Debian's ffmpeg has it){}",
        program, status < 0 ? ": it could not be started" : ""));
  }
  return program;
}

// The last lines ffmpeg wrote to its log, for an error message.
std::string Tail(const std::string& path) {
  std::ifstream in(path);
  std::string line, text;
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  const std::size_t first = lines.size() > 4 ? lines.size() - 4 : 0;
  for (std::size_t i = first; i < lines.size(); ++i) text += (text.empty() ? "" : " / ") + lines[i];
  return text.empty() ? "no message" : text;
}

}  // namespace

std::string RequireVideoEncoder() {
  static std::once_flag once;
  static std::string program, error;
  std::call_once(once, [] {
    try {
      program = FindEncoder();
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  });
  if (!error.empty()) throw std::runtime_error(error);
  return program;
}

Mp4Encoder::Mp4Encoder(std::string path, const VideoFormat& format)
    : path_(std::move(path)),
      part_path_(path_ + ".part"),
      log_path_(path_ + ".ffmpeg.log"),
      format_(format) {
  if (format.width < 2 || format.height < 2 || format.width % 2 != 0 || format.height % 2 != 0) {
    throw std::runtime_error(
        fmt::format("{}: frame size {}x{}: H.264 (yuv420p) needs an even width and height", path_,
                    format.width, format.height));
  }
  if (!(format.fps > 0.0) || !std::isfinite(format.fps)) {
    throw std::runtime_error(fmt::format("{}: fps {} must be positive", path_, format.fps));
  }
  if (format.crf < 0 || format.crf > 51) {
    throw std::runtime_error(fmt::format("{}: crf {} is outside [0, 51]", path_, format.crf));
  }
  const std::string program = RequireVideoEncoder();
  const std::vector<std::string> argv = {
      program, "-hide_banner", "-nostdin", "-loglevel", "error", "-y",
      // the input: raw RGB frames on standard input
      "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
      fmt::format("{}x{}", format.width, format.height), "-framerate",
      fmt::format("{}", format.fps), "-i", "pipe:0",
      // the output: H.264 in an MP4 every player reads, one encoding thread (the simulation
      // and the renderer have the other cores)
      "-an", "-c:v", "libx264", "-preset", format.preset, "-crf", std::to_string(format.crf),
      "-pix_fmt", "yuv420p", "-threads", "1", "-movflags", "+faststart", "-f", "mp4",
      // absolute: a path ffmpeg cannot read as an option (`-y/...`) or a protocol (`file:`)
      std::filesystem::absolute(part_path_).string()};
  int in[2];
  if (pipe(in) != 0) {
    throw OutputError(path_, fmt::format("cannot make a pipe to ffmpeg: {}", std::strerror(errno)));
  }
  fcntl(in[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_addclose(&actions, in[0]);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  const int spawned = posix_spawn(&pid_, program.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(in[0]);
  if (spawned != 0) {
    close(in[1]);
    pid_ = -1;
    throw OutputError(path_, fmt::format("cannot start {}: {}", program, std::strerror(spawned)));
  }
  pipe_fd_ = in[1];
}

Mp4Encoder::~Mp4Encoder() {
  if (finished_) return;
  Stop();
  std::remove(part_path_.c_str());
  std::remove(log_path_.c_str());
}

void Mp4Encoder::Stop() {
  if (pipe_fd_ >= 0) close(pipe_fd_);
  pipe_fd_ = -1;
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    Wait();
  }
}

int Mp4Encoder::Wait() {
  int status = 0;
  rusage usage{};
  while (wait4(pid_, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  cpu_s_ += CpuSeconds(usage);
  return status;
}

void Mp4Encoder::FailWithLog(const std::string& what) {
  const std::string message = fmt::format("{}; ffmpeg said: {}", what, Tail(log_path_));
  Stop();
  std::remove(part_path_.c_str());
  std::remove(log_path_.c_str());
  finished_ = true;  // nothing left to clean up
  throw OutputError(path_, message);
}

void Mp4Encoder::Write(const std::uint8_t* rgb) {
  if (pipe_fd_ < 0) throw OutputError(path_, "the video is already finished");
  // A pipe whose reader has gone raises SIGPIPE, which would end the whole program: block it
  // on this thread, see EPIPE instead, and take the pending signal back.
  sigset_t pipe_signal, previous;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &previous);
  const std::size_t bytes = static_cast<std::size_t>(format_.width) * format_.height * 3;
  std::size_t done = 0;
  int error = 0;
  while (done < bytes) {
    const ssize_t n = write(pipe_fd_, rgb + done, bytes - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (error == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_signal, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (error != 0) {
    FailWithLog(fmt::format("ffmpeg stopped taking frames at frame {} ({})", frames_,
                            std::strerror(error)));
  }
  ++frames_;
}

void Mp4Encoder::Finish() {
  if (finished_) return;
  close(pipe_fd_);
  pipe_fd_ = -1;
  const int status = Wait();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    FailWithLog(WIFEXITED(status) ? fmt::format("ffmpeg failed (exit {})", WEXITSTATUS(status))
                                  : std::string("ffmpeg was killed"));
  }
  if (std::rename(part_path_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(part_path_.c_str());
    std::remove(log_path_.c_str());
    finished_ = true;
    throw OutputError(path_, "cannot rename the finished video into place: " + reason);
  }
  std::remove(log_path_.c_str());
  finished_ = true;
}

}  // namespace spmtwin::io
