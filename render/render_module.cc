#include "render/render_module.h"

#include "render/offscreen_renderer.h"
#include "render/png_image.h"

namespace spmtwin::render {
namespace {

std::unique_ptr<FrameRenderer> MakeRenderer(const mjModel* model, int width, int height,
                                            const RenderSettings& settings) {
  return std::make_unique<OffscreenRenderer>(model, width, height, settings);
}

void WritePngWith(const RgbImage& image, const std::string& path, const RenderSettings& settings) {
  WritePng(image, path, settings.png_compression, settings.png_all_filters);
}

const RenderModule kModule = {kRenderModuleVersion, MakeRenderer, WritePngWith, ReadPng};

}  // namespace
}  // namespace spmtwin::render

extern "C" __attribute__((visibility("default"))) const spmtwin::render::RenderModule*
spmtwin_render_module() {
  return &spmtwin::render::kModule;
}
