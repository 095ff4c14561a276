// The rendering module, loaded on first use: a run that takes no snapshots never loads
// OSMesa (render/render_module.h says why).
#pragma once

#include <string>

#include "render/render_module.h"

namespace spmtwin::sim {

// libspmtwin_render.so, loaded once per process: the file $SPMTWIN_RENDER_MODULE when set,
// else the one installed with this program (<dir of the program>/../lib/spmtwin/, then
// <dir of the program>/). Throws std::runtime_error naming every place tried.
const render::RenderModule& LoadRenderModule();

// Writes `image` to `path` through the module, under a temporary name renamed when whole
// (a reader never sees half an image), with `settings`' compression. Throws io::OutputError.
void WritePngFile(const render::RenderModule& module, const render::RgbImage& image,
                  const std::string& path, const render::RenderSettings& settings);

}  // namespace spmtwin::sim
