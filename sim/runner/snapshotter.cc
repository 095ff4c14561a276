#include "sim/runner/snapshotter.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

#include "io/output_file.h"
#include "sim/runner/render_loader.h"
#include "src/math/statistics.h"

namespace spmtwin::sim {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Snapshotter::Snapshotter(const io::SnapshotSpec& spec, render::RenderQuality quality,
                         std::filesystem::path dir, bool enabled, RenderWorker& worker)
    : spec_(spec),
      quality_(quality),
      settings_(render::SettingsFor(quality, /*video=*/false)),
      dir_(std::move(dir)),
      enabled_(enabled),
      worker_(worker) {}

Snapshotter::~Snapshotter() = default;

void Snapshotter::TakeDue(const mjModel* model, const mjData* data, double time_s) {
  if (!enabled_) return;
  while (next_ < spec_.times_s.size() && spec_.times_s[next_] <= time_s + 1e-9) {
    ++next_;
    worker_.Submit(model, CopyDrawableState(model, data),
                   [this, time_s](const mjModel* m, const mjData* posed) {
                     if (!renderer_) {
                       const auto start = Clock::now();
                       module_ = &LoadRenderModule();
                       renderer_ = module_->make_renderer(m, spec_.width, spec_.height, settings_);
                       setup_ms_ = 1e3 * Seconds(Clock::now() - start);
                     }
                     for (const std::string& camera : spec_.cameras) {
                       const auto shot_start = Clock::now();
                       const render::RgbImage image = renderer_->Render(posed, camera, {});
                       const std::string file =
                           fmt::format("snapshot_{}_t{:07.3f}s.png", camera, time_s);
                       WritePngFile(*module_, image, (dir_ / file).string(), settings_);
                       shot_ms_.push_back(1e3 * Seconds(Clock::now() - shot_start));
                       files_.push_back(file);
                     }
                   });
  }
}

void Snapshotter::Summarize(SummaryWriter& summary) const {
  summary.BeginObject("snapshots");
  summary.Texts("files", files_);
  summary.Number("median_ms", kin::Median(shot_ms_));
  summary.Number("max_ms",
                 shot_ms_.empty() ? 0.0 : *std::max_element(shot_ms_.begin(), shot_ms_.end()));
  summary.Number("renderer_setup_ms", setup_ms_);
  summary.Text("quality", render::ToString(quality_));
  summary.EndObject();
}

}  // namespace spmtwin::sim
