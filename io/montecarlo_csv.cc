#include "io/montecarlo_csv.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>

#include "io/csv_table.h"
#include "io/input_error.h"
#include "io/input_file.h"

namespace spmtwin::io {

namespace {

const std::vector<std::string> kMonteCarloColumns = {
    "scenario",      "first_seed", "seeds",        "shards",      "seed",
    "method",        "status",     "phi_mean_rad", "phi_std_rad", "rms_error_rad",
    "max_error_rad", "failures",   "draws",        "nees_mean"};

void WriteRows(OutputFile& file, const MonteCarloCampaign& campaign,
               const std::vector<MonteCarloRow>& rows) {
  CsvWriter csv(&file);
  for (const MonteCarloRow& r : rows) {
    csv.Text(campaign.scenario)
        .Integer(campaign.first_seed)
        .Integer(campaign.seeds)
        .Integer(campaign.shards);
    csv.Integer(r.seed).Text(r.method).Text(r.status).Number(r.phi_mean_rad).Number(r.phi_std_rad);
    csv.Number(r.rms_error_rad).Number(r.max_error_rad).Number(r.failures);
    csv.Text(campaign.draws);
    if (std::isnan(r.nees_mean))
      csv.Text("");  // no covariance (or no figure: the status says which)
    else
      csv.Number(r.nees_mean);
    csv.EndRow();
  }
  file.Flush();
}

}  // namespace

MonteCarloCsvWriter::MonteCarloCsvWriter(const std::string& path, MonteCarloCampaign campaign,
                                         bool append)
    : campaign_(std::move(campaign)),
      file_(std::make_unique<OutputFile>(
          path, append ? OutputFile::Mode::kAppend : OutputFile::Mode::kStream)) {
  if (append) return;
  CsvWriter(file_.get()).Header(kMonteCarloColumns);
  file_->Flush();
}

void MonteCarloCsvWriter::AddSeed(const std::vector<MonteCarloRow>& rows) {
  WriteRows(*file_, campaign_, rows);
}

void MonteCarloCsvWriter::Rewrite(const std::string& path, const MonteCarloCampaign& campaign,
                                  const std::vector<MonteCarloRow>& rows) {
  OutputFile file(path, OutputFile::Mode::kReplace);
  CsvWriter(&file).Header(kMonteCarloColumns);
  WriteRows(file, campaign, rows);
  file.Commit();
}

void MonteCarloCsvWriter::Commit() { file_->Commit(); }

namespace {

// A shard file's columns, by index (each required, in this order).
struct MonteCarloColumns {
  explicit MonteCarloColumns(const CsvReader& csv)
      : scenario(csv.RequireColumn("scenario")),
        first_seed(csv.RequireColumn("first_seed")),
        seeds(csv.RequireColumn("seeds")),
        shards(csv.RequireColumn("shards")),
        seed(csv.RequireColumn("seed")),
        method(csv.RequireColumn("method")),
        status(csv.RequireColumn("status")),
        phi_mean(csv.RequireColumn("phi_mean_rad")),
        phi_std(csv.RequireColumn("phi_std_rad")),
        rms(csv.RequireColumn("rms_error_rad")),
        max(csv.RequireColumn("max_error_rad")),
        failures(csv.RequireColumn("failures")),
        draws(csv.Column("draws")),
        nees_mean(csv.Column("nees_mean")) {}
  int scenario, first_seed, seeds, shards, seed, method, status, phi_mean, phi_std, rms, max,
      failures, draws, nees_mean;  // draws, nees_mean: -1 in a file written before the column
};

MonteCarloCampaign ReadCampaign(const CsvReader& csv, const MonteCarloColumns& c,
                                const std::string& path) {
  MonteCarloCampaign campaign;
  campaign.scenario = csv.Text(c.scenario);
  campaign.first_seed = static_cast<std::uint32_t>(csv.Integer(c.first_seed, 0, 4294967295LL));
  campaign.seeds = static_cast<int>(csv.Integer(c.seeds, 1, 1000000));
  campaign.shards = static_cast<int>(csv.Integer(c.shards, 1, 1000000));
  if (c.draws >= 0) {
    campaign.draws = csv.Text(c.draws);
    if (campaign.draws != "both" && campaign.draws != "trial")
      throw InputError(Located(path, csv.line(), c.draws + 1,
                               fmt::format("draws: '{}' is not both or trial", campaign.draws)));
  }
  return campaign;
}

// The row's seed and figures; `fail` throws, located at the row.
template <typename Fail>
MonteCarloRow ReadRow(const CsvReader& csv, const MonteCarloColumns& c,
                      const MonteCarloCampaign& campaign, const Fail& fail) {
  MonteCarloRow r;
  r.seed = static_cast<std::uint32_t>(csv.Integer(c.seed, 0, 4294967295LL));
  const std::int64_t index = static_cast<std::int64_t>(r.seed) - campaign.first_seed;
  if (index < 0 || index >= campaign.seeds) {
    fail(fmt::format("seed {} is outside the campaign's seeds {} .. {}", r.seed,
                     campaign.first_seed,
                     campaign.first_seed + static_cast<std::uint32_t>(campaign.seeds) - 1));
  }
  r.method = csv.Text(c.method);
  r.status = csv.Text(c.status);
  r.phi_mean_rad = csv.NumberOrNan(c.phi_mean);
  r.phi_std_rad = csv.NumberOrNan(c.phi_std);
  r.rms_error_rad = csv.NumberOrNan(c.rms);
  r.max_error_rad = csv.NumberOrNan(c.max);
  r.failures = csv.NumberOrNan(c.failures);
  if (c.nees_mean >= 0 && !csv.Text(c.nees_mean).empty()) {
    r.nees_mean = csv.NumberOrNan(c.nees_mean);
    if (!std::isnan(r.nees_mean) && !(r.nees_mean >= 0.0))
      fail(fmt::format("seed {} ({}): nees_mean must be >= 0", r.seed, r.method));
  }
  if (!std::isnan(r.failures) && !(r.failures >= 0.0 && r.failures == std::floor(r.failures)))
    fail(fmt::format("seed {} ({}): failures must be a count", r.seed, r.method));
  if (r.status == "ok" && !(std::isfinite(r.phi_mean_rad) && std::isfinite(r.phi_std_rad) &&
                            std::isfinite(r.rms_error_rad) && std::isfinite(r.max_error_rad) &&
                            std::isfinite(r.failures))) {
    fail(
        fmt::format("seed {} ({}) ended ok but has a figure that is not finite", r.seed, r.method));
  }
  return r;
}

}  // namespace

MonteCarloTable ReadMonteCarloRows(const std::vector<std::string>& files) {
  MonteCarloTable table;
  table.files = files;
  std::set<std::pair<std::uint32_t, std::string>> seen;
  std::set<std::string> methods;
  bool first = true;
  for (const std::string& path : files) {
    std::ifstream in = OpenInputFile(path, "a Monte Carlo CSV");
    CsvReader csv(in, path);
    const MonteCarloColumns columns(csv);
    while (csv.Next()) {
      const auto fail = [&](const std::string& what) {
        throw InputError(Located(path, csv.line(), 0, what));
      };
      const MonteCarloCampaign campaign = ReadCampaign(csv, columns, path);
      if (first) table.campaign = campaign;
      first = false;
      if (!(campaign == table.campaign)) {
        fail(fmt::format(
            "a row of another campaign (scenario '{}', seeds {} from {}, {} shards, draws {}) "
            "among rows of scenario '{}', seeds {} from {}, {} shards, draws {}: these shards do "
            "not merge",
            campaign.scenario, campaign.seeds, campaign.first_seed, campaign.shards, campaign.draws,
            table.campaign.scenario, table.campaign.seeds, table.campaign.first_seed,
            table.campaign.shards, table.campaign.draws));
      }
      const MonteCarloRow r = ReadRow(csv, columns, campaign, fail);
      if (!seen.insert({r.seed, r.method}).second)
        fail(fmt::format("seed {} ({}) appears twice", r.seed, r.method));
      methods.insert(r.method);
      table.rows.push_back(r);
    }
  }
  std::sort(table.rows.begin(), table.rows.end(),
            [](const MonteCarloRow& a, const MonteCarloRow& b) {
              return a.seed != b.seed ? a.seed < b.seed : a.method < b.method;
            });
  table.methods.assign(methods.begin(), methods.end());
  return table;
}

std::vector<std::uint32_t> MissingSeeds(const MonteCarloTable& table) {
  std::map<std::uint32_t, std::size_t> methods_per_seed;
  for (const MonteCarloRow& r : table.rows) ++methods_per_seed[r.seed];
  std::vector<std::uint32_t> missing;
  for (int i = 0; i < table.campaign.seeds; ++i) {
    const std::uint32_t seed = table.campaign.first_seed + static_cast<std::uint32_t>(i);
    const auto found = methods_per_seed.find(seed);
    if (found == methods_per_seed.end() || found->second < table.methods.size())
      missing.push_back(seed);
  }
  return missing;
}

}  // namespace spmtwin::io
