#include "render/offscreen_renderer.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <vector>

#include <GL/osmesa.h>
#include <fmt/format.h>

namespace spmtwin::render {
namespace {

double ThreadCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

}  // namespace

struct OffscreenRenderer::Impl {
  const mjModel* model = nullptr;
  int width = 0, height = 0;
  RenderSettings settings;
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's default framebuffer (unused by MuJoCo)
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  mjvCamera camera;
  std::vector<std::uint8_t> bottom_up;  // the read-back, rows bottom-up
  Phases phases;
};

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width, int height,
                                     const RenderSettings& settings)
    : impl_(new Impl) {
  Impl& r = *impl_;
  r.model = model;
  r.width = width;
  r.height = height;
  r.settings = settings;
  if (width < 1 || height < 1) throw std::runtime_error("image size must be positive");
  if (width > model->vis.global.offwidth || height > model->vis.global.offheight) {
    throw std::runtime_error(
        fmt::format("image {}x{} is larger than the model's offscreen buffer {}x{} "
                    "(<visual><global offwidth offheight>)",
                    width, height, model->vis.global.offwidth, model->vis.global.offheight));
  }
  if (settings.multisamples < 0 || settings.shadow_size < 0)
    throw std::runtime_error("multisamples and the shadow map size must be >= 0");
  // llvmpipe (Mesa's software rasteriser) starts one worker thread per core; idle, they
  // still take ~30 % of a 2-core machine from the simulation that runs between snapshots.
  // One thread renders a 640x480 snapshot in ~55 ms. A user's LP_NUM_THREADS wins.
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (r.gl == nullptr) throw std::runtime_error("OSMesa: cannot create a GL context");
  // MuJoCo renders into its own offscreen framebuffer; OSMesa needs a current buffer.
  r.gl_buffer.resize(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(r.gl, r.gl_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(r.gl);
    throw std::runtime_error("OSMesa: cannot make the GL context current");
  }
  mjv_defaultScene(&r.scene);
  mjr_defaultContext(&r.context);
  mjv_defaultOption(&r.option);
  mjv_defaultCamera(&r.camera);
  mjv_makeScene(model, &r.scene, 2000);
  r.scene.flags[mjRND_SKYBOX] = settings.skybox ? 1 : 0;
  r.scene.flags[mjRND_SHADOW] = settings.shadows && settings.shadow_size > 0 ? 1 : 0;
  r.scene.flags[mjRND_REFLECTION] = settings.reflections ? 1 : 0;
  // The context takes its buffer's size, its samples and its shadow map's size from the
  // model when it is made, only then: a copy says what this renderer needs. The buffer is
  // the image's size (the model's 1280x960 would be cleared and resolved whole), and no
  // shadow map is made without shadows (MuJoCo's default is a 4096x4096 depth texture).
  mjModel* sized = mj_copyModel(nullptr, model);
  if (sized == nullptr) {
    mjv_freeScene(&r.scene);
    OSMesaDestroyContext(r.gl);
    throw std::runtime_error("MuJoCo: cannot copy the model for its render context");
  }
  sized->vis.global.offwidth = width;
  sized->vis.global.offheight = height;
  sized->vis.quality.offsamples = settings.multisamples;
  sized->vis.quality.shadowsize = r.scene.flags[mjRND_SHADOW] ? settings.shadow_size : 0;
  if (settings.slices > 0) sized->vis.quality.numslices = settings.slices;
  if (settings.stacks > 0) sized->vis.quality.numstacks = settings.stacks;
  if (settings.quads > 0) sized->vis.quality.numquads = settings.quads;
  mjr_makeContext(sized, &r.context, mjFONTSCALE_100);
  mj_deleteModel(sized);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&r.context);
    mjv_freeScene(&r.scene);
    OSMesaDestroyContext(r.gl);
    throw std::runtime_error("MuJoCo: the offscreen buffer is not available");
  }
  r.bottom_up.resize(static_cast<std::size_t>(width) * height * 3);
}

OffscreenRenderer::~OffscreenRenderer() {
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
  OSMesaDestroyContext(impl_->gl);
}

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }
FrameRenderer::Phases OffscreenRenderer::last_phases() const { return impl_->phases; }

RgbImage OffscreenRenderer::Render(const mjData* data, const std::string& camera,
                                   const TextOverlay& text) {
  Impl& r = *impl_;
  double t = ThreadCpuMs();
  OSMesaMakeCurrent(r.gl, r.gl_buffer.data(), GL_UNSIGNED_BYTE, r.width, r.height);
  r.camera.type = mjCAMERA_FIXED;
  r.camera.fixedcamid = mj_name2id(r.model, mjOBJ_CAMERA, camera.c_str());
  if (r.camera.fixedcamid < 0)
    throw std::runtime_error("the model has no camera named '" + camera + "'");
  mjv_updateScene(r.model, const_cast<mjData*>(data), &r.option, nullptr, &r.camera, mjCAT_ALL,
                  &r.scene);
  if (r.scene.flags[mjRND_SHADOW]) {  // the model's lights may not cast: these pictures do
    for (int i = 0; i < r.scene.nlight; ++i) r.scene.lights[i].castshadow = 1;
  }
  double now = ThreadCpuMs();
  r.phases.scene_ms = now - t;
  t = now;
  const mjrRect viewport{0, 0, r.width, r.height};
  mjr_render(viewport, &r.scene, &r.context);
  if (!text.left.empty() || !text.right.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text.left.c_str(), text.right.c_str(),
                &r.context);
  }
  glFinish();  // llvmpipe rasterises when the frame is flushed: the draw's cost ends here
  now = ThreadCpuMs();
  r.phases.draw_ms = now - t;
  t = now;
  mjr_readPixels(r.bottom_up.data(), nullptr, viewport, &r.context);
  // OpenGL's rows are bottom-up: copied in reverse, top-down.
  RgbImage image;
  image.width = r.width;
  image.height = r.height;
  image.pixels.resize(r.bottom_up.size());
  const std::size_t row = static_cast<std::size_t>(r.width) * 3;
  for (int y = 0; y < r.height; ++y) {
    std::memcpy(&image.pixels[static_cast<std::size_t>(y) * row],
                &r.bottom_up[static_cast<std::size_t>(r.height - 1 - y) * row], row);
  }
  r.phases.read_ms = ThreadCpuMs() - t;
  return image;
}

}  // namespace spmtwin::render
