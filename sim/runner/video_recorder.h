// The scenario's video: one MP4 per camera (video_<camera>.mp4, H.264 through ffmpeg), a
// frame every 1/fps simulated seconds, with the simulated time and the errors the log holds
// (its *_error_rad columns: the forward models', the slave's tracking) drawn on the frame and
// written beside it (video_frames.csv: frame, time_s and those columns, in rad). The loop
// copies the state at the frame's tick; the render worker draws and encodes it.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "io/scenario_file.h"
#include "io/video_encoder.h"
#include "render/render_module.h"
#include "sim/controller.h"
#include "sim/runner/log_table.h"
#include "sim/runner/render_worker.h"

namespace spmtwin::sim {

class VideoRecorder {
 public:
  // The video of `spec` into `dir` at `quality` (the spec's multisamples win), drawn by
  // `worker`; nothing at all when `enabled` is false.
  VideoRecorder(const io::VideoSpec& spec, render::RenderQuality quality, std::filesystem::path dir,
                bool enabled, RenderWorker& worker);
  ~VideoRecorder();  // an unfinished video is removed

  // At every control tick, after its log row: the frame when one is due.
  void OnTick(const mjModel* model, const mjData* data, double time_s, const LogTable& log);
  // Once the worker has finished: ends the files (renamed into place) and writes the sidecar.
  // Throws io::OutputError when ffmpeg or a write failed.
  void Finish();
  // A stopped or failed run: the encoders stopped, no partial file left; `why` goes to the
  // summary's status.
  void Abort(const std::string& why);

  // CPU time of the encoders that have ended (s).
  double encoder_cpu_seconds() const { return encoder_cpu_s_; }
  // summary.json: `video` (files, frames, fps, size, sidecar, median_frame_ms, status,
  // quality).
  void Summarize(SummaryWriter& summary) const;

 private:
  struct Frame {
    double time_s;
    std::vector<double> values;  // the log's error columns at the frame's tick
  };
  void Draw(const mjModel* model, const mjData* posed, const Frame& frame);
  render::TextOverlay Overlay(const Frame& frame) const;

  const io::VideoSpec& spec_;
  render::RenderQuality quality_;
  render::RenderSettings settings_;
  std::filesystem::path dir_;
  bool enabled_;
  RenderWorker& worker_;
  // The loop's:
  long next_frame_ = 0;
  std::vector<std::size_t> error_columns_;
  std::vector<std::string> error_names_;  // the columns' names
  std::string sidecar_;                   // video_frames.csv, written at Finish
  // The worker's until it has finished:
  const render::RenderModule* module_ = nullptr;
  std::unique_ptr<render::FrameRenderer> renderer_;
  std::vector<std::unique_ptr<io::Mp4Encoder>> encoders_;  // one per camera
  std::vector<double> frame_ms_;
  // After Finish:
  std::vector<std::string> files_;
  std::string status_ = "not started";
  double encoder_cpu_s_ = 0.0;
};

}  // namespace spmtwin::sim
