#include "sim/runner/render_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/output_file.h"

namespace spmtwin::sim {
namespace {

namespace fs = std::filesystem;
constexpr const char* kModuleFile = "libspmtwin_render.so";

std::vector<fs::path> Candidates() {
  if (const char* file = std::getenv("SPMTWIN_RENDER_MODULE"); file != nullptr && *file != '\0')
    return {file};
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&LoadRenderModule), &info) == 0 || info.dli_fname == nullptr)
    return {};
  std::error_code ignored;  // an empty path then: the candidates below are not found
  fs::path object(info.dli_fname);
  // The main program's name is as it was run: found on PATH it has no folder; the kernel
  // knows its file.
  if (!object.has_parent_path()) object = fs::read_symlink("/proc/self/exe", ignored);
  const fs::path here = fs::weakly_canonical(object, ignored).parent_path();
  return {here / ".." / "lib" / "spmtwin" / kModuleFile, here / kModuleFile};
}

const render::RenderModule* Load(std::string& error) {
  std::string tried;
  for (const fs::path& candidate : Candidates()) {
    tried += (tried.empty() ? "" : ", ") + candidate.lexically_normal().string();
    std::error_code missing;
    if (!fs::is_regular_file(candidate, missing)) continue;
    // Global: MuJoCo's GL loader looks for OSMesa's functions in the global scope.
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (handle == nullptr) {
      error = std::string("cannot load the rendering module: ") + dlerror();
      return nullptr;
    }
    using Entry = const render::RenderModule* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, SPMTWIN_RENDER_MODULE_SYMBOL));
    const render::RenderModule* module = entry != nullptr ? entry() : nullptr;
    if (module == nullptr || module->version != render::kRenderModuleVersion) {
      error = candidate.string() + " is not a rendering module of this spmtwin (version " +
              std::to_string(render::kRenderModuleVersion) + ")";
      return nullptr;
    }
    return module;  // stays loaded for the life of the process
  }
  error = "cannot find the rendering module " + std::string(kModuleFile) + " (looked at: " + tried +
          "; set SPMTWIN_RENDER_MODULE to its path)";
  return nullptr;
}

}  // namespace

const render::RenderModule& LoadRenderModule() {
  static std::once_flag once;
  static const render::RenderModule* module = nullptr;
  static std::string error;
  std::call_once(once, [] { module = Load(error); });
  if (module == nullptr) throw std::runtime_error(error);
  return *module;
}

void WritePngFile(const render::RenderModule& module, const render::RgbImage& image,
                  const std::string& path, const render::RenderSettings& settings) {
  const std::string temporary = path + ".tmp-" + std::to_string(getpid());
  try {
    module.write_png(image, temporary, settings);
  } catch (const std::exception& error) {
    std::remove(temporary.c_str());
    throw io::OutputError(path, error.what());
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw io::OutputError(path, "cannot move the finished image into place: " + reason);
  }
}

}  // namespace spmtwin::sim
