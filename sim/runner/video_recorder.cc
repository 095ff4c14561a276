#include "sim/runner/video_recorder.h"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "io/csv_table.h"
#include "io/output_file.h"
#include "sim/runner/render_loader.h"
#include "src/math/statistics.h"

namespace spmtwin::sim {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::string_view kErrorSuffix = "_error_rad";
constexpr std::size_t kMaxOverlayLines = 8;
constexpr double kRadToDeg = 180.0 / M_PI;

bool EndsWith(const std::string& text, std::string_view suffix) {
  return text.size() > suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

VideoRecorder::VideoRecorder(const io::VideoSpec& spec, render::RenderQuality quality,
                             std::filesystem::path dir, bool enabled, RenderWorker& worker)
    : spec_(spec),
      quality_(quality),
      settings_(render::SettingsFor(quality, /*video=*/true)),
      dir_(std::move(dir)),
      enabled_(enabled && spec.enabled),
      worker_(worker) {
  if (spec.multisamples) settings_.multisamples = *spec.multisamples;
}

VideoRecorder::~VideoRecorder() = default;  // each unfinished encoder removes its file

void VideoRecorder::OnTick(const mjModel* model, const mjData* data, double time_s,
                           const LogTable& log) {
  if (!enabled_ || time_s + 1e-9 < static_cast<double>(next_frame_) / spec_.fps) return;
  if (next_frame_ == 0) {  // the log's columns are known from the first row
    for (std::size_t i = 0; i < log.columns().size(); ++i) {
      if (EndsWith(log.columns()[i], kErrorSuffix)) {
        error_columns_.push_back(i);
        error_names_.push_back(log.columns()[i]);
      }
    }
  }
  Frame frame{time_s, {}};
  for (std::size_t column : error_columns_) frame.values.push_back(log.NumberAt(column));
  // Catch up to the frame due at this tick (a tick covers every frame time it passed).
  while (static_cast<double>(next_frame_ + 1) / spec_.fps <= time_s + 1e-9) ++next_frame_;
  ++next_frame_;
  worker_.Submit(model, CopyDrawableState(model, data),
                 [this, frame = std::move(frame)](const mjModel* m, const mjData* posed) {
                   Draw(m, posed, frame);
                 });
}

render::TextOverlay VideoRecorder::Overlay(const Frame& frame) const {
  render::TextOverlay text;
  text.left = "time";
  text.right = fmt::format("{:.3f} s", frame.time_s);
  for (std::size_t i = 0; i < frame.values.size() && i + 1 < kMaxOverlayLines; ++i) {
    const std::string& name = error_names_[i];
    text.left += fmt::format("\n{} error",
                             std::string_view(name).substr(0, name.size() - kErrorSuffix.size()));
    text.right += std::isfinite(frame.values[i])
                      ? fmt::format("\n{:.3g} deg", frame.values[i] * kRadToDeg)
                      : std::string("\nfailed");
  }
  return text;
}

void VideoRecorder::Draw(const mjModel* model, const mjData* posed, const Frame& frame) {
  const auto start = Clock::now();
  if (!renderer_) {
    module_ = &LoadRenderModule();
    renderer_ = module_->make_renderer(model, spec_.width, spec_.height, settings_);
    const io::VideoFormat format{spec_.width, spec_.height, spec_.fps, spec_.crf,
                                 settings_.x264_preset};
    for (const std::string& camera : spec_.cameras) {
      encoders_.push_back(std::make_unique<io::Mp4Encoder>(
          (dir_ / fmt::format("video_{}.mp4", camera)).string(), format));
    }
  }
  const render::TextOverlay text = spec_.overlay ? Overlay(frame) : render::TextOverlay{};
  for (std::size_t i = 0; i < spec_.cameras.size(); ++i) {
    const render::RgbImage image = renderer_->Render(posed, spec_.cameras[i], text);
    encoders_[i]->Write(image.pixels.data());
  }
  // The sidecar row, from the worker: it holds only frames that reached the encoders.
  std::string row = fmt::format("{},{}", frame_ms_.size(), frame.time_s);
  for (double value : frame.values) row += std::isnan(value) ? ",nan" : fmt::format(",{}", value);
  sidecar_ += row + "\n";
  frame_ms_.push_back(1e3 * std::chrono::duration<double>(Clock::now() - start).count());
}

void VideoRecorder::Finish() {
  if (!enabled_) return;
  status_ = "failed";
  std::vector<std::string> files;
  for (const auto& encoder : encoders_) {
    encoder->Finish();
    encoder_cpu_s_ += encoder->cpu_seconds();
    files.push_back(std::filesystem::path(encoder->path()).filename().string());
  }
  if (!encoders_.empty()) {
    std::string header = "frame,time_s";
    for (const std::string& name : error_names_) header += "," + name;
    io::WriteWholeFile((dir_ / "video_frames.csv").string(), header + "\n" + sidecar_);
  }
  files_ = std::move(files);
  status_ = "ok";
}

void VideoRecorder::Abort(const std::string& why) {
  if (!enabled_) return;
  encoders_.clear();  // each stops its ffmpeg and removes its partial file
  files_.clear();
  status_ = "not written: " + why;
}

void VideoRecorder::Summarize(SummaryWriter& summary) const {
  if (!enabled_) return;
  summary.BeginObject("video");
  summary.Text("status", status_);
  summary.Texts("files", files_);
  summary.Text("sidecar", files_.empty() ? "" : "video_frames.csv");
  summary.Integer("frames", static_cast<long long>(frame_ms_.size()));
  summary.Number("fps", spec_.fps);
  summary.Integer("width", spec_.width);
  summary.Integer("height", spec_.height);
  summary.Texts("cameras", spec_.cameras);
  summary.Number("median_frame_ms", kin::Median(frame_ms_));
  summary.Text("quality", render::ToString(quality_));
  summary.EndObject();
}

}  // namespace spmtwin::sim
