// The render plugin: render::renderSnapshot behind one C symbol, built as a
// module that the full tool loads with dlopen (render_loader.cpp).
#include "render_plugin.h"

#include <type_traits>

extern "C" __attribute__((visibility("default"))) void topopose_draw_snapshot(
    const topopose::render::Scene& scene, const topopose::render::SnapshotOptions& options,
    const std::string& png_path) {
  topopose::render::renderSnapshot(scene, options, png_path);
}

// Both sides must agree on the entry point's type.
static_assert(
    std::is_same_v<decltype(&topopose_draw_snapshot), topopose::app::DrawSnapshotFunction>);
