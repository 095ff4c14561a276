// Monte Carlo over seeds: the same scenario with every random draw (hand, sensor noise,
// fixture error) made from each seed, run in parallel, sharded across machines and
// merged into figures with 95 % intervals.
//
// A lab spreads a sweep over K machines with `--shard i/K` (i = 0 .. K-1): shard i runs
// the seeds whose index modulo K is i and writes montecarlo_<i>_of_<K>.csv; `spmtwin
// merge` combines the shards. The result does not depend on the sharding.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/montecarlo_csv.h"
#include "io/scenario_file.h"

namespace spmtwin::studies {

struct MonteCarloPlan {
  std::uint32_t first_seed = 1;
  int seeds = 10;
  int jobs = 1;            // threads on this machine
  int shard = 0;           // this shard ...
  int shards = 1;          // ... of this many
  bool resume = false;     // keep the seeds a previous, interrupted run of this shard finished
  bool overwrite = false;  // replace a previous campaign's files in the folder
  // The scenario's device held (its as-built errors, sensor errors, fixture error and bench
  // procedures as the file draws them), only the trial (hand, noise) drawn per seed.
  bool hold_device = false;
};

// Runs this shard's seeds (no logs, no snapshots) into `<output_dir>/seed_<seed>/` and
// `<output_dir>/montecarlo_<shard>_of_<shards>.csv`, each seed's rows written as it
// finishes. Builds the scenario's twin first (sim::CheckTwinBuilds: its model compiled
// once, every seed's twin gets a copy), then claims the folder (io/output_folder.h; with
// plan.resume, the previous rows of this shard are read, checked to be of the same
// campaign, and their seeds are not run again). Returns every row of the shard in seed
// order. Throws io::InputError (bad scenario or folder), io::OutputError, or
// io::Interrupted after SIGINT/SIGTERM (the finished seeds' rows are in the file).
// `progress` (may be null) gets a line per seed, with k/N and an estimate of the time left.
std::vector<io::MonteCarloRow> RunMonteCarlo(const io::Scenario& scenario,
                                             const MonteCarloPlan& plan,
                                             const std::string& output_dir, std::FILE* progress);

// A figure over the seeds: mean, sample std, and the 95 % interval of the mean
// (Student's t), with min and max.
struct MonteCarloFigure {
  int n = 0;
  double mean = 0.0, std = 0.0, ci95_half_width = 0.0, min = 0.0, max = 0.0;
};

// Per method, per figure (phi_mean_rad, phi_mean_abs_rad, phi_std_rad, rms_error_rad,
// max_error_rad), as JSON text; rows of runs that did not end ok are counted and left out.
// Throws io::InputError, naming the missing seeds and their shards, when the table is not
// the whole campaign.
std::string MergeMonteCarlo(const io::MonteCarloTable& table);

// Two-sided 95 % quantile of Student's t with `dof` degrees of freedom.
double StudentT95(int dof);

}  // namespace spmtwin::studies
