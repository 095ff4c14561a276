// The sweep shard file (sweep_<i>_of_<K>.csv): what each run of a sweep measured, in long
// form: one row per (run, name), the run's block opened by a `begin` row and closed by its
// `status` row, so that a block cut short (a killed job) is recognised and dropped, and a
// resumed run's block replaces it. Every row names the sweep (its id: shards of two
// different sweeps do not merge), the number of runs and of shards.
//   sweep_id,sweep,runs,shards,run,point,seed,name,value
// `name` is `begin`, `key:<swept key>` (value: the key's value as YAML), a summary figure
// (`methods.serial.phi_error_std_rad`, value a number), `cpu_s` (the run's CPU time, not
// merged), or `status` (value: ok, diverged, error, ...).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/output_file.h"

namespace spmtwin::io {

struct SweepCampaign {
  std::string id, name;
  long runs = 0;
  int shards = 1;
  bool operator==(const SweepCampaign&) const = default;
};

// One finished run.
struct SweepRunResult {
  long run = 0;  // index in io::SweepRuns order
  std::size_t point = 0;
  std::uint32_t seed = 0;
  std::string status;
  std::vector<std::pair<std::string, std::string>> keys;  // swept key, value text
  std::map<std::string, double> figures;                  // every numeric figure of its summary
  double cpu_s = 0.0;
};

// A shard file being written: the header when new, then each run's block, written whole
// and flushed as the run finishes. Write errors throw OutputError.
class SweepCsvWriter {
 public:
  SweepCsvWriter(const std::string& path, SweepCampaign campaign, bool append);
  void AddRun(const SweepRunResult& run);
  void Commit();
  // Replaces the file, whole, by `runs` (--resume drops the blocks of runs it runs again).
  static void Rewrite(const std::string& path, const SweepCampaign& campaign,
                      const std::vector<SweepRunResult>& runs);

 private:
  static void WriteRun(OutputFile& file, const SweepCampaign& campaign, const SweepRunResult& run);
  SweepCampaign campaign_;
  std::unique_ptr<OutputFile> file_;
};

struct SweepTable {
  SweepCampaign campaign;
  std::vector<SweepRunResult> runs;  // sorted by run index
  std::vector<std::string> files;    // the shard files read, as given
};

// Reads shard files: the finished runs (blocks cut short are dropped). Throws InputError
// naming the file and line for a malformed file, rows of two sweeps or shard counts, or a
// run found twice.
SweepTable ReadSweepRows(const std::vector<std::string>& files);

// Whether `path`'s header is a sweep shard's (to tell them from Monte Carlo shards).
bool IsSweepShardFile(const std::string& path);

}  // namespace spmtwin::io
