// Where a picture's cost goes: the rendering module loaded as a run loads it, one renderer
// made, then `frames` images of one camera rendered (and, for snapshots, written as PNG),
// each phase's CPU time of this thread printed. Run under valgrind --tool=callgrind for the
// phases inside MuJoCo and Mesa (scripts/render_profile.sh).
//
//   render_profile <model.xml> <camera> <width> <height> <frames> <snapshot|video> [quality
//   [multisamples]]
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/cpu_time.h"
#include "render/render_module.h"
#include "sim/mujoco_model.h"
#include "sim/runner/render_loader.h"

namespace {

using spmtwin::io::ThreadCpuSeconds;

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr,
                 "usage: render_profile <model.xml> <camera> <width> <height> <frames> "
                 "<snapshot|video> [draft|normal|high [multisamples]]\n");
    return 2;
  }
  namespace render = spmtwin::render;
  const std::string camera = argv[2];
  const int width = std::atoi(argv[3]), height = std::atoi(argv[4]);
  const int frames = std::max(1, std::atoi(argv[5]));
  const bool video = std::string(argv[6]) == "video";
  const render::RenderQuality quality =
      argc > 7 ? render::ParseRenderQuality(argv[7]).value_or(render::RenderQuality::kNormal)
               : render::RenderQuality::kNormal;
  try {
    const spmtwin::sim::ModelPtr model = spmtwin::sim::LoadModelFile(argv[1]);
    spmtwin::sim::DataPtr data(mj_makeData(model.get()));
    mj_forward(model.get(), data.get());

    double t = ThreadCpuSeconds();
    const render::RenderModule& module = spmtwin::sim::LoadRenderModule();
    const double load_ms = 1e3 * (ThreadCpuSeconds() - t);
    t = ThreadCpuSeconds();
    render::RenderSettings settings = render::SettingsFor(quality, video);
    if (argc > 8) settings.multisamples = std::atoi(argv[8]);  // a level's samples changed
    const std::unique_ptr<render::FrameRenderer> renderer =
        module.make_renderer(model.get(), width, height, settings);
    const double setup_ms = 1e3 * (ThreadCpuSeconds() - t);

    const render::TextOverlay text =
        video ? render::TextOverlay{"time\nclassic error\nimproved error\nserial error",
                                    "1.234 s\n0.0123 deg\n0.00456 deg\n0.00789 deg"}
              : render::TextOverlay{};
    const std::string png =
        (std::filesystem::temp_directory_path() / fmt::format("render_profile_{}.png", ::getpid()))
            .string();
    std::vector<double> render_ms, png_ms, scene_ms, draw_ms, read_ms;
    for (int i = 0; i < frames; ++i) {
      data->time = 0.01 * i;
      t = ThreadCpuSeconds();
      const render::RgbImage image = renderer->Render(data.get(), camera, text);
      render_ms.push_back(1e3 * (ThreadCpuSeconds() - t));
      if (i > 0) {
        scene_ms.push_back(renderer->last_phases().scene_ms);
        draw_ms.push_back(renderer->last_phases().draw_ms);
        read_ms.push_back(renderer->last_phases().read_ms);
      }
      if (!video) {
        t = ThreadCpuSeconds();
        module.write_png(image, png, settings);
        png_ms.push_back(1e3 * (ThreadCpuSeconds() - t));
      }
    }
    std::filesystem::remove(png);
    const double first_png = png_ms.empty() ? 0.0 : png_ms.front();
    if (!png_ms.empty()) png_ms.erase(png_ms.begin());
    const double first_render = render_ms.front();
    render_ms.erase(render_ms.begin());
    fmt::print(
        "{} {}x{} {} quality {}: load module {:.1f} ms, make renderer {:.1f} ms, first image "
        "{:.1f} ms (+ PNG {:.1f} ms), then median render {:.2f} ms (scene {:.2f}, draw {:.2f}, "
        "read-back {:.2f}), PNG {:.2f} ms (CPU time of this thread, {} images)\n",
        video ? "video frame" : "snapshot", width, height, camera, render::ToString(quality),
        load_ms, setup_ms, first_render, first_png, Median(render_ms), Median(scene_ms),
        Median(draw_ms), Median(read_ms), Median(png_ms), frames);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "render_profile: %s\n", error.what());
    return 1;
  }
  return 0;
}
