// topopose render: a picture of one frame's result (hull, skeleton, data
// tree, labelled parts), offscreen, into a PNG.
#include "cli_util.h"
#include "command.h"
#include "render_plugin.h"

#include "topopose/common/error.h"
#include "topopose/io/result_io.h"
#include "topopose/io/volume_io.h"

#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

namespace {

Eigen::Vector3d parseVector(const std::string& option, const std::string& text) {
  std::stringstream ss(text);
  Eigen::Vector3d v;
  char sep = 0;
  for (int i = 0; i < 3; ++i) {
    if (i > 0 && !(ss >> sep && sep == ','))
      throw topopose::InputError(option + ": expected X,Y,Z, got '" + text + "'");
    if (!(ss >> v[i]) || !std::isfinite(v[i]))
      throw topopose::InputError(option + ": expected X,Y,Z, got '" + text + "'");
  }
  if (ss >> sep) throw topopose::InputError(option + ": expected X,Y,Z, got '" + text + "'");
  return v;
}

std::pair<int, int> parseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  std::stringstream ss(text);
  if (!(ss >> w >> x >> h) || (x != 'x' && x != 'X') || (ss >> extra) || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw topopose::InputError("--size: expected WIDTHxHEIGHT between 16 and 8192, e.g. 800x800, "
                               "got '" + text + "'");
  return {w, h};
}

}  // namespace

TOPOPOSE_COMMAND(
    "render", "draw a result (hull, skeleton, tree, labelled parts) into a PNG",
    // In parentheses: the preprocessor would split the lambda at its commas.
    ([](CLI::App& sub) {
      struct Options {
        std::string result, hull, skeleton, out, view = "front", size = "800x800", up = "0,0,1";
        std::string origin;
        double voxel_size = 0.0;
        bool voxel_size_given = false;
        double opacity = 0.25;
        bool voxels = false;
        bool no_labels = false;
      };
      auto o = std::make_shared<Options>();
      sub.add_option("--result", o->result, "the frame's result (OUT/frames/F.json)")
          ->required();
      sub.add_option("--out", o->out, "the PNG to write (replaced whole)")->required();
      sub.add_option("--hull", o->hull, "hull volume (PCD/PLY of voxel centres) to draw");
      sub.add_option("--skeleton", o->skeleton, "skeleton volume (PCD/PLY of voxel centres) to draw");
      sub.add_option_function<double>(
      "--voxel-size", [o](const double& v) { o->voxel_size = v, o->voxel_size_given = true; },
                     "lattice step of volumes that do not carry their lattice (default: the "
                     "result's grid.voxel_size)");
      sub.add_option("--origin", o->origin,
                     "X,Y,Z lattice origin of the volumes (default: the result's grid.origin, "
                     "else the points' minimum corner)");
      sub.add_option("--view", o->view,
                     "front, side, top, back, a comma list of them (side by side / 2x2), or all "
                     "(the four in a 2x2 mosaic); front looks horizontally with world x to the "
                     "right, side from +x, top down the up axis")
          ->capture_default_str();
      sub.add_option("--size", o->size, "picture size WIDTHxHEIGHT in pixels")->capture_default_str();
      sub.add_option("--up", o->up, "X,Y,Z world up direction, up in the picture")
          ->capture_default_str();
      sub.add_option("--opacity", o->opacity, "hull opacity, 0 (hidden) to 1 (opaque)")
          ->capture_default_str();
      sub.add_flag("--voxels", o->voxels, "draw the hull's voxels as cubes instead of a surface");
      sub.add_flag("--no-labels", o->no_labels, "do not write the part names");

      return std::function<int()>{[o] {
        namespace tr = topopose::render;
        const topopose::FrameResult result = topopose::io::readResult(o->result);

        tr::SnapshotOptions opt;
        std::tie(opt.width, opt.height) = parseSize(o->size);
        opt.views = tr::parseViews(o->view);
        if (!(o->opacity >= 0.0 && o->opacity <= 1.0))
          throw topopose::InputError("--opacity: expected a number from 0 to 1, got " +
                                     std::to_string(o->opacity));
        opt.hull_opacity = o->opacity;
        opt.hull_as_voxels = o->voxels;
        opt.labels = !o->no_labels;

        const Eigen::Vector3d up = parseVector("--up", o->up);
        if (up.norm() < 1e-12) throw topopose::InputError("--up: must not be zero");
        tr::Scene scene = tr::sceneOf(result, up);

        std::optional<topopose::VoxelGrid> hull, skeleton;
        if (!o->hull.empty() || !o->skeleton.empty()) {
          const std::optional<double> voxel_size = topopose::app::voxelSizeOption(o->voxel_size_given, o->voxel_size);
          std::optional<Eigen::Vector3d> origin;
          if (!o->origin.empty()) origin = parseVector("--origin", o->origin);
          // A volume carries its lattice; one that does not is taken on the
          // result's grid unless --voxel-size/--origin say.
          auto read = [&](const std::string& path) {
            if (voxel_size || topopose::io::readVolumeLattice(path))
              return topopose::io::readVolume(path, voxel_size, origin);
            if (!result.grid || !(result.grid->voxel_size > 0.0))
              throw topopose::InputError(path + ": does not carry its lattice and " + o->result +
                                         " has no grid.voxel_size; give --voxel-size");
            return topopose::io::readVolume(path, result.grid->voxel_size,
                                            origin ? origin : result.grid->origin);
          };
          if (!o->hull.empty()) hull = read(o->hull);
          if (!o->skeleton.empty()) skeleton = read(o->skeleton);
        }
        if (hull) scene.hull = &*hull;
        if (skeleton) scene.skeleton = &*skeleton;

        topopose::app::drawSnapshot(scene, opt, o->out);
        std::cout << "wrote " << o->out << " (" << opt.width << "x" << opt.height << ", "
                  << o->view << ")\n";
        return 0;
      }};
    }));
