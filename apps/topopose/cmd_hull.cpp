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
#include "topopose/pipeline/grid_fit.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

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

struct HullOptions {
  std::string rig, depth_rig, box, out, model;
  std::vector<std::string> clouds;
  int frame = -1, grid = kAutoGrid, threads = 1, close = -1;
  double thickness = 0.0;
  bool drop_planes = false;
  bool incomplete = false, raw = false, ascii = false;
};

// A hull before post-processing: the grid, the closing it gets by default,
// and what it is, for the message.
struct SourcedHull {
  VoxelGrid grid;
  int closing = 0;
  std::string what;
  std::string fit;  // --grid auto: what fitting the grid did
};

// --frame, or the first frame a rig has every file for.
int frameToRead(int frame, const std::vector<int>& frames, const std::string& rig_path) {
  if (frame >= 0) return frame;
  if (frames.empty())
    throw InputError(rig_path + ": no frame with a file for every camera (give --frame)");
  return frames.front();
}

// The hull of a rig's frame from a source given its rig and images: the
// grid and threads of the options, closing 1 unless --close says otherwise.
template <typename Source>
SourcedHull rigHull(Source& src, const HullOptions& o, std::string what) {
  src.setGridSize(sourceGrid(o.grid));
  src.setThreads(o.threads);
  SourcedHull h;
  if (o.grid == kAutoGrid) h.fit = describeFit(pipeline::fitSourceGrid(src, o.incomplete));
  src.compute(h.grid);
  h.closing = o.close >= 0 ? o.close : 1;
  h.what = std::move(what);
  return h;
}

SourcedHull visualHull(const HullOptions& o) {
  const Rig rig = io::readRig(o.rig);
  const int frame = frameToRead(o.frame, io::rigFrames(rig), o.rig);
  hull::VisualHullSource src;
  src.setRig(rig);
  src.setBackgrounds(io::readBackgrounds(rig));
  src.setFrameImages(io::readFrameImages(rig, frame));
  return rigHull(src, o,
                 "visual hull of frame " + std::to_string(frame) + " (" +
                     std::to_string(rig.cameras.size()) + " cameras)");
}

SourcedHull depthHull(const HullOptions& o, double thickness) {
  const DepthRig rig = io::readDepthRig(o.depth_rig);
  const int frame = frameToRead(o.frame, io::depthRigFrames(rig), o.depth_rig);
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setThickness(thickness);
  src.setDepthImages(io::readDepthFrame(rig, frame));
  return rigHull(src, o, "depth hull of frame " + std::to_string(frame));
}

SourcedHull cloudsHull(const HullOptions& o, double thickness) {
  CloudChoices c;
  c.grid = o.grid;
  c.thickness = thickness;
  if (!o.box.empty()) {
    const auto b = parseNumbers(o.box, 6, "--box");
    c.box = std::make_pair(Eigen::Vector3d(b[0], b[1], b[2]), Eigen::Vector3d(b[3], b[4], b[5]));
  }
  c.drop_planes = o.drop_planes;
  c.incomplete = o.incomplete;
  const CloudHull ch = cloudHull(splitCommas(o.clouds), c);
  SourcedHull h;
  h.grid = ch.grid;
  h.fit = ch.fit;
  h.closing = o.close >= 0 ? o.close : 0;
  h.what = "cloud of " + std::to_string(ch.points) + " points" +
           (ch.depth ? " (organized: carved as a depth image)"
                     : " (closing radius " + std::to_string(ch.closing) + ")") +
           (ch.note.empty() ? std::string() : "; " + ch.note);
  return h;
}

// Post-processes the hull in place; what it did, for the message.
std::string postprocess(VoxelGrid& grid, int closing, bool incomplete) {
  hull::PostprocessOptions post;
  post.closing = closing;
  post.incomplete = incomplete;
  post.pad = 0;  // a PCD of centres has no grid to pad
  const hull::HullReport r = hull::postprocessHull(grid, post);
  std::ostringstream msg;
  msg << "; after post-processing " << grid.count() << " voxels (closing +" << r.closing_voxels
      << ", dropped " << r.dropped_components << " components / " << r.dropped_voxels
      << " voxels, filled " << r.cavities_filled << " cavities / " << r.cavity_voxels
      << " voxels)";
  if (r.empty) msg << "; the hull is EMPTY";
  if (r.touches_border)
    msg << (incomplete ? "; leaves the volume at " + std::to_string(r.anchors.size()) +
                             " border patches (anchors)"
                       : std::string("; the hull TOUCHES THE BORDER of the volume"));
  return msg.str();
}

int runHull(const HullOptions& o) {
  // A model given is read (and checked) whatever the input.
  const double default_thickness =
      defaultThickness(o.model.empty() ? ModelTree{} : loadModel(o.model));
  const double thickness = o.thickness > 0 ? o.thickness : default_thickness;
  const int sources = !o.rig.empty() + !o.depth_rig.empty() + !o.clouds.empty();
  if (sources != 1) throw InputError("give exactly one input: --rig, --depth-rig or --cloud");
  if (!o.box.empty() && o.clouds.empty())
    throw InputError("--box: only with --cloud (rigs give their own volume)");
  if (o.drop_planes && o.clouds.empty())
    throw InputError("--drop-planes: only with --cloud (a rig's volume holds only the subject)");
  const auto t0 = std::chrono::steady_clock::now();
  SourcedHull h = !o.rig.empty()         ? visualHull(o)
                  : !o.depth_rig.empty() ? depthHull(o, thickness)
                                         : cloudsHull(o, thickness);
  VoxelGrid& grid = h.grid;
  std::ostringstream msg;
  msg << h.what << ": grid " << grid.nx() << "x" << grid.ny() << "x" << grid.nz()
      << (h.fit.empty() ? "" : " (" + h.fit + ")")
      << ", voxel size " << grid.voxelSize() << ", origin " << grid.origin().x() << ","
      << grid.origin().y() << "," << grid.origin().z() << ", " << grid.count() << " voxels";
  if (!o.raw) msg << postprocess(grid, h.closing, o.incomplete);
  io::writeVolume(grid, o.out, o.ascii);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << msg.str() << "\nwrote " << o.out << " (" << ms << " ms)\n";
  return 0;
}

std::function<int()> setupHull(CLI::App& sub) {
  auto o = std::make_shared<HullOptions>();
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
  return [o]() { return runHull(*o); };
}

}  // namespace

TOPOPOSE_COMMAND("hull",
                 "stage 1: the voxel hull of one frame (silhouettes, depth images, point clouds)",
                 setupHull);

}  // namespace topopose::app
