// Google Benchmark: one 640x480 snapshot (render + PNG) and one video frame (render with the
// text overlay; the H.264 encoding is ffmpeg's, measured by scripts/render_cost.sh) of the
// master at home, per quality level. The renderer is made once, outside the timing: a run
// makes it once too (bench/render_profile prints that fixed cost).
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "render/offscreen_renderer.h"
#include "render/png_image.h"
#include "sim/mujoco_model.h"

namespace {

using spmtwin::render::RenderQuality;

const std::string kModel = std::string(SPMTWIN_SOURCE_DIR) + "/models/master.xml";

struct Scene {
  explicit Scene(RenderQuality quality, bool video)
      : model(spmtwin::sim::LoadModelFile(kModel)),
        data(mj_makeData(model.get())),
        settings(spmtwin::render::SettingsFor(quality, video)),
        renderer(model.get(), 640, 480, settings) {
    mj_forward(model.get(), data.get());
  }
  spmtwin::sim::ModelPtr model;
  spmtwin::sim::DataPtr data;
  spmtwin::render::RenderSettings settings;
  spmtwin::render::OffscreenRenderer renderer;
};

void BM_Snapshot(benchmark::State& state) {
  Scene scene(static_cast<RenderQuality>(state.range(0)), /*video=*/false);
  const std::string png = (std::filesystem::temp_directory_path() /
                           ("render_benchmark_" + std::to_string(getpid()) + ".png"))
                              .string();
  for (auto _ : state) {
    const auto image = scene.renderer.Render(scene.data.get(), "oblique", {});
    spmtwin::render::WritePng(image, png, scene.settings.png_compression,
                              scene.settings.png_all_filters);
  }
  std::filesystem::remove(png);
  state.SetLabel(spmtwin::render::ToString(static_cast<RenderQuality>(state.range(0))));
}

void BM_VideoFrame(benchmark::State& state) {
  Scene scene(static_cast<RenderQuality>(state.range(0)), /*video=*/true);
  const spmtwin::render::TextOverlay text{"time\nclassic error\nimproved error\nserial error",
                                          "1.234 s\n0.0123 deg\n0.00456 deg\n0.00789 deg"};
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene.renderer.Render(scene.data.get(), "oblique", text));
  }
  state.SetLabel(spmtwin::render::ToString(static_cast<RenderQuality>(state.range(0))));
}

// CPU time: the machine is shared, and llvmpipe draws on the calling thread.
BENCHMARK(BM_Snapshot)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_VideoFrame)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
