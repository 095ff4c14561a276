#include "io/sweep_csv.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "io/csv_table.h"
#include "io/input_error.h"
#include "io/input_file.h"

namespace spmtwin::io {
namespace {

const std::vector<std::string> kColumns = {"sweep_id", "sweep", "runs", "shards", "run",
                                           "point",    "seed",  "name", "value"};

}  // namespace

SweepCsvWriter::SweepCsvWriter(const std::string& path, SweepCampaign campaign, bool append)
    : campaign_(std::move(campaign)),
      file_(std::make_unique<OutputFile>(
          path, append ? OutputFile::Mode::kAppend : OutputFile::Mode::kStream)) {
  if (append) return;
  CsvWriter csv(file_.get());
  csv.Header(kColumns);
  file_->Flush();
}

void SweepCsvWriter::AddRun(const SweepRunResult& run) { WriteRun(*file_, campaign_, run); }

void SweepCsvWriter::Rewrite(const std::string& path, const SweepCampaign& campaign,
                             const std::vector<SweepRunResult>& runs) {
  OutputFile file(path, OutputFile::Mode::kReplace);
  CsvWriter(&file).Header(kColumns);
  for (const SweepRunResult& run : runs) WriteRun(file, campaign, run);
  file.Commit();
}

void SweepCsvWriter::WriteRun(OutputFile& file, const SweepCampaign& campaign,
                              const SweepRunResult& run) {
  CsvWriter csv(&file);
  const auto row = [&](const std::string& name) -> CsvWriter& {
    csv.Text(campaign.id).Text(campaign.name).Integer(campaign.runs).Integer(campaign.shards);
    csv.Integer(run.run).Integer(static_cast<long long>(run.point)).Integer(run.seed).Text(name);
    return csv;
  };
  row("begin").Text("");
  csv.EndRow();
  for (const auto& [key, value] : run.keys) {
    row("key:" + key).Text(value);
    csv.EndRow();
  }
  for (const auto& [name, value] : run.figures) {
    row(name).Number(value);
    csv.EndRow();
  }
  row("cpu_s").Number(run.cpu_s);
  csv.EndRow();
  row("status").Text(run.status);
  csv.EndRow();
  file.Flush();
}

void SweepCsvWriter::Commit() { file_->Commit(); }

bool IsSweepShardFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return false;
  std::ifstream in(path);
  std::string header(64, '\0');  // the first bytes are enough, whatever the file is
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(in.gcount()));
  header = header.substr(0, header.find('\n'));
  if (!header.empty() && header.back() == '\r') header.pop_back();
  return header.rfind("sweep_id,", 0) == 0;
}

namespace {

// A row's sweep: its id, name, runs and shards (every row of a shard file says it).
SweepCampaign ReadCampaign(const CsvReader& csv, const std::vector<int>& c) {
  return {csv.Text(c[0]), csv.Text(c[1]), csv.Integer(c[2], 1, 1000000000LL),
          static_cast<int>(csv.Integer(c[3], 1, 1000000))};
}

[[noreturn]] void FailOtherSweep(const std::string& path, int line, const SweepCampaign& campaign,
                                 const SweepCampaign& first) {
  throw InputError(Located(
      path, line, 0,
      fmt::format("a row of sweep '{}' (id {}, {} runs, {} shards) among rows of sweep '{}' "
                  "(id {}, {} runs, {} shards): shards of different sweeps do not merge",
                  campaign.name, campaign.id, campaign.runs, campaign.shards, first.name, first.id,
                  first.runs, first.shards)));
}

// A row inside a run's block other than its status: a swept key, the CPU time or a figure.
void AddRunRow(const CsvReader& csv, const std::vector<int>& c, const std::string& name,
               SweepRunResult& r) {
  if (name.rfind("key:", 0) == 0) {
    r.keys.emplace_back(name.substr(4), csv.Text(c[8]));
  } else if (name == "cpu_s") {
    r.cpu_s = csv.NumberOrNan(c[8]);
  } else {
    const double value = csv.NumberOrNan(c[8]);
    r.figures[name] = value;
  }
}

}  // namespace

SweepTable ReadSweepRows(const std::vector<std::string>& files) {
  SweepTable table;
  table.files = files;
  bool first = true;
  std::map<long, SweepRunResult> done;
  std::map<long, std::string> done_where;
  for (const std::string& path : files) {
    std::ifstream in = OpenInputFile(path, "a sweep's CSV shard");
    CsvReader csv(in, path);
    std::vector<int> c;
    for (const std::string& name : kColumns) c.push_back(csv.RequireColumn(name));
    std::map<long, SweepRunResult> open;  // blocks begun, not yet closed
    while (csv.Next()) {
      const SweepCampaign campaign = ReadCampaign(csv, c);
      if (first) {
        table.campaign = campaign;
        first = false;
      } else if (!(campaign == table.campaign)) {
        FailOtherSweep(path, csv.line(), campaign, table.campaign);
      }
      const long run = static_cast<long>(csv.Integer(c[4], 0, campaign.runs - 1));
      const std::string& name = csv.Text(c[7]);
      if (name == "begin") {
        SweepRunResult r;
        r.run = run;
        r.point = static_cast<std::size_t>(csv.Integer(c[5], 0, 1000000000LL));
        r.seed = static_cast<std::uint32_t>(csv.Integer(c[6], 0, 4294967295LL));
        open[run] = r;  // a resumed run's block replaces one cut short
        continue;
      }
      const auto block = open.find(run);
      if (block == open.end()) {
        throw InputError(
            Located(path, csv.line(), 0,
                    fmt::format("run {}: '{}' before the run's begin row", run, name)));
      }
      if (name != "status") {
        AddRunRow(csv, c, name, block->second);
        continue;
      }
      block->second.status = csv.Text(c[8]);
      if (done.count(run)) {
        throw InputError(Located(
            path, csv.line(), 0,
            fmt::format("run {} is also in {}: a run found twice (the same shard given twice?)",
                        run, done_where[run])));
      }
      done[run] = block->second;
      done_where[run] = path;
      open.erase(block);
    }
  }
  for (auto& [run, r] : done) table.runs.push_back(std::move(r));
  return table;
}

}  // namespace spmtwin::io
