#include "topopose/pipeline/frame_pipeline.h"

#include "topopose/common/error.h"
#include "topopose/graph/skeleton_graph.h"
#include "topopose/hull/cloud_voxelizer.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/hull/postprocess.h"
#include "topopose/matching/hypothesis_selection.h"
#include "topopose/pipeline/grid_fit.h"
#include "topopose/thinning/thinning.h"

#include <chrono>
#include <optional>
#include <string>
#include <utility>

namespace topopose::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The hypotheses of one frame (docs/ALGORITHMS.md section 7): every closing
// of the hull, every way of cutting the loops its skeleton keeps, each
// aligned with the model by a matching::HypothesisSelection, which picks the
// winner. This side makes the trees and keeps the stages.
class HypothesisSearch {
 public:
  HypothesisSearch(const ModelTree& model, const FrameParameters& p, const FrameResult& frame,
                   int default_closing, bool keep_stages)
      : model_(model),
        p_(p),
        selection_(model, p.matching, p.pick, frame, default_closing),
        keep_stages_(keep_stages) {}

  // 1. The hypotheses of one closing of the hull; true when, picking by
  // closing, a matched one makes the larger closings needless.
  bool tryClosing(VoxelGrid hull, int closing);
  // 1b. The hypotheses of one skeleton of a post-processed hull.
  bool trySkeleton(VoxelGrid hull, VoxelGrid skeleton, const std::vector<Eigen::Vector3i>& anchors,
                   matching::HypothesisSource source);
  // 2. The result: the winner realigned, or the abort of the default closing;
  // with `check`, its extremities kept only where the check puts them.
  FrameResult report(FrameStages* stages, const FrameResult* check);

 private:
  const ModelTree& model_;
  const FrameParameters& p_;
  matching::HypothesisSelection selection_;
  bool keep_stages_;
  std::vector<FrameStages> kept_;
  double t_hull_ = 0, t_thin_ = 0, t_graph_ = 0;
};

bool HypothesisSearch::tryClosing(VoxelGrid hull, int closing) {
  auto t0 = Clock::now();
  hull::PostprocessOptions post;
  post.closing = closing;
  post.incomplete = !model_.complete;
  const hull::HullReport report = hull::postprocessHull(hull, post);
  t_hull_ += msSince(t0);
  matching::HypothesisSource source;
  source.name = "closing " + std::to_string(closing);
  source.closing = closing;
  source.dropped_components = report.dropped_components;
  source.dropped_voxels = report.dropped_voxels;
  source.hull_voxels = hull.count();
  source.voxel_size = hull.voxelSize();
  if (report.empty) {
    selection_.addAborted(source, AbortReason::EmptyHull,
                          "the hull is empty: no voxel is inside every silhouette");
    return false;
  }
  if (model_.complete && report.touches_border) {
    // Its hull is what there is to look at (stages, snapshots).
    if (keep_stages_ && kept_.empty()) kept_.push_back({hull, VoxelGrid()});
    selection_.addAborted(source, AbortReason::HullTouchesBorder,
                          "the hull touches the border of the acquisition volume, but the model '" +
                              model_.name + "' is complete (no limb may leave the volume)");
    return false;
  }
  t0 = Clock::now();
  thinning::ThinningOptions thin;
  thin.anchors = report.anchors;
  thin.persistence = p_.persistence;
  thin.selection = thinning::SelectionRule::MaxDistance;
  VoxelGrid skeleton = thinning::skeletonize(hull, thin);
  t_thin_ += msSince(t0);
  return trySkeleton(std::move(hull), std::move(skeleton), report.anchors, std::move(source));
}

bool HypothesisSearch::trySkeleton(VoxelGrid hull, VoxelGrid skeleton,
                                   const std::vector<Eigen::Vector3i>& anchors,
                                   matching::HypothesisSource source) {
  const auto t0 = Clock::now();
  graph::TreeOptions tree_options;
  tree_options.hull = &hull;
  tree_options.anchors = anchors;
  tree_options.bump_factor = p_.bump_factor;
  tree_options.on_cycle = p_.abort_on_cycle ? graph::CyclePolicy::Abort : graph::CyclePolicy::Break;
  // The model's stub check: the same trees without their stubby end
  // branches, in the same pass.
  tree_options.end_slenderness = p_.end_slenderness < 0 ? model_.end_slenderness : p_.end_slenderness;
  std::vector<SkeletonTree> with_bumps, without_stubs;
  std::vector<SkeletonTree> trees = graph::buildTreeAlternatives(
      skeleton, tree_options, 9, p_.bump_factor > 0 ? &with_bumps : nullptr,
      tree_options.end_slenderness > 0 ? &without_stubs : nullptr);
  t_graph_ += msSince(t0);
  if (keep_stages_) kept_.push_back({std::move(hull), std::move(skeleton)});
  source.tag = kept_.empty() ? 0 : kept_.size() - 1;
  if (trees.front().has_cycle) {
    selection_.addAborted(source, AbortReason::SkeletonHasCycle,
                          "the skeleton has a cycle (the hull has a tunnel); run without "
                          "--on-cycle abort to break cycles at their thinnest point",
                          std::move(trees.front()));
    return false;
  }
  selection_.addTrees(trees, std::move(with_bumps), source, std::move(without_stubs));
  return selection_.settled(source.closing);
}

FrameResult HypothesisSearch::report(FrameStages* stages, const FrameResult* check) {
  if (check)
    selection_.setConfirmation(*check, p_.check_tolerance,
                               "labelled elsewhere on the hull of grid " +
                                   std::to_string(p_.check_grid) + ", so not clear (check_grid)");
  FrameResult out = selection_.report();
  if (stages) {
    const auto win = selection_.winnerTag();
    if (win && *win < kept_.size())
      *stages = std::move(kept_[*win]);
    else if (!win && !kept_.empty())
      *stages = std::move(kept_.front());
  }
  out.timings_ms["hull"] = t_hull_;
  out.timings_ms["thinning"] = t_thin_;
  out.timings_ms["graph"] = t_graph_;
  out.timings_ms["matching"] = selection_.matchingMs();
  return out;
}

}  // namespace

void FramePipeline::setParameters(const FrameParameters& p) {
  if (p.check_grid != 0) VoxelGrid::checkGridSize(p.check_grid, "check_grid");
  if (!(p.check_tolerance > 0))
    throw InputError("check_tolerance: expected a positive share of the extremities' extent");
  params_ = p;
}

FrameResult FramePipeline::emptyResult() const {
  FrameResult r;
  r.model = model_.name;
  r.threshold = params_.matching.threshold;
  return r;
}

FrameResult FramePipeline::processRaw(VoxelGrid raw, const std::vector<int>& given,
                                      FrameStages* stages, const FrameResult* check) const {
  static const std::vector<int> kUnclosed{0};
  const std::vector<int>& closings = given.empty() ? kUnclosed : given;
  const int default_closing = params_.default_closing >= 0 ? params_.default_closing
                              : closings.size() > 1        ? 1
                                                           : closings.front();
  FrameResult r = emptyResult();
  r.grid = GridInfo{raw.dims(), raw.voxelSize(), raw.origin()};
  HypothesisSearch search(model_, params_, r, default_closing, stages != nullptr);
  for (std::size_t ci = 0; ci < closings.size(); ++ci) {
    // The last closing may take the raw hull itself.
    VoxelGrid hull = ci + 1 < closings.size() ? raw : std::move(raw);
    if (search.tryClosing(std::move(hull), closings[ci])) break;
  }
  return search.report(stages, check);
}

FrameResult FramePipeline::process(VoxelGrid raw, FrameStages* stages) const {
  return processRaw(std::move(raw), params_.closings, stages);
}

FrameResult FramePipeline::processHull(const std::function<void(VoxelGrid&, int)>& compute,
                                       const std::vector<int>& closings,
                                       FrameStages* stages) const {
  // The same frame at the check grid first (so that the source's state is
  // the frame's own afterwards); should it fail, it confirms no label.
  std::optional<FrameResult> check;
  double t_check = 0;
  auto t0 = Clock::now();
  if (params_.check_grid > 0) {
    try {
      VoxelGrid coarse;
      compute(coarse, params_.check_grid);
      check = processRaw(std::move(coarse), closings, nullptr);
    } catch (const InputError& e) {
      check = emptyResult();
      check->abort(AbortReason::InputError, e.what());
    }
    t_check = msSince(t0);
  }
  // The frame's hull at the source's grid (0) or at `grid`, labelled.
  auto labelAt = [&](int grid) {
    const auto t_start = Clock::now();
    VoxelGrid raw;
    try {
      compute(raw, grid);
    } catch (const InputError& e) {
      FrameResult failed = emptyResult();
      failed.abort(AbortReason::InputError, e.what());
      failed.timings_ms["hull"] = msSince(t_start);
      return failed;
    }
    const double t_hull = msSince(t_start);
    FrameResult out = processRaw(std::move(raw), closings, stages, check ? &*check : nullptr);
    out.timings_ms["hull"] += t_hull;
    return out;
  };
  FrameResult r = labelAt(0);
  if (params_.fit_grid && r.grid && r.grid->voxel_size > 0) {
    // A frame without a tree (an empty hull, a border contact) keeps its grid.
    const int first = r.grid->dims.maxCoeff();
    const std::optional<double> radius =
        r.tree ? endLimbRadius(*r.tree, r.grid->voxel_size) : std::nullopt;
    const double radius_voxels = radius ? *radius / r.grid->voxel_size : 0.0;
    const int grid = radius ? fittedGrid(first, radius_voxels) : first;
    if (grid != first) {
      double t_first = 0;
      for (const char* stage : {"hull", "thinning", "graph", "matching"})
        if (r.timings_ms.count(stage)) t_first += r.timings_ms.at(stage);
      FrameResult again = labelAt(grid);
      // A source that cannot make the finer hull (memory, a camera's
      // bounds) leaves the first labelling.
      if (again.reason != AbortReason::InputError) {
        r = std::move(again);
        r.timings_ms["first"] = t_first;
      }
    }
    if (r.grid) {
      r.grid->first_grid = first;
      r.grid->limb_radius = radius_voxels;
    }
  }
  if (check) r.timings_ms["check"] = t_check;
  return r;
}

namespace {
// A source's hull at its own grid (0) or at the one given, its own restored.
template <class Source>
std::function<void(VoxelGrid&, int)> hullOf(Source& source) {
  return [&source](VoxelGrid& g, int grid) {
    const int own = source.getGridSize();
    if (grid <= 0 || grid == own) return source.compute(g);
    source.setGridSize(grid);
    try {
      source.compute(g);
    } catch (...) {
      source.setGridSize(own);
      throw;
    }
    source.setGridSize(own);
  };
}
}  // namespace

FrameResult FramePipeline::process(hull::VisualHullSource& source, FrameStages* stages) const {
  return processHull(hullOf(source), params_.closings, stages);
}

FrameResult FramePipeline::process(hull::DepthHullSource& source, FrameStages* stages) const {
  return processHull(hullOf(source), params_.closings, stages);
}

FrameResult FramePipeline::process(hull::CloudVoxelizer& voxelizer, FrameStages* stages) const {
  FrameResult r = processHull(hullOf(voxelizer), params_.cloud_closings, stages);
  const std::string scene = r.reason == AbortReason::InputError ? "" : voxelizer.sceneSummary();
  if (!scene.empty()) r.message += (r.message.empty() ? "" : "; ") + scene;
  return r;
}

FrameResult FramePipeline::processSkeleton(const VoxelGrid& hull, const VoxelGrid& skeleton,
                                           const std::vector<Eigen::Vector3i>& anchors) const {
  FrameResult r = emptyResult();
  r.grid = GridInfo{hull.dims(), hull.voxelSize(), hull.origin()};
  HypothesisSearch search(model_, params_, r, -1, false);
  matching::HypothesisSource source;
  source.name = "skeleton";
  source.hull_voxels = hull.count();
  source.voxel_size = hull.voxelSize();
  search.trySkeleton(hull, skeleton, anchors, source);
  FrameResult out = search.report(nullptr, nullptr);
  for (const char* stage : {"hull", "thinning"}) out.timings_ms.erase(stage);  // not run here
  return out;
}

FrameResult FramePipeline::processTree(const SkeletonTree& tree) const {
  // `topopose match` does the same.
  matching::HypothesisSelection selection(model_, params_.matching, params_.pick, emptyResult());
  selection.addTrees({tree}, {}, {"tree"});
  FrameResult out = selection.report();
  out.timings_ms["matching"] = selection.matchingMs();
  return out;
}

}  // namespace topopose::pipeline
