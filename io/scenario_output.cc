// What a scenario records besides its log: the `snapshots` (images at given times) and the
// `video` (MP4 files) sections.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/scenario_sections.h"
#include "io/video_encoder.h"

namespace spmtwin::io {
namespace {

// The image sizes a snapshot or a video frame may have (px).
constexpr kin::Range kImageWidthPx = kin::Range::Closed(16, 1280);
constexpr kin::Range kImageHeightPx = kin::Range::Closed(16, 960);

// A list of camera names at `key`.
std::vector<std::string> LoadCameraNames(YamlMap& map, const std::string& key) {
  std::vector<std::string> names;
  const YAML::Node cameras = map.Raw(key);
  if (!cameras.IsSequence() || cameras.size() == 0)
    map.Fail(key, "expected a list of camera names, e.g. [oblique, front]");
  for (const YAML::Node& camera : cameras) {
    if (!camera.IsScalar()) map.Fail(key, "expected a list of camera names, e.g. [oblique, front]");
    names.push_back(camera.Scalar());
  }
  return names;
}

// video.size: [width, height] in whole pixels, each an image size H.264 can encode.
void LoadVideoSize(YamlMap& video, VideoSpec& spec) {
  if (video.Has("size")) {
    const std::vector<double> size = video.Numbers("size", 2);
    if (size.size() != 2 || size[0] != std::floor(size[0]) || size[1] != std::floor(size[1]))
      video.Fail("size", "expected [width, height] in whole pixels, e.g. [640, 480]");
    spec.width = static_cast<int>(size[0]);
    spec.height = static_cast<int>(size[1]);
  }
  if (!kImageWidthPx.Contains(spec.width))
    video.Fail("size", "width must be " + kImageWidthPx.Describe("px"));
  if (!kImageHeightPx.Contains(spec.height))
    video.Fail("size", "height must be " + kImageHeightPx.Describe("px"));
  if (spec.width % 2 != 0 || spec.height % 2 != 0) {
    video.Fail("size", fmt::format("{}x{}: H.264 (yuv420p) needs an even width and height",
                                   spec.width, spec.height));
  }
}

}  // namespace

SnapshotSpec LoadSnapshots(YamlMap& shots, double duration_s) {
  SnapshotSpec spec;
  spec.times_s = shots.Numbers("times_s");
  if (spec.times_s.size() > 10000) shots.Fail("times_s", "more than 10000 snapshot times");
  for (double t : spec.times_s) {
    if (t < 0.0 || t > duration_s)
      shots.Fail("times_s", fmt::format("{} s is outside [0, duration_s]", t));
  }
  std::sort(spec.times_s.begin(), spec.times_s.end());
  spec.cameras = {"oblique"};
  if (shots.Has("cameras")) spec.cameras = LoadCameraNames(shots, "cameras");
  spec.width = shots.Integer("width", kImageWidthPx, spec.width, "px");
  spec.height = shots.Integer("height", kImageHeightPx, spec.height, "px");
  shots.Finish();
  return spec;
}

// The encoder is looked for now, so that a run that cannot make its video fails before it
// starts.
VideoSpec LoadVideo(YamlMap& video, double control_rate_hz) {
  VideoSpec spec;
  spec.enabled = video.Boolean("enabled", true);
  // The control rate first: it is the bound a scenario meets first, and says why.
  constexpr kin::Range kFps = kin::Range::AboveUpTo(0.0, 240.0);
  spec.fps = video.Number("fps", kin::Range::Positive(), spec.fps, "frames/s");
  if (spec.fps > control_rate_hz) {
    video.Fail("fps", fmt::format("{} frames/s is above the control rate ({} Hz): frames are "
                                  "taken at control ticks",
                                  spec.fps, control_rate_hz));
  }
  if (!kFps.Contains(spec.fps)) video.Fail("fps", "must be a number " + kFps.Describe("frames/s"));
  if (video.Has("cameras")) spec.cameras = LoadCameraNames(video, "cameras");
  LoadVideoSize(video, spec);
  spec.overlay = video.Boolean("overlay", spec.overlay);
  spec.crf = video.Integer("crf", kin::Range::Closed(0, 51), spec.crf);
  if (video.Has("multisamples"))
    spec.multisamples = video.Integer("multisamples", kin::Range::Closed(0, 16), "samples/px");
  video.Finish();
  if (spec.enabled) {
    try {
      RequireVideoEncoder();
    } catch (const std::runtime_error& error) {
      video.Fail("", error.what());
    }
  }
  return spec;
}

render::RenderQuality LoadRenderQuality(YamlMap& render) {
  render::RenderQuality quality = render::kDefaultRenderQuality;
  if (render.Has("quality")) {
    const std::string text = render.String("quality");
    const auto parsed = render::ParseRenderQuality(text);
    if (!parsed) {
      render.Fail("quality",
                  fmt::format("unknown quality '{}': expected draft, normal or high", text));
    }
    quality = *parsed;
  }
  render.Finish();
  return quality;
}

}  // namespace spmtwin::io
