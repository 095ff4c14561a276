#include "io/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "io/input_error.h"
#include "io/output_file.h"

namespace spmtwin::io {
namespace {

namespace fs = std::filesystem;

bool StartsWith(const std::string& s, std::string_view prefix) { return s.rfind(prefix, 0) == 0; }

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
        close(fd);
        throw OutputError(path.string(),
                          std::string("cannot write the lock file: ") + std::strerror(errno));
      }
      return fd;
    }
    close(fd);  // replaced meanwhile: lock the new one
  }
  return -1;
}

}  // namespace

bool IsRunOutput(const std::string& name) {
  for (const char* stem : {"log.csv", "summary.json", "video_frames.csv"}) {
    if (name == stem || StartsWith(name, std::string(stem) + "."))
      return true;  // .partial, .tmp-<pid>
  }
  if (StartsWith(name, "video_") && name.find(".mp4") != std::string::npos) return true;
  return StartsWith(name, "snapshot_") && name.find(".png") != std::string::npos;
}

OutputFolder::OutputFolder(fs::path dir, const IsOutput& is_output, bool overwrite,
                           const std::string& lock_name)
    : dir_(std::move(dir)), lock_path_(dir_ / lock_name) {
  std::error_code error;
  fs::create_directories(dir_, error);
  if (error || !fs::is_directory(dir_, error)) {
    throw OutputError(dir_.string(), "cannot create the output folder: " + error.message());
  }
  lock_fd_ = Lock(lock_path_);
  if (lock_fd_ < 0) {
    const std::string holder = [&] {
      std::FILE* f = std::fopen(lock_path_.c_str(), "r");
      int pid = 0;
      if (f != nullptr) {
        if (std::fscanf(f, "%d", &pid) != 1) pid = 0;
        std::fclose(f);
      }
      return pid > 0 ? fmt::format("run {}", pid) : std::string("run");
    }();
    throw InputError(
        fmt::format("{}: another {} is writing into this folder; wait for it, or choose another "
                    "output folder",
                    dir_.string(), holder));
  }
  std::vector<fs::path> previous;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_, error)) {
    if (is_output(entry.path().filename().string())) previous.push_back(entry.path());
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
  for (const fs::path& old : previous) {
    fs::remove_all(old, error);
    if (error)
      throw OutputError(old.string(),
                        "cannot remove the previous run's output: " + error.message());
  }
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ < 0) return;
  unlink(lock_path_.c_str());  // before unlocking: a waiting run then locks a new file
  flock(lock_fd_, LOCK_UN);
  close(lock_fd_);
}

}  // namespace spmtwin::io
