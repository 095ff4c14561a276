// Parameter sweeps: a scenario run at every point of a sweep file (io/sweep_file.h), each
// point over its seeds, sharded across machines and merged into one table per point.
//
// Run r of the sweep (io::SweepRuns order: point by point, seed by seed) belongs to shard
// r mod K; shard i writes sweep_<i>_of_<K>.csv, each run's block as the run finishes, so an
// interrupted shard keeps its finished runs and --resume does not redo them. `spmtwin merge`
// checks that the shards are one whole sweep and gives, per point and summary figure, the
// mean, std and 95 % interval over the point's seeds; the result does not depend on K.
#pragma once

#include <cstdio>
#include <map>
#include <string>

#include "io/sweep_csv.h"
#include "io/sweep_file.h"

namespace spmtwin::studies {

struct SweepPlan {
  int jobs = 1;
  int shard = 0, shards = 1;
  bool resume = false;
  bool overwrite = false;
  bool keep_runs = false;  // also each run's summary.json in run_<id>/ (the rows hold its figures)
};

// What a shard's run cost: for the "<2x the sum of CPU time / cores" target.
struct SweepCost {
  long runs = 0;  // run here (not resumed)
  // Every run of this shard (resumed ones too) and how it ended: ok, diverged, error, io_error.
  std::map<long, std::string> statuses;
  double wall_s = 0.0;  // the whole shard, checks included
  double cpu_s = 0.0;   // the sum of the runs' own CPU time
};

// Builds the twin of the points that bound the sweep (the first; per key, those with its
// smallest and largest value, and one per value that is not a number), to check what only
// the twin checks (the controllers' params, the model); throws io::InputError naming the point.
void CheckSweep(const io::SweepSpec& sweep);

// CheckSweep, then runs this shard's runs into `output_dir` (the shard file; with
// plan.keep_runs, run_<id>/summary.json too). Each distinct model of the sweep is compiled
// once, every run's twin gets a copy. Throws io::InputError (a point the twin refuses, a
// refused folder), io::OutputError, or io::Interrupted after SIGINT/SIGTERM.
SweepCost RunSweep(const io::SweepSpec& sweep, const SweepPlan& plan, const std::string& output_dir,
                   std::FILE* progress);

// Per point and figure, the mean, std, 95 % interval of the mean (Student's t) and range
// over the point's ok runs, as JSON and as CSV (one row per point: the keys, then
// <figure>_mean and <figure>_ci95 per figure). Throws io::InputError naming the missing runs
// and their shards when the table is not the whole sweep.
struct MergedSweep {
  std::string json, csv;
  long runs_not_ok = 0;  // left out of every figure
};
MergedSweep MergeSweep(const io::SweepTable& table);

}  // namespace spmtwin::studies
