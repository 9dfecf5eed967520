/** \file snapshot.h
 * \brief Offscreen pictures of one frame: the hull (a translucent surface or
 * its voxels), the curve skeleton, the data tree and the labelled parts,
 * seen from one or more viewpoints, written to a PNG. Works without a
 * display (see display.h). VTK stays inside the module's sources.
 *
 * The picture: a light background, orthographic views fitted to the
 * subject; the hull in translucent steel blue, the skeleton's voxels as
 * small dark cubes, the data tree's edges as blue tubes (grey for infinite
 * edges to border anchors) with a ball per vertex (larger at junctions), and
 * each part as a ball in its own colour (fixed per part name) with its name
 * in a framed label; the title top left, the view's name bottom centre.
 *
 * \code
 * topopose::render::Scene scene;
 * scene.hull = &hull; scene.skeleton = &skeleton; scene.tree = &tree;
 * scene.parts = result.parts; scene.title = "frame 12 - matched";
 * topopose::render::SnapshotOptions opt;
 * opt.views = {"all"};   // a 2x2 mosaic: front, side, top, back
 * topopose::render::renderSnapshot(scene, opt, "frame12.png");
 * \endcode
 */
#pragma once

#include "topopose/common/result.h"
#include "topopose/common/tree.h"
#include "topopose/common/voxel_grid.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace topopose::render {

/** \brief What to draw. Every member is optional; the pointers are not
 * owned and must outlive the call. */
struct Scene {
  const VoxelGrid* hull = nullptr;      ///< drawn as a translucent surface (or voxels)
  const VoxelGrid* skeleton = nullptr;  ///< drawn as small dark cubes
  const SkeletonTree* tree = nullptr;   ///< edges as tubes, vertices as small balls
  std::vector<LabelledPart> parts;      ///< coloured balls with their names
  std::string title;                    ///< top-left text (frame, status, distance...)
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< world up: up in the picture
};

/** \brief How to draw it. */
struct SnapshotOptions {
  ///@{
  int width = 800;   ///< picture size in pixels (the whole mosaic for several views)
  int height = 800;  ///< picture height in pixels (default 800)
  ///@}
  /** \brief "front", "side", "top", "back", or "all" (the four in a 2x2
   * mosaic). Several views share the picture (2 side by side, 3-4 in 2x2).
   * "front" looks along a horizontal axis with world x to the right. */
  std::vector<std::string> views = {"front"};
  bool hull_as_voxels = false;  ///< the hull's surface voxels as cubes instead of a surface
  double hull_opacity = 0.25;   ///< 0 hides the hull, 1 is opaque
  bool labels = true;           ///< part names next to their balls
  Eigen::Vector3d background{0.97, 0.97, 0.95};  ///< RGB in [0, 1]
};

/** \brief The views a `--view` value names: "front", "side,top", "all"...
 * Throws InputError naming the unknown view. */
std::vector<std::string> parseViews(const std::string& spec);

/** \brief The RGB colour (in [0, 1]) a part of that name is drawn with:
 * stable across frames and pictures. */
Eigen::Vector3d partColour(const std::string& name);

/** \brief The title of a frame's picture: "frame 12  |  human  |  matched  |
 * distance 0.183 (threshold 2)", or for an aborted frame its reason and, on a
 * second line, its message. */
std::string frameTitle(const FrameResult& result);

/** \brief `text` with each line broken at spaces into lines of at most
 * `width` characters (a word longer than that is cut): how a picture's
 * title fits its width. */
std::string wrapLines(const std::string& text, std::size_t width);

/** \brief A scene of a frame's result: its parts, its tree (pointing into
 * `result`, which must outlive the scene) and its title; add the volumes. */
Scene sceneOf(const FrameResult& result, const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

/** \brief Renders the scene offscreen and writes the PNG atomically.
 * Starts a private Xvfb when the process has no usable display. Throws
 * InputError when it cannot render (the message says what to install), for
 * a bad size or view, or when the file cannot be written. Calls are
 * serialised: safe from several threads. */
void renderSnapshot(const Scene& scene, const SnapshotOptions& options,
                    const std::string& png_path);

}  // namespace topopose::render
