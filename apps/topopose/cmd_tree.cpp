// topopose tree: stage 3, the data tree of a skeleton (FORMATS.md section 6,
// the "tree" object of section 3).
#include "command.h"

#include "cli_util.h"
#include "stage_options.h"
#include "topopose/common/error.h"
#include "topopose/graph/skeleton_graph.h"
#include "topopose/io/model_io.h"
#include "topopose/io/tree_io.h"
#include "topopose/io/volume_io.h"
#include "topopose/pipeline/frame_pipeline.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace {

// "border" or "X,Y,Z;X,Y,Z;..." (world points, snapped to the lattice).
std::vector<Eigen::Vector3d> parseAnchorPoints(const std::string& text) {
  std::vector<Eigen::Vector3d> points;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';'))
    if (!item.empty()) points.push_back(topopose::app::parseVec3(item, "--anchors"));
  if (points.empty())
    throw topopose::InputError("--anchors: expected \"border\" or X,Y,Z[;X,Y,Z...], got \"" +
                               text + "\"");
  return points;
}

struct Options {
  std::string in, out, hull, origin, anchors, on_cycle = "break", model, up = "0,0,1";
  double threshold = 2.0;
  double voxel_size = 0.0;
  bool voxel_size_given = false;
  bool keep_stumps = false;
  double bump_factor = topopose::graph::TreeOptions{}.bump_factor;
};

// With --model: the trees of every way of cutting the skeleton's loops, each
// aligned as `run` aligns them (pipeline::FramePipeline::processSkeleton);
// the winner's tree. `chosen` receives what was chosen, for the summary line.
topopose::SkeletonTree treeRunWouldLabel(const Options& o, const topopose::VoxelGrid& skeleton,
                                         const topopose::VoxelGrid& hull,
                                         const topopose::graph::TreeOptions& opt,
                                         std::string& chosen) {
  using namespace topopose;
  if (o.keep_stumps)
    throw InputError("--keep-stumps: not with --model (run removes the stumps of its cuts)");
  if (!(o.threshold >= 0)) throw InputError("--threshold: expected a number >= 0");
  const Eigen::Vector3d up = app::parseVec3(o.up, "--up");
  if (!(up.norm() > 0)) throw InputError("--up: a zero vector is not a direction");
  pipeline::FramePipeline labeller;
  labeller.setModel(io::readModel(o.model, io::modelSearchDirs(TOPOPOSE_DATA_DIR)));
  pipeline::FrameParameters p;
  p.bump_factor = opt.bump_factor;
  p.abort_on_cycle = opt.on_cycle == graph::CyclePolicy::Abort;
  p.matching.threshold = o.threshold;
  p.matching.up = up.normalized();
  labeller.setParameters(p);
  const FrameResult r = labeller.processSkeleton(hull, skeleton, opt.anchors);
  if (!r.tree) return graph::buildTree(skeleton, opt);
  std::ostringstream s;
  s << "; ";
  if (!r.hypotheses.empty()) s << "cut " << r.hypothesis << " of " << r.hypotheses.size() << ", ";
  s << r.status() << " by model \"" << r.model << "\"";
  if (!r.matched && !r.partial) s << " (" << toString(r.reason) << ")";
  chosen = s.str();
  return *r.tree;
}

}  // namespace

TOPOPOSE_COMMAND(
    "tree", "stage 3: the data tree of a skeleton", [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--in", o->in, "skeleton volume (PCD/PLY of voxel centres)")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option_function<double>(
      "--voxel-size", [o](const double& v) { o->voxel_size = v, o->voxel_size_given = true; },
                     "lattice spacing, world units: for volumes that do not carry their lattice");
      sub.add_option("--origin", o->origin,
                     "X,Y,Z: a lattice point (default: the files', else the minimum corner of the "
                     "points)");
      sub.add_option("--hull", o->hull,
                     "hull volume the skeleton was thinned from: limb tips, thinnest cuts")
          ->check(CLI::ExistingFile);
      sub.add_option("--anchors", o->anchors,
                     "border: skeleton ends on a flat cut of the hull's box (needs --hull;\n"
                     "incomplete models, e.g. a forearm leaving the volume), or explicit\n"
                     "X,Y,Z[;X,Y,Z...] points; their edges become infinite");
      topopose::app::addOnCycleOption(sub, o->on_cycle);
      topopose::app::addBumpFactorOption(sub, o->bump_factor);
      sub.add_flag("--keep-stumps", o->keep_stumps,
                   "keep the short branch a cut leaves on a thick junction (default: remove)");
      sub.add_option("--model", o->model,
                     "human | hand | quadruped | model.json: of the trees of every way of cutting\n"
                     "the skeleton's loops, write the one `run` would label with its default\n"
                     "matching options (needs --hull; default: the first cut, with no model)");
      sub.add_option("--up", o->up, "X,Y,Z: world up, with --model (default 0,0,1)");
      sub.add_option("--threshold", o->threshold, "T_d, with --model (default 2.0)");
      sub.add_option("--out", o->out, "tree JSON to write")->required();
      sub.footer(
          "Example:\n"
          "  topopose skeletonize --in hull.pcd --out skeleton.pcd\n"
          "  topopose tree --in skeleton.pcd --hull hull.pcd --out tree.json\n"
          "  topopose tree --in skeleton.pcd --hull hull.pcd --model human --out tree.json\n"
          "Prints one line: vertices, ends, junctions, edges, cycles cut and bumps pruned\n"
          "(bumps need --hull). Exit status 0 (also when a cycle is kept with --on-cycle\n"
          "abort), 1 for bad input.");

      return std::function<int()>([o] {
        using namespace topopose;
        std::optional<double> voxel_size = app::voxelSizeOption(o->voxel_size_given, o->voxel_size);
        std::optional<Eigen::Vector3d> origin;
        if (!o->origin.empty()) origin = app::parseVec3(o->origin, "--origin");

        std::optional<VoxelGrid> hull;
        if (!o->hull.empty()) {
          hull = io::readVolume(o->hull, voxel_size, origin);
          // The skeleton on the hull's lattice (checked when it has its own).
          voxel_size = hull->voxelSize();
          origin = hull->origin();
        }
        const VoxelGrid skeleton = io::readVolume(o->in, voxel_size, origin);

        graph::TreeOptions opt;
        opt.on_cycle = o->on_cycle == "abort" ? graph::CyclePolicy::Abort
                                              : graph::CyclePolicy::Break;
        opt.prune_cut_stumps = !o->keep_stumps;
        opt.bump_factor = o->bump_factor;
        if (hull) opt.hull = &*hull;
        try {
          if (!o->model.empty() && !hull)
            throw InputError("--model needs --hull: run aligns the trees of the hull's skeleton");
          if (o->anchors == "border") {
            if (!hull)
              throw InputError(
                  "--anchors border needs --hull: the border is where the hull is cut flat by "
                  "the acquisition box");
            opt.anchors = graph::anchorsOnHullBox(skeleton, *hull);
          } else if (!o->anchors.empty()) {
            for (const auto& p : parseAnchorPoints(o->anchors))
              opt.anchors.push_back(skeleton.toVoxel(p));
          }
          std::string chosen;
          const SkeletonTree tree =
              o->model.empty() ? graph::buildTree(skeleton, opt) : treeRunWouldLabel(*o, skeleton, *hull, opt, chosen);
          io::writeTree(tree, o->out);
          int ends = 0, junctions = 0, anchors = 0;
          for (const auto& v : tree.vertices) {
            ends += v.kind == VertexKind::Ending ? 1 : 0;
            junctions += v.kind == VertexKind::Junction ? 1 : 0;
            anchors += v.anchor ? 1 : 0;
          }
          std::cout << "tree: " << tree.vertices.size() << " vertices (" << ends << " ends, "
                    << junctions << " junctions, " << anchors << " anchors), "
                    << tree.edges.size() << " edges, " << tree.cycles_broken
                    << " cycles broken, " << tree.bumps_pruned << " bumps pruned";
          if (tree.has_cycle) std::cout << "; the skeleton has a cycle (skeleton_has_cycle)";
          std::cout << chosen;
          std::cout << " -> " << o->out << "\n";
        } catch (const std::invalid_argument& e) {
          throw InputError(o->in + " and " + o->hull + ": " + e.what());
        }
        return 0;
      });
    });
