#include "render/render_module.h"

#include "render/offscreen_renderer.h"
#include "render/png_image.h"

namespace spmtwin::render {
namespace {

std::unique_ptr<FrameRenderer> MakeRenderer(const mjModel* model, int width, int height,
                                            int multisamples) {
  return std::make_unique<OffscreenRenderer>(model, width, height, multisamples);
}

const RenderModule kModule = {kRenderModuleVersion, MakeRenderer, WritePng, ReadPng};

}  // namespace
}  // namespace spmtwin::render

extern "C" __attribute__((visibility("default"))) const spmtwin::render::RenderModule*
spmtwin_render_module() {
  return &spmtwin::render::kModule;
}
