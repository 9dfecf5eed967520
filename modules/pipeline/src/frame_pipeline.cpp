#include "topopose/pipeline/frame_pipeline.h"

#include "topopose/graph/skeleton_graph.h"
#include "topopose/hull/postprocess.h"
#include "topopose/thinning/thinning.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace topopose::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Matched beats partial beats aborted.
int statusRank(const FrameResult& r) { return r.matched ? 0 : r.partial ? 1 : 2; }

}  // namespace

FrameResult FramePipeline::process(VoxelGrid raw, FrameStages* stages) const {
  static const std::vector<int> kUnclosed{0};
  const std::vector<int>& closings = params_.closings.empty() ? kUnclosed : params_.closings;
  const int default_closing = params_.default_closing >= 0 ? params_.default_closing
                              : closings.size() > 1        ? 1
                                                           : closings.front();
  FrameResult r;
  r.model = model_.name;
  r.threshold = params_.matching.threshold;
  r.grid = GridInfo{raw.dims(), raw.voxelSize(), raw.origin()};

  matching::TreeMatchingRegistration reg;
  reg.setModel(model_);
  matching::MatchingParameters params = params_.matching;
  // Stubs and resting ends do not rank the hypotheses (a hypothesis whose
  // only fault is a short limb would lose to a matched one of a larger
  // closing, which is more often wrong: docs/ALGORITHMS.md section 7); the
  // winner is checked below.
  params.min_limb_ratio = 0;
  params.drop_resting_ends = false;
  params.confidence = false;  // for the winner only, below
  reg.setParameters(params);

  // 1. Hypotheses: every closing, every way of cutting the loops that remain.
  // `tried` lists them all (aborted before alignment or not); the aligned
  // ones are kept with the index of their entry.
  struct Aligned {
    FrameResult result;
    int closing = 0;
    std::size_t entry = 0;  // into tried
    std::size_t stage = 0;  // into kept (when stages are asked for)
    std::size_t hull_voxels = 0;
    double voxel_size = 0.0;
    std::optional<SkeletonTree> with_bumps;  // its tree before bumps were pruned, when any were
  };
  std::vector<HypothesisInfo> tried;
  std::vector<Aligned> aligned;
  std::vector<FrameStages> kept;
  std::optional<FrameResult> abort_of_default;  // reported when nothing could be aligned
  double t_hull = 0, t_thin = 0, t_graph = 0, t_match = 0;
  for (std::size_t ci = 0; ci < closings.size(); ++ci) {
    const int closing = closings[ci];
    const std::string name = "closing " + std::to_string(closing);
    auto t0 = Clock::now();
    // The last closing may take the raw hull itself.
    VoxelGrid hull = ci + 1 < closings.size() ? raw : std::move(raw);
    hull::PostprocessOptions post;
    post.closing = closing;
    post.incomplete = !model_.complete;
    const hull::HullReport report = hull::postprocessHull(hull, post);
    t_hull += msSince(t0);
    r.dropped_components = report.dropped_components;
    r.dropped_voxels = report.dropped_voxels;
    const std::size_t hull_voxels = hull.count();
    auto abortHypothesis = [&](AbortReason why, const std::string& text,
                               std::optional<SkeletonTree> tree) {
      tried.push_back({name, "aborted", std::nullopt});
      if (abort_of_default && closing != default_closing) return;
      FrameResult a = r;
      a.tree = std::move(tree);
      a.abort(why, text);
      abort_of_default = std::move(a);
    };
    if (report.empty) {
      abortHypothesis(AbortReason::EmptyHull, "the hull is empty: no voxel is inside every silhouette",
                      std::nullopt);
      continue;
    }
    if (model_.complete && report.touches_border) {
      // Its hull is what there is to look at (stages, snapshots).
      if (stages && kept.empty()) kept.push_back({hull, VoxelGrid()});
      abortHypothesis(AbortReason::HullTouchesBorder,
                      "the hull touches the border of the acquisition volume, but the model '" +
                          model_.name + "' is complete (no limb may leave the volume)",
                      std::nullopt);
      continue;
    }
    t0 = Clock::now();
    thinning::ThinningOptions thin;
    thin.anchors = report.anchors;
    thin.persistence = params_.persistence;
    thin.selection = thinning::SelectionRule::MaxDistance;
    VoxelGrid skeleton = thinning::skeletonize(hull, thin);
    t_thin += msSince(t0);
    t0 = Clock::now();
    graph::TreeOptions tree_options;
    tree_options.hull = &hull;
    tree_options.anchors = report.anchors;
    tree_options.bump_factor = params_.bump_factor;
    tree_options.on_cycle = params_.abort_on_cycle ? graph::CyclePolicy::Abort : graph::CyclePolicy::Break;
    std::vector<SkeletonTree> with_bumps;
    std::vector<SkeletonTree> trees =
        graph::buildTreeAlternatives(skeleton, tree_options, 9,
                                     params_.bump_factor > 0 ? &with_bumps : nullptr);
    t_graph += msSince(t0);
    if (stages) kept.push_back({std::move(hull), std::move(skeleton)});
    if (trees.front().has_cycle) {
      abortHypothesis(AbortReason::SkeletonHasCycle,
                      "the skeleton has a cycle (the hull has a tunnel); run without --on-cycle "
                      "abort to break cycles at their thinnest point",
                      std::move(trees.front()));
      continue;
    }
    t0 = Clock::now();
    for (std::size_t i = 0; i < trees.size(); ++i) {
      reg.setInputTree(trees[i]);
      Aligned h;
      h.result = r;
      reg.align(h.result);
      h.result.cycles_broken = trees[i].cycles_broken;
      h.closing = closing;
      h.hull_voxels = hull_voxels;
      h.voxel_size = hull.voxelSize();
      if (trees[i].bumps_pruned > 0 && i < with_bumps.size()) h.with_bumps = std::move(with_bumps[i]);
      h.entry = tried.size();
      h.stage = kept.empty() ? 0 : kept.size() - 1;
      tried.push_back({trees.size() > 1 ? name + ", cut " + std::to_string(i) : name,
                       h.result.status(), h.result.distance});
      aligned.push_back(std::move(h));
    }
    t_match += msSince(t0);
    // Picking by closing, a matched hypothesis of this closing beats every
    // one of a larger closing: those need not be computed.
    if (params_.pick == Pick::Closing &&
        std::any_of(aligned.begin(), aligned.end(), [&](const Aligned& a) {
          return a.closing == closing && a.result.matched;
        }))
      break;
  }
  r.timings_ms["hull"] = t_hull;
  r.timings_ms["thinning"] = t_thin;
  r.timings_ms["graph"] = t_graph;

  FrameResult out;
  if (aligned.empty()) {
    out = abort_of_default ? std::move(*abort_of_default) : r;
    if (stages && !kept.empty()) *stages = std::move(kept.front());
  } else {
    // 2. The winner: matched before partial before aborted; then (picking by
    // closing, the default) the smaller closing; then the lower distance.
    // Ties: the earlier hypothesis (the default cut).
    auto better = [&](const Aligned& a, const Aligned& b) {
      const int ra = statusRank(a.result), rb = statusRank(b.result);
      if (ra != rb) return ra < rb;
      if (params_.pick == Pick::Closing && a.closing != b.closing) return a.closing < b.closing;
      return a.result.distance.value_or(std::numeric_limits<double>::infinity()) <
             b.result.distance.value_or(std::numeric_limits<double>::infinity());
    };
    std::size_t best = 0;
    for (std::size_t i = 1; i < aligned.size(); ++i)
      if (better(aligned[i], aligned[best])) best = i;
    // 3. The winner again, now with its stubs and its confidence (one
    // alignment per part: only for the one reported).
    const auto t0 = Clock::now();
    const Aligned& win = aligned[best];
    params.confidence = params_.matching.confidence;
    params.min_limb_ratio = params_.matching.min_limb_ratio;
    params.drop_resting_ends = params_.matching.drop_resting_ends;
    reg.setParameters(params);
    // The same skeleton with its bumps kept: a short branch the rule removed
    // may have been a real limb's stub, so a label is kept only where both
    // trees put it.
    std::optional<FrameResult> with_bumps;
    if (win.with_bumps) {
      reg.setInputTree(*win.with_bumps);
      with_bumps = r;
      reg.align(*with_bumps);
    }
    reg.setInputTree(*win.result.tree);
    out = r;
    reg.align(out);
    if (with_bumps)
      reg.keepAgreedExtremities(out, *with_bumps, win.voxel_size,
                                "labelled elsewhere when the skeleton's " +
                                    std::to_string(win.result.tree->bumps_pruned) +
                                    " bump(s) are kept, so not clear");
    out.cycles_broken = win.result.cycles_broken;
    out.dropped_components = win.result.dropped_components;
    out.dropped_voxels = win.result.dropped_voxels;
    // Several subjects (or a subject and clutter of its size): the largest is
    // labelled, and the result says so.
    if (win.result.dropped_voxels * 10 >= win.hull_voxels)
      out.message += std::string(out.message.empty() ? "" : "; ") +
                     "the largest of several shapes is labelled, " +
                     std::to_string(win.result.dropped_components) + " other(s) (" +
                     std::to_string(win.result.dropped_voxels) + " voxels) were dropped";
    t_match += msSince(t0);
    out.hypothesis = static_cast<int>(win.entry);
    if (stages) *stages = std::move(kept[win.stage]);
  }
  if (tried.size() > 1) out.hypotheses = std::move(tried);
  out.timings_ms = r.timings_ms;
  out.timings_ms["matching"] = t_match;
  return out;
}

}  // namespace topopose::pipeline
