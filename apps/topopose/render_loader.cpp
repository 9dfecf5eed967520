// Loads the render plugin next to the running executable (the build tree's
// apps/topopose, or libexec/topopose once installed) on the first picture.
#include "render_plugin.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

namespace topopose::app {

namespace {

DrawSnapshotFunction loadPlugin() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path plugin = self.parent_path() / TOPOPOSE_RENDER_PLUGIN_NAME;
  if (ec || !fs::exists(plugin))
    throw std::runtime_error("the render plugin " + plugin.string() +
                             " is missing: pictures cannot be drawn; reinstall topopose");
  // Never closed: VTK keeps objects and threads for the life of the process.
  void* handle = ::dlopen(plugin.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw std::runtime_error("cannot load the render plugin: " + std::string(::dlerror()));
  void* entry = ::dlsym(handle, kDrawSnapshotSymbol);
  if (!entry)
    throw std::runtime_error("the render plugin " + plugin.string() + " has no " +
                             kDrawSnapshotSymbol);
  return reinterpret_cast<DrawSnapshotFunction>(entry);
}

}  // namespace

void drawSnapshot(const render::Scene& scene, const render::SnapshotOptions& options,
                  const std::string& png_path) {
  static const DrawSnapshotFunction draw = loadPlugin();  // thread-safe, once
  draw(scene, options, png_path);
}

}  // namespace topopose::app
