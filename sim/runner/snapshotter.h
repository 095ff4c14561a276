// The scenario's snapshots: PNG images from the model's cameras at the times asked, through
// the rendering module (loaded at the first snapshot), drawn on the render worker from the
// states copied at those ticks.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "io/scenario_file.h"
#include "render/render_module.h"
#include "sim/controller.h"
#include "sim/runner/render_worker.h"

namespace spmtwin::sim {

class Snapshotter {
 public:
  // Snapshots of `spec` into `dir` at `quality`, drawn by `worker`; none at all when
  // `enabled` is false.
  Snapshotter(const io::SnapshotSpec& spec, render::RenderQuality quality,
              std::filesystem::path dir, bool enabled, RenderWorker& worker);
  ~Snapshotter();

  // Sends the snapshots asked at or before `time_s` not taken yet to the worker (the state
  // copied now). The worker's Finish throws std::runtime_error or io::OutputError when the
  // module, the renderer or a file failed.
  void TakeDue(const mjModel* model, const mjData* data, double time_s);

  // summary.json: `snapshots` (files, median_ms, max_ms, renderer_setup_ms, quality). Once the
  // worker has finished.
  void Summarize(SummaryWriter& summary) const;

 private:
  const io::SnapshotSpec& spec_;
  render::RenderQuality quality_;
  render::RenderSettings settings_;
  std::filesystem::path dir_;
  bool enabled_;
  RenderWorker& worker_;
  // Touched only by the worker's thread until it has finished:
  std::unique_ptr<render::FrameRenderer> renderer_;
  const render::RenderModule* module_ = nullptr;
  std::size_t next_ = 0;  // the loop's: the next time asked
  std::vector<std::string> files_;
  std::vector<double> shot_ms_;
  double setup_ms_ = 0.0;
};

}  // namespace spmtwin::sim
