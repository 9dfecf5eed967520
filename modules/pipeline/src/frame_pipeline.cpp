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

// The hypotheses of one frame (docs/ALGORITHMS.md section 7): every closing
// of the hull, every way of cutting the loops its skeleton keeps, each
// aligned with the model; then the winner, aligned again with what ranks no
// hypothesis (stubs, resting ends, confidence).
class HypothesisSearch {
 public:
  HypothesisSearch(const ModelTree& model, const FrameParameters& p, const FrameResult& frame,
                   bool keep_stages)
      : model_(model), p_(p), r_(frame), keep_stages_(keep_stages) {
    reg_.setModel(model_);
    params_ = p_.matching;
    // Stubs and resting ends do not rank the hypotheses (a hypothesis whose
    // only fault is a short limb would lose to a matched one of a larger
    // closing, which is more often wrong: docs/ALGORITHMS.md section 7); the
    // winner is checked in report().
    params_.min_limb_ratio = 0;
    params_.drop_resting_ends = false;
    params_.confidence = false;  // for the winner only
    reg_.setParameters(params_);
  }

  // 1. The hypotheses of one closing of the hull; true when, picking by
  // closing, a matched one makes the larger closings needless.
  bool tryClosing(VoxelGrid hull, int closing, int default_closing);
  // 2-3. The result: the winner realigned, or the abort of the default closing.
  FrameResult report(FrameStages* stages);

 private:
  struct Aligned {
    FrameResult result;
    int closing = 0;
    std::size_t entry = 0;  // into tried_
    std::size_t stage = 0;  // into kept_ (when stages are asked for)
    std::size_t hull_voxels = 0;
    double voxel_size = 0.0;
    std::optional<SkeletonTree> with_bumps;  // its tree before bumps were pruned, when any were
  };
  void abortHypothesis(const std::string& name, int closing, int default_closing,
                       AbortReason why, const std::string& text, std::optional<SkeletonTree> tree);
  std::size_t best() const;
  FrameResult realign(const Aligned& win);

  const ModelTree& model_;
  const FrameParameters& p_;
  FrameResult r_;  // what every hypothesis starts from
  bool keep_stages_;
  matching::TreeMatchingRegistration reg_;
  matching::MatchingParameters params_;
  // `tried_` lists every hypothesis (aborted before alignment or not); the
  // aligned ones are kept with the index of their entry.
  std::vector<HypothesisInfo> tried_;
  std::vector<Aligned> aligned_;
  std::vector<FrameStages> kept_;
  std::optional<FrameResult> abort_of_default_;  // reported when nothing could be aligned
  double t_hull_ = 0, t_thin_ = 0, t_graph_ = 0, t_match_ = 0;
};

void HypothesisSearch::abortHypothesis(const std::string& name, int closing, int default_closing,
                                       AbortReason why, const std::string& text,
                                       std::optional<SkeletonTree> tree) {
  tried_.push_back({name, "aborted", std::nullopt});
  if (abort_of_default_ && closing != default_closing) return;
  FrameResult a = r_;
  a.tree = std::move(tree);
  a.abort(why, text);
  abort_of_default_ = std::move(a);
}

bool HypothesisSearch::tryClosing(VoxelGrid hull, int closing, int default_closing) {
  const std::string name = "closing " + std::to_string(closing);
  auto t0 = Clock::now();
  hull::PostprocessOptions post;
  post.closing = closing;
  post.incomplete = !model_.complete;
  const hull::HullReport report = hull::postprocessHull(hull, post);
  t_hull_ += msSince(t0);
  r_.dropped_components = report.dropped_components;
  r_.dropped_voxels = report.dropped_voxels;
  const std::size_t hull_voxels = hull.count();
  if (report.empty) {
    abortHypothesis(name, closing, default_closing, AbortReason::EmptyHull,
                    "the hull is empty: no voxel is inside every silhouette", std::nullopt);
    return false;
  }
  if (model_.complete && report.touches_border) {
    // Its hull is what there is to look at (stages, snapshots).
    if (keep_stages_ && kept_.empty()) kept_.push_back({hull, VoxelGrid()});
    abortHypothesis(name, closing, default_closing, AbortReason::HullTouchesBorder,
                    "the hull touches the border of the acquisition volume, but the model '" +
                        model_.name + "' is complete (no limb may leave the volume)",
                    std::nullopt);
    return false;
  }
  t0 = Clock::now();
  thinning::ThinningOptions thin;
  thin.anchors = report.anchors;
  thin.persistence = p_.persistence;
  thin.selection = thinning::SelectionRule::MaxDistance;
  VoxelGrid skeleton = thinning::skeletonize(hull, thin);
  t_thin_ += msSince(t0);
  t0 = Clock::now();
  graph::TreeOptions tree_options;
  tree_options.hull = &hull;
  tree_options.anchors = report.anchors;
  tree_options.bump_factor = p_.bump_factor;
  tree_options.on_cycle = p_.abort_on_cycle ? graph::CyclePolicy::Abort : graph::CyclePolicy::Break;
  std::vector<SkeletonTree> with_bumps;
  std::vector<SkeletonTree> trees = graph::buildTreeAlternatives(
      skeleton, tree_options, 9, p_.bump_factor > 0 ? &with_bumps : nullptr);
  t_graph_ += msSince(t0);
  const double voxel_size = hull.voxelSize();
  if (keep_stages_) kept_.push_back({std::move(hull), std::move(skeleton)});
  if (trees.front().has_cycle) {
    abortHypothesis(name, closing, default_closing, AbortReason::SkeletonHasCycle,
                    "the skeleton has a cycle (the hull has a tunnel); run without --on-cycle "
                    "abort to break cycles at their thinnest point",
                    std::move(trees.front()));
    return false;
  }
  t0 = Clock::now();
  for (std::size_t i = 0; i < trees.size(); ++i) {
    reg_.setInputTree(trees[i]);
    Aligned h;
    h.result = r_;
    reg_.align(h.result);
    h.result.cycles_broken = trees[i].cycles_broken;
    h.closing = closing;
    h.hull_voxels = hull_voxels;
    h.voxel_size = voxel_size;
    if (trees[i].bumps_pruned > 0 && i < with_bumps.size()) h.with_bumps = std::move(with_bumps[i]);
    h.entry = tried_.size();
    h.stage = kept_.empty() ? 0 : kept_.size() - 1;
    tried_.push_back({trees.size() > 1 ? name + ", cut " + std::to_string(i) : name,
                      h.result.status(), h.result.distance});
    aligned_.push_back(std::move(h));
  }
  t_match_ += msSince(t0);
  // Picking by closing, a matched hypothesis of this closing beats every
  // one of a larger closing: those need not be computed.
  return p_.pick == Pick::Closing &&
         std::any_of(aligned_.begin(), aligned_.end(), [&](const Aligned& a) {
           return a.closing == closing && a.result.matched;
         });
}

// 2. The winner: matched before partial before aborted; then (picking by
// closing, the default) the smaller closing; then the lower distance. Ties:
// the earlier hypothesis (the default cut).
std::size_t HypothesisSearch::best() const {
  auto better = [&](const Aligned& a, const Aligned& b) {
    const int ra = statusRank(a.result), rb = statusRank(b.result);
    if (ra != rb) return ra < rb;
    if (p_.pick == Pick::Closing && a.closing != b.closing) return a.closing < b.closing;
    return a.result.distance.value_or(std::numeric_limits<double>::infinity()) <
           b.result.distance.value_or(std::numeric_limits<double>::infinity());
  };
  std::size_t b = 0;
  for (std::size_t i = 1; i < aligned_.size(); ++i)
    if (better(aligned_[i], aligned_[b])) b = i;
  return b;
}

// 3. The winner again, now with its stubs and its confidence (one alignment
// per part: only for the one reported).
FrameResult HypothesisSearch::realign(const Aligned& win) {
  const auto t0 = Clock::now();
  params_.confidence = p_.matching.confidence;
  params_.min_limb_ratio = p_.matching.min_limb_ratio;
  params_.drop_resting_ends = p_.matching.drop_resting_ends;
  reg_.setParameters(params_);
  // The same skeleton with its bumps kept: a short branch the rule removed
  // may have been a real limb's stub, so a label is kept only where both
  // trees put it.
  std::optional<FrameResult> with_bumps;
  if (win.with_bumps) {
    reg_.setInputTree(*win.with_bumps);
    with_bumps = r_;
    reg_.align(*with_bumps);
  }
  reg_.setInputTree(*win.result.tree);
  FrameResult out = r_;
  reg_.align(out);
  if (with_bumps)
    reg_.keepAgreedExtremities(out, *with_bumps, win.voxel_size,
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
  t_match_ += msSince(t0);
  out.hypothesis = static_cast<int>(win.entry);
  return out;
}

FrameResult HypothesisSearch::report(FrameStages* stages) {
  r_.timings_ms["hull"] = t_hull_;
  r_.timings_ms["thinning"] = t_thin_;
  r_.timings_ms["graph"] = t_graph_;
  FrameResult out;
  if (aligned_.empty()) {
    out = abort_of_default_ ? std::move(*abort_of_default_) : r_;
    if (stages && !kept_.empty()) *stages = std::move(kept_.front());
  } else {
    const Aligned& win = aligned_[best()];
    out = realign(win);
    if (stages) *stages = std::move(kept_[win.stage]);
  }
  if (tried_.size() > 1) out.hypotheses = std::move(tried_);
  out.timings_ms = r_.timings_ms;
  out.timings_ms["matching"] = t_match_;
  return out;
}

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
  HypothesisSearch search(model_, params_, r, stages != nullptr);
  for (std::size_t ci = 0; ci < closings.size(); ++ci) {
    // The last closing may take the raw hull itself.
    VoxelGrid hull = ci + 1 < closings.size() ? raw : std::move(raw);
    if (search.tryClosing(std::move(hull), closings[ci], default_closing)) break;
  }
  return search.report(stages);
}

}  // namespace topopose::pipeline
