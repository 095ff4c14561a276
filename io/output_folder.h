// A run's output folder, claimed for the run, so that a reader never finds a new log beside
// an old summary, and two runs never write into one folder. The folder is created when
// missing and locked (a `.spmtwin.lock` file held with flock while the run lives; the kernel
// releases it when a run dies); a folder another live run holds is refused, and so is one
// that holds a previous run's outputs, unless `overwrite` (those outputs are removed first).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace spmtwin::io {

class OutputFolder {
 public:
  // Whether a file or folder name (directly in the folder) is an output of this kind of run.
  using IsOutput = std::function<bool(const std::string& name)>;

  // Claims `dir`. Throws InputError when another run holds it or when it holds outputs and
  // `overwrite` is false; OutputError when it cannot be created, locked or cleaned. Runs that
  // share a folder on purpose (the shards of a Monte Carlo campaign) each lock their own
  // `lock_name` and count only their own files as outputs.
  OutputFolder(std::filesystem::path dir, const IsOutput& is_output, bool overwrite,
               const std::string& lock_name = ".spmtwin.lock");
  ~OutputFolder();  // releases the lock
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_, lock_path_;
  int lock_fd_ = -1;
};

// The outputs of `spmtwin run`: log.csv, summary.json, snapshot_*.png, video_*.mp4 and
// video_frames.csv (and their partial or temporary forms).
bool IsRunOutput(const std::string& name);

}  // namespace spmtwin::io
