// How much a picture may cost: a scenario's `render: {quality: draft | normal | high}`
// (docs/rendering.md, "Quality") and what each level sets in the renderer, the PNG writer
// and the video encoder. Header only: the scenario reader and the simulator use it without
// linking the rendering module.
#pragma once

#include <optional>
#include <string_view>

namespace spmtwin::render {

enum class RenderQuality { kDraft, kNormal, kHigh };

// What one quality level sets. Every field has a measured cost in docs/rendering.md.
struct RenderSettings {
  int multisamples = 0;      // antialiasing samples per pixel (0: none)
  bool skybox = true;        // the model's skybox texture behind the scene (else a flat colour)
  bool shadows = false;      // every light casts a shadow (a depth pass per light)
  bool reflections = false;  // reflective materials reflect (none in spmtwin's models)
  int shadow_size = 0;       // the shadow map's side, px (0: no shadow map made)
  // Facets of MuJoCo's built-in shapes (spheres, capsules, cylinders): slices around,
  // stacks along, quads per box face side; 0: the model's <visual><quality> (28, 16, 4).
  int slices = 0, stacks = 0, quads = 0;
  int png_compression = 1;       // zlib's level, 1 fast .. 9 small
  bool png_all_filters = false;  // libpng's adaptive row filters (smaller, slower) or `up` only
  const char* x264_preset = "ultrafast";  // ffmpeg's -preset for libx264
};

inline constexpr RenderQuality kDefaultRenderQuality = RenderQuality::kNormal;

inline const char* ToString(RenderQuality quality) {
  switch (quality) {
    case RenderQuality::kDraft: return "draft";
    case RenderQuality::kNormal: return "normal";
    case RenderQuality::kHigh: return "high";
  }
  return "normal";
}

// "draft", "normal" or "high"; nothing for any other text.
inline std::optional<RenderQuality> ParseRenderQuality(std::string_view text) {
  for (RenderQuality q : {RenderQuality::kDraft, RenderQuality::kNormal, RenderQuality::kHigh}) {
    if (text == ToString(q)) return q;
  }
  return std::nullopt;
}

// The settings of `quality`, for snapshots or (`video`) for video frames, which are many and
// seen moving: they never take multisampling unless the scenario's video.multisamples asks.
inline RenderSettings SettingsFor(RenderQuality quality, bool video) {
  RenderSettings s;
  switch (quality) {
    case RenderQuality::kDraft:
      s.multisamples = 0;
      s.slices = 12;
      s.stacks = 6;
      s.quads = 1;
      s.x264_preset = "ultrafast";
      break;
    case RenderQuality::kNormal:
      s.multisamples = video ? 0 : 4;
      // ultrafast saves a third of the encoding (0.37 s of a 300-frame video's 8.4 s) but
      // writes files 3.8x larger (no CABAC, no B-frames): veryfast, as before, here.
      s.x264_preset = "veryfast";
      break;
    case RenderQuality::kHigh:
      s.multisamples = video ? 4 : 8;
      s.shadows = true;
      s.reflections = true;
      s.shadow_size = 2048;
      s.png_compression = 6;
      s.png_all_filters = true;
      s.x264_preset = "veryfast";
      break;
  }
  return s;
}

}  // namespace spmtwin::render
