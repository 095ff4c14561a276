// Offscreen rendering with MuJoCo's own renderer on OSMesa (software GL): no display, no
// GPU. One renderer owns a GL context; it renders any camera of the model it was made for.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "render/render_module.h"

namespace spmtwin::render {

class OffscreenRenderer final : public FrameRenderer {
 public:
  // Creates the OSMesa context and MuJoCo's scene and render context for `model`, with an
  // offscreen buffer of exactly width x height pixels, drawing as `settings` say. Throws
  // std::runtime_error when the size is above the model's <visual><global offwidth
  // offheight>, or the GL context or MuJoCo's offscreen buffer cannot be made.
  OffscreenRenderer(const mjModel* model, int width, int height,
                    const RenderSettings& settings = SettingsFor(kDefaultRenderQuality, false));
  ~OffscreenRenderer() override;
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders the state in `data` from the model camera `camera` (a name, e.g. "oblique");
  // rows top-down, with `text` over its top-left corner. Throws std::runtime_error for an
  // unknown camera.
  RgbImage Render(const mjData* data, const std::string& camera, const TextOverlay& text) override;

  int width() const override;
  int height() const override;
  Phases last_phases() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spmtwin::render
