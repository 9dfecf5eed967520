// topopose skeletonize: the curvilinear skeleton of a hull (FORMATS.md 6).
#include "cli_util.h"
#include "command.h"
#include "stage_options.h"

#include "topopose/common/error.h"
#include "topopose/hull/postprocess.h"
#include "topopose/io/volume_io.h"
#include "topopose/thinning/thinning.h"
#include "topopose/thinning/topology_tables.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace topopose::app {

namespace {

// "X,Y,Z" -> a point; InputError naming the option otherwise.
Eigen::Vector3d parsePoint(const std::string& text, const std::string& option) {
  std::stringstream ss(text);
  std::string item;
  std::vector<double> v;
  bool ok = true;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double d = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(d)) ok = false;
      v.push_back(d);
    } catch (const std::logic_error&) {
      ok = false;
    }
  }
  if (!ok || v.size() != 3)
    throw InputError(option + ": expected X,Y,Z (three comma-separated numbers), got \"" + text +
                     "\"");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::function<int()> setupSkeletonize(CLI::App& sub) {
  struct Opts {
    std::string in, out, origin, anchors = "none", selection = "distance";
    double voxel_size = 0.0;
    bool voxel_size_given = false;
    int persistence = 0, threads = 0;
    bool ascii = false, plain = false;
  };
  auto o = std::make_shared<Opts>();
  sub.add_option("--in", o->in, "hull: PCD (or PLY) of voxel centres")->required();
  sub.add_option_function<double>(
      "--voxel-size", [o](const double& v) { o->voxel_size = v, o->voxel_size_given = true; },
                 "lattice spacing, world units: for a PCD that does not carry its lattice (one "
                 "that does must agree)");
  sub.add_option("--origin", o->origin,
                 "X,Y,Z: the centre of some voxel of the lattice (default: the file's, else the "
                 "minimum corner of the points)");
  sub.add_option("--anchors", o->anchors,
                 "none (default) or border: keep the border centroids, one voxel per "
                 "26-connected patch of the hull on the border of its grid (of the bounding box "
                 "of its points for a PCD without a lattice; an incomplete model: the limb that "
                 "leaves the acquisition space)")
      ->check(CLI::IsMember({"none", "border"}));
  addPersistenceOption(sub, o->persistence);
  sub.add_option("--selection", o->selection,
                 "which voxel a critical clique keeps: distance (default; the largest distance "
                 "to the background, better centred) or raster (the first in raster order)")
      ->check(CLI::IsMember({"raster", "distance"}));
  sub.add_option("--threads", o->threads,
                 "worker threads (default 0: all cores); the result is the same for any number")
      ->check(CLI::Range(0, 256));
  sub.add_flag("--plain", o->plain,
               "plain ACK3a: keep the few former isthmus voxels that became simple (default: "
               "remove them one by one, which never changes topology)");
  sub.add_flag("--ascii", o->ascii, "write an ASCII PCD (default: binary)");
  sub.add_option("--out", o->out, "skeleton: PCD of voxel centres, same lattice")->required();
  return [o]() {
    const std::optional<double> voxel_size = voxelSizeOption(o->voxel_size_given, o->voxel_size);
    std::optional<Eigen::Vector3d> origin;
    if (!o->origin.empty()) origin = parsePoint(o->origin, "--origin");
    const bool border = o->anchors == "border";
    // A PCD without a lattice gives the grid of its points' bounding box:
    // border anchors are taken on it as it is; otherwise pad it.
    VoxelGrid grid = io::readVolume(o->in, voxel_size, origin, border ? 0 : 1);
    thinning::ThinningOptions opts;
    if (border) opts.anchors = hull::borderAnchors(grid);
    opts.persistence = o->persistence;
    opts.selection = o->selection == "raster" ? thinning::SelectionRule::Raster
                                              : thinning::SelectionRule::MaxDistance;
    opts.threads = o->threads;
    opts.strict_thinness = !o->plain;
    const std::size_t before = grid.count();
    thinning::TopologyTables::instance();  // loaded or computed once, not timed
    const auto t0 = std::chrono::steady_clock::now();
    const thinning::ThinningResult r = thinning::thinACK3a(grid, opts);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    io::writeVolume(grid, o->out, o->ascii);
    std::cout << "skeleton: " << r.remaining << " voxels (hull " << before << "), "
              << r.iterations << " iterations, " << r.anchors.size() << " anchors, " << ms
              << " ms -> " << o->out << "\n";
    return 0;
  };
}

TOPOPOSE_COMMAND("skeletonize", "stage 2: the curvilinear skeleton of a hull", setupSkeletonize);

}  // namespace

}  // namespace topopose::app
