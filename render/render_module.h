// The rendering module (libspmtwin_render.so): MuJoCo's renderer on OSMesa and PNG files.
// It is the only part of spmtwin that links OSMesa and libpng, and the simulator loads it
// with dlopen only when a run asks for images, so that a run without snapshots never loads
// Mesa (and its LLVM). Programs that always render may link it directly instead.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "render/render_quality.h"
#include "render/rgb_image.h"

namespace spmtwin::render {

// Text drawn over the top-left corner of a frame: two columns, lines split by '\n' (e.g.
// names on the left, values on the right). Empty: no text.
struct TextOverlay {
  std::string left, right;
};

// Renders states of one model from its cameras into images.
class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // The state in `data` from the model camera `camera` (a name); throws std::runtime_error
  // for an unknown camera. `text` is drawn over the image (none when empty).
  virtual RgbImage Render(const mjData* data, const std::string& camera,
                          const TextOverlay& text) = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // The CPU time of this thread the last Render spent in each phase (ms): MuJoCo's scene
  // update, the draw (to the end of rasterisation: glFinish), the read-back and row flip.
  struct Phases {
    double scene_ms = 0.0, draw_ms = 0.0, read_ms = 0.0;
  };
  virtual Phases last_phases() const = 0;
};

// Changes whenever RenderModule or the types it uses change.
inline constexpr int kRenderModuleVersion = 3;

// What the module exports. Every function throws std::runtime_error naming what failed.
struct RenderModule {
  int version = kRenderModuleVersion;  // first, so that any version can read it
  // An offscreen renderer of width x height pixels for `model` (not owned), drawing as
  // `settings` say (multisampling, skybox, shadows, reflections; render/render_quality.h).
  std::unique_ptr<FrameRenderer> (*make_renderer)(const mjModel* model, int width, int height,
                                                  const RenderSettings& settings) = nullptr;
  // Writes `image` to `path` with `settings`' PNG compression and filters.
  void (*write_png)(const RgbImage& image, const std::string& path,
                    const RenderSettings& settings) = nullptr;
  // Reads an 8-bit RGB or RGBA PNG (alpha dropped).
  RgbImage (*read_png)(const std::string& path) = nullptr;
};

}  // namespace spmtwin::render

#define SPMTWIN_RENDER_MODULE_SYMBOL "spmtwin_render_module"
// The module's entry point.
extern "C" const spmtwin::render::RenderModule* spmtwin_render_module();
