/** \file render_plugin.h
 * \brief Pictures of a frame drawn by the render plugin (topopose-render.so),
 * which the full tool loads the first time it draws: VTK's OpenGL rendering
 * and Mesa's libGL are mapped only by a command that draws a picture, not by
 * every command of the full tool (docs/ARCHITECTURE.md, "The tool: two
 * executables").
 */
#pragma once

#include "topopose/render/snapshot.h"

#include <string>

namespace topopose::app {

/** \brief render::renderSnapshot, run in the render plugin, loaded on the
 * first call (from any thread). Throws what renderSnapshot throws (InputError
 * when there is no display and no Xvfb); a plugin that is missing or cannot
 * be loaded is an internal error naming its file. */
void drawSnapshot(const render::Scene& scene, const render::SnapshotOptions& options,
                  const std::string& png_path);

/** \brief The plugin's one entry point, found by this name (not mangled). */
using DrawSnapshotFunction = void (*)(const render::Scene&, const render::SnapshotOptions&,
                                      const std::string&);
inline constexpr const char* kDrawSnapshotSymbol = "topopose_draw_snapshot";

}  // namespace topopose::app
