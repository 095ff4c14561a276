// The Monte Carlo shard file (montecarlo_<i>_of_<K>.csv): one row per seed and forward
// method, the figures of that run, and the campaign it belongs to (scenario, first seed,
// seed count, shard count). `spmtwin montecarlo` writes each seed's rows as the seed
// finishes (so an interrupted campaign keeps its finished seeds, and --resume goes on from
// them); `spmtwin merge` reads the shards and checks that they make one whole campaign.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/output_file.h"

namespace spmtwin::io {

// What a campaign is: the same scenario over seeds first_seed .. first_seed + seeds - 1,
// shared among `shards` machines (shard i runs the seeds whose index modulo shards is i).
struct MonteCarloCampaign {
  std::string scenario;
  std::uint32_t first_seed = 1;
  int seeds = 0;
  int shards = 1;
  // What each seed draws again: "both" (the device and the trial) or "trial" (the
  // scenario's device held: spmtwin montecarlo --hold-device). A file without the column
  // is "both".
  std::string draws = "both";
  bool operator==(const MonteCarloCampaign&) const = default;
};

// One run's figures for one method.
struct MonteCarloRow {
  std::uint32_t seed = 0;
  std::string method;
  std::string status;  // the run's status (ok, diverged, error, io_error)
  // The run's figures; NaN ("nan" in the file) for a run that did not end ok: a failed run
  // has no figure, never a 0 that an average would take.
  double phi_mean_rad = NAN, phi_std_rad = NAN, rms_error_rad = NAN, max_error_rad = NAN;
  double failures = NAN;  // the forward model's failed ticks
  // The fused method's mean NEES over the run (its covariance's honesty: 3 when honest); NaN
  // (an empty field) for the methods that give no covariance, or in a file from before it.
  double nees_mean = NAN;
};

// A shard file being written: the header when the file is new, then each seed's rows,
// written whole and flushed as the seed finishes. Write errors throw OutputError.
class MonteCarloCsvWriter {
 public:
  // `append`: add to an existing file (--resume); else a new file.
  MonteCarloCsvWriter(const std::string& path, MonteCarloCampaign campaign, bool append);
  void AddSeed(const std::vector<MonteCarloRow>& rows);
  void Commit();
  // Replaces the file, whole, by `rows` (--resume drops the rows of seeds it runs again).
  static void Rewrite(const std::string& path, const MonteCarloCampaign& campaign,
                      const std::vector<MonteCarloRow>& rows);

 private:
  MonteCarloCampaign campaign_;
  std::unique_ptr<OutputFile> file_;
};

// Shard files read together.
struct MonteCarloTable {
  MonteCarloCampaign campaign;
  std::vector<std::string> methods;  // every method seen, sorted
  std::vector<MonteCarloRow> rows;   // sorted by seed, then method
  std::vector<std::string> files;    // the shard files read, as given
};

// Reads shard files. Throws InputError naming the file and line for a malformed file, rows
// of two campaigns, a seed found twice or outside the campaign, or a figure that is not
// finite in a run that ended ok.
MonteCarloTable ReadMonteCarloRows(const std::vector<std::string>& files);

// The campaign's seeds that lack a row for one of the table's methods, in order.
std::vector<std::uint32_t> MissingSeeds(const MonteCarloTable& table);

}  // namespace spmtwin::io
