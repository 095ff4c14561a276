#include "io/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <regex>
#include <vector>

#include <fmt/format.h>

#include "io/input_error.h"
#include "io/output_file.h"

namespace spmtwin::io {
namespace {

namespace fs = std::filesystem;

// Locks `path` (created if missing) for this process; -1 when another process holds it.
// Retries when the file was replaced between open and lock (a run that released and
// removed it), so that two runs never both hold a lock.
int Lock(const fs::path& path) {
  for (int attempt = 0; attempt < 10; ++attempt) {
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw OutputError(path.string(),
                        std::string("cannot create the lock file: ") + std::strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      close(fd);
      return -1;
    }
    struct stat locked {
    }, current{};
    if (fstat(fd, &locked) == 0 && stat(path.c_str(), &current) == 0 &&
        locked.st_ino == current.st_ino) {
      const std::string pid = std::to_string(getpid()) + "\n";
      if (ftruncate(fd, 0) != 0 ||
          write(fd, pid.data(), pid.size()) != static_cast<ssize_t>(pid.size())) {
        const int error = errno;
        unlink(path.c_str());  // ours (locked): no empty lock file left behind
        close(fd);
        throw OutputError(path.string(),
                          std::string("cannot write the lock file: ") + std::strerror(error));
      }
      return fd;
    }
    close(fd);  // replaced meanwhile: lock the new one
  }
  return -1;
}

}  // namespace

bool IsRunOutput(const std::string& name) {
  // Exactly the names a run writes (snapshotter.cc, video_recorder.cc, output_file.cc): a
  // user's `log.csv.backup` or `video_holiday.mp4s/` is not one.
  static const std::regex kOutput(
      R"((log\.csv|summary\.json|device\.yaml|video_frames\.csv|snapshot_[A-Za-z0-9_]+_t[0-9]{3,}\.[0-9]{3}s\.png|)"
      R"(video_[A-Za-z0-9_]+\.mp4)(\.partial|\.part|\.ffmpeg\.log)?)");
  return std::regex_match(name, kOutput);
}

std::optional<int> TemporaryOwner(const std::string& name) {
  static const std::regex kTemporary(R"((.+)\.tmp-([0-9]{1,9}))");
  std::smatch match;
  if (!std::regex_match(name, match, kTemporary) || !IsRunOutput(match[1].str()))
    return std::nullopt;
  return std::stoi(match[2].str());
}

namespace {

// The process id written in a lock file (0 when none or unreadable).
int LockHolder(const fs::path& path) {
  int pid = 0;
  if (std::FILE* f = std::fopen(path.c_str(), "r"); f != nullptr) {
    if (std::fscanf(f, "%d", &pid) != 1) pid = 0;
    std::fclose(f);
  }
  return pid;
}

// Whether process `pid` is gone (kill with no signal: ESRCH).
bool ProcessGone(int pid) { return pid > 0 && kill(pid, 0) != 0 && errno == ESRCH; }

void Remove(const fs::path& path, const char* what) {
  std::error_code error;
  fs::remove(path, error);
  if (error)
    throw OutputError(path.string(), std::string("cannot remove ") + what + ": " + error.message());
}

}  // namespace

OutputFolder::OutputFolder(fs::path dir, const IsOutput& is_output, bool overwrite,
                           const std::string& lock_name)
    : dir_(std::move(dir)), lock_path_(dir_ / lock_name) {
  std::error_code error;
  fs::create_directories(dir_, error);
  if (error || !fs::is_directory(dir_, error)) {
    throw OutputError(dir_.string(), "cannot create the output folder: " + error.message());
  }
  const int previous_holder = LockHolder(lock_path_);
  lock_fd_ = Lock(lock_path_);
  if (lock_fd_ >= 0 && ProcessGone(previous_holder))
    notes_.push_back(fmt::format("{}: took over the lock of run {}, which is no longer running",
                                 dir_.string(), previous_holder));
  if (lock_fd_ < 0) {
    const int pid = LockHolder(lock_path_);
    const std::string holder = pid > 0 ? fmt::format("run {}", pid) : std::string("run");
    throw InputError(
        fmt::format("{}: another {} is writing into this folder; wait for it, or choose another "
                    "output folder",
                    dir_.string(), holder));
  }
  std::vector<fs::path> previous;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_, error)) {
    const std::string name = entry.path().filename().string();
    // Only regular files: a folder or a link of that name is never the run's.
    if (!entry.is_regular_file(error) || entry.is_symlink(error)) continue;
    if (const std::optional<int> owner = TemporaryOwner(name)) {
      // A temporary of a run that died before it could rename it: never complete.
      if (ProcessGone(*owner)) {
        Remove(entry.path(), "a dead run's temporary file");
        notes_.push_back(fmt::format("removed {}, a temporary file of run {} (no longer running)",
                                     entry.path().string(), *owner));
      }
      continue;
    }
    if (is_output(name)) previous.push_back(entry.path());
  }
  if (previous.empty()) return;
  if (!overwrite) {
    flock(lock_fd_, LOCK_UN);
    close(lock_fd_);
    lock_fd_ = -1;
    throw InputError(
        fmt::format("{}: holds the outputs of a previous run ({}{}); pass --overwrite to replace "
                    "them, or choose another output folder",
                    dir_.string(), previous.front().filename().string(),
                    previous.size() > 1 ? fmt::format(" and {} more", previous.size() - 1) : ""));
  }
  for (const fs::path& old : previous) Remove(old, "the previous run's output");
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ < 0) return;
  unlink(lock_path_.c_str());  // before unlocking: a waiting run then locks a new file
  flock(lock_fd_, LOCK_UN);
  close(lock_fd_);
}

}  // namespace spmtwin::io
