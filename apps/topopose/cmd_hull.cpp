// topopose hull: the voxel hull of one frame (FORMATS.md section 6), from
// silhouettes (or raw footage), depth images or point clouds.
#include "cli_util.h"
#include "cloud_stage.h"
#include "command.h"
#include "model_spec.h"
#include "stage_options.h"

#include "topopose/common/error.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/postprocess.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/frame_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/volume_io.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace topopose::app {

namespace {

std::vector<std::string> splitCommas(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& item : items) {
    std::stringstream ss(item);
    std::string part;
    while (std::getline(ss, part, ','))
      if (!part.empty()) out.push_back(part);
  }
  return out;
}

std::function<int()> setupHull(CLI::App& sub) {
  struct Opts {
    std::string rig, depth_rig, box, out, model;
    std::vector<std::string> clouds;
    int frame = -1, grid = kDefaultGrid, threads = 1, close = -1;
    double thickness = 0.0;
    bool drop_planes = false;
    bool incomplete = false, raw = false, ascii = false;
  };
  auto o = std::make_shared<Opts>();
  sub.add_option("--rig", o->rig, "rig.yaml: multi-view silhouettes (FORMATS.md 1)");
  sub.add_option("--depth-rig", o->depth_rig, "depth_rig.yaml: depth images (FORMATS.md 2)");
  sub.add_option("--cloud", o->clouds, "point cloud file(s) of the frame (.pcd, .ply)");
  sub.add_option("--frame", o->frame,
                 "frame number (default: the first frame the rig has files for)");
  addGridOption(sub, o->grid);
  addBoxOption(sub, o->box);
  addDropPlanesOption(sub, o->drop_planes);
  addThicknessOption(sub, o->thickness);
  sub.add_option("--model", o->model,
                 "the model the hull is for, for the defaults run takes from it (--thickness)");
  addClosingOption(sub, o->close);
  sub.add_flag("--incomplete", o->incomplete,
               "the subject leaves the volume (a hand and its forearm): report the border "
               "anchors instead of flagging the border contact");
  sub.add_flag("--raw", o->raw, "write the hull before any post-processing");
  sub.add_option("--threads", o->threads,
                 "worker threads (default 1; 0 = all cores); the result does not depend on it")
      ->check(CLI::Range(0, 256));
  sub.add_flag("--ascii", o->ascii, "write an ASCII PCD (default: binary)");
  sub.add_option("--out", o->out, "output: PCD of the voxel centres")->required();

  return [o]() {
    // A model given is read (and checked) whatever the input.
    const double default_thickness =
        defaultThickness(o->model.empty() ? ModelTree{} : loadModel(o->model));
    auto thickness = [&] { return o->thickness > 0 ? o->thickness : default_thickness; };
    const int sources = !o->rig.empty() + !o->depth_rig.empty() + !o->clouds.empty();
    if (sources != 1) throw InputError("give exactly one input: --rig, --depth-rig or --cloud");
    if (!o->box.empty() && o->clouds.empty())
      throw InputError("--box: only with --cloud (rigs give their own volume)");
    if (o->drop_planes && o->clouds.empty())
      throw InputError("--drop-planes: only with --cloud (a rig's volume holds only the subject)");
    const auto t0 = std::chrono::steady_clock::now();
    VoxelGrid grid;
    int closing = 0;
    std::string what;
    if (!o->rig.empty()) {
      const Rig rig = io::readRig(o->rig);
      int frame = o->frame;
      if (frame < 0) {
        const auto frames = io::rigFrames(rig);
        if (frames.empty())
          throw InputError(o->rig + ": no frame with a file for every camera (give --frame)");
        frame = frames.front();
      }
      hull::VisualHullSource src;
      src.setRig(rig);
      src.setGridSize(o->grid);
      src.setThreads(o->threads);
      src.setBackgrounds(io::readBackgrounds(rig));
      src.setFrameImages(io::readFrameImages(rig, frame));
      src.compute(grid);
      closing = o->close >= 0 ? o->close : 1;
      what = "visual hull of frame " + std::to_string(frame) + " (" +
             std::to_string(rig.cameras.size()) + " cameras)";
    } else if (!o->depth_rig.empty()) {
      const DepthRig rig = io::readDepthRig(o->depth_rig);
      int frame = o->frame;
      if (frame < 0) {
        const auto frames = io::depthRigFrames(rig);
        if (frames.empty())
          throw InputError(o->depth_rig + ": no frame with a file for every camera (give --frame)");
        frame = frames.front();
      }
      hull::DepthHullSource src;
      src.setDepthRig(rig);
      src.setGridSize(o->grid);
      src.setThreads(o->threads);
      src.setThickness(thickness());
      src.setDepthImages(io::readDepthFrame(rig, frame));
      src.compute(grid);
      closing = o->close >= 0 ? o->close : 1;
      what = "depth hull of frame " + std::to_string(frame);
    } else {
      CloudChoices c;
      c.grid = o->grid;
      c.thickness = thickness();
      if (!o->box.empty()) {
        const auto b = parseNumbers(o->box, 6, "--box");
        c.box = std::make_pair(Eigen::Vector3d(b[0], b[1], b[2]), Eigen::Vector3d(b[3], b[4], b[5]));
      }
      c.drop_planes = o->drop_planes;
      const CloudHull h = cloudHull(splitCommas(o->clouds), c);
      grid = h.grid;
      closing = o->close >= 0 ? o->close : 0;
      what = "cloud of " + std::to_string(h.points) + " points" +
             (h.depth ? " (organized: carved as a depth image)"
                      : " (closing radius " + std::to_string(h.closing) + ")") +
             (h.note.empty() ? std::string() : "; " + h.note);
    }
    std::ostringstream msg;
    msg << what << ": grid " << grid.nx() << "x" << grid.ny() << "x" << grid.nz() << ", voxel size "
        << grid.voxelSize() << ", origin " << grid.origin().x() << "," << grid.origin().y() << ","
        << grid.origin().z() << ", " << grid.count() << " voxels";
    if (!o->raw) {
      hull::PostprocessOptions post;
      post.closing = closing;
      post.incomplete = o->incomplete;
      post.pad = 0;  // a PCD of centres has no grid to pad
      const hull::HullReport r = hull::postprocessHull(grid, post);
      msg << "; after post-processing " << grid.count() << " voxels (closing +" << r.closing_voxels
          << ", dropped " << r.dropped_components << " components / " << r.dropped_voxels
          << " voxels, filled " << r.cavities_filled << " cavities / " << r.cavity_voxels
          << " voxels)";
      if (r.empty) msg << "; the hull is EMPTY";
      if (r.touches_border)
        msg << (o->incomplete ? "; leaves the volume at " + std::to_string(r.anchors.size()) +
                                    " border patches (anchors)"
                              : std::string("; the hull TOUCHES THE BORDER of the volume"));
    }
    io::writeVolume(grid, o->out, o->ascii);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << msg.str() << "\nwrote " << o->out << " (" << ms << " ms)\n";
    return 0;
  };
}

}  // namespace

TOPOPOSE_COMMAND("hull",
                 "stage 1: the voxel hull of one frame (silhouettes, depth images, point clouds)",
                 setupHull);

}  // namespace topopose::app
