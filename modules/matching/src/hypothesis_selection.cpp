#include "topopose/matching/hypothesis_selection.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <utility>

namespace topopose::matching {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Matched beats partial beats aborted.
int statusRank(const FrameResult& r) { return r.matched ? 0 : r.partial ? 1 : 2; }

}  // namespace

HypothesisSelection::HypothesisSelection(const ModelTree& model, const MatchingParameters& params,
                                         Pick pick, const FrameResult& frame, int default_closing)
    : full_(params), pick_(pick), frame_(frame), default_closing_(default_closing) {
  reg_.setModel(model);
  // Stubs and resting ends do not rank the hypotheses (a hypothesis whose
  // only fault is a short limb would lose to a matched one of a larger
  // closing, which is more often wrong: docs/ALGORITHMS.md section 7); the
  // winner is checked in report().
  MatchingParameters ranking = params;
  ranking.min_limb_ratio = 0;
  ranking.resting_ends = RestingEnds::Keep;
  ranking.confidence = false;  // for the winner only
  ranking.complete_threshold = ranking.threshold;  // likewise: off while ranking
  reg_.setParameters(ranking);
}

void HypothesisSelection::setConfirmation(const FrameResult& other, double relative_tolerance,
                                          const std::string& why) {
  confirmation_ = Confirmation{other, relative_tolerance, why};
}

void HypothesisSelection::addAborted(const HypothesisSource& source, AbortReason why,
                                     const std::string& text, std::optional<SkeletonTree> tree) {
  tried_.push_back({source.name, "aborted", std::nullopt});
  if (abort_ && source.closing != default_closing_) return;
  FrameResult a = frame_;
  a.dropped_components = source.dropped_components;
  a.dropped_voxels = source.dropped_voxels;
  a.tree = std::move(tree);
  a.abort(why, text);
  abort_ = std::move(a);
}

void HypothesisSelection::addTrees(const std::vector<SkeletonTree>& trees,
                                   std::vector<SkeletonTree> with_bumps,
                                   const HypothesisSource& source,
                                   std::vector<SkeletonTree> without_stubs) {
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < trees.size(); ++i) {
    reg_.setInputTree(trees[i]);
    Aligned h;
    h.result = frame_;
    h.result.dropped_components = source.dropped_components;
    h.result.dropped_voxels = source.dropped_voxels;
    reg_.align(h.result);
    h.result.cycles_broken = trees[i].cycles_broken;
    h.source = source;
    if (i < with_bumps.size() && trees[i].bumps_pruned > with_bumps[i].bumps_pruned)
      h.with_bumps = std::move(with_bumps[i]);
    if (i < without_stubs.size() && without_stubs[i].bumps_pruned > trees[i].bumps_pruned)
      h.without_stubs = std::move(without_stubs[i]);
    h.entry = tried_.size();
    tried_.push_back({trees.size() > 1 ? source.name + ", cut " + std::to_string(i) : source.name,
                      h.result.status(), h.result.distance});
    aligned_.push_back(std::move(h));
  }
  t_match_ += msSince(t0);
}

bool HypothesisSelection::settled(int closing) const {
  return pick_ == Pick::Closing &&
         std::any_of(aligned_.begin(), aligned_.end(), [&](const Aligned& a) {
           return a.source.closing == closing && a.result.matched;
         });
}

// The winner: matched before partial before aborted; then (picking by
// closing, the default) the smaller closing; then the lower distance. Ties:
// the earlier hypothesis (the default cut).
std::size_t HypothesisSelection::best() const {
  auto better = [&](const Aligned& a, const Aligned& b) {
    const int ra = statusRank(a.result), rb = statusRank(b.result);
    if (ra != rb) return ra < rb;
    if (pick_ == Pick::Closing && a.source.closing != b.source.closing)
      return a.source.closing < b.source.closing;
    return a.result.distance.value_or(std::numeric_limits<double>::infinity()) <
           b.result.distance.value_or(std::numeric_limits<double>::infinity());
  };
  std::size_t b = 0;
  for (std::size_t i = 1; i < aligned_.size(); ++i)
    if (better(aligned_[i], aligned_[b])) b = i;
  return b;
}

// The winner again, now with its stubs and its confidence (one alignment
// per part: only for the one reported).
FrameResult HypothesisSelection::realign(const Aligned& win) {
  const auto t0 = Clock::now();
  reg_.setParameters(full_);
  // The same skeleton with its bumps kept: a short branch the rule removed
  // may have been a real limb's stub, so a label is kept only where both
  // trees put it.
  // Likewise the tree without its stubby end branches, when the model asks
  // (ModelTree::end_slenderness): a knob or ridge of the hull must not
  // carry a label that its removal moves. Both go before the winner's
  // alignment, whose distance the notes quote.
  auto alignOn = [&](const std::optional<SkeletonTree>& tree) -> std::optional<FrameResult> {
    if (!tree) return std::nullopt;
    reg_.setInputTree(*tree);
    FrameResult r = frame_;
    reg_.align(r);
    return r;
  };
  const std::optional<FrameResult> with_bumps = alignOn(win.with_bumps);
  std::optional<FrameResult> without_stubs = alignOn(win.without_stubs);
  if (without_stubs && !(without_stubs->matched || without_stubs->partial)) {
    // Not aligned at all without them: every label rests on them.
    without_stubs->partial = true;
    without_stubs->parts.clear();
  }
  reg_.setInputTree(*win.result.tree);
  FrameResult out = frame_;
  reg_.align(out);
  if (with_bumps)
    reg_.keepAgreedExtremities(out, *with_bumps, win.source.voxel_size,
                               "labelled elsewhere when the skeleton's " +
                                   std::to_string(win.result.tree->bumps_pruned -
                                                  win.with_bumps->bumps_pruned) +
                                   " bump(s) are kept, so not clear");
  if (without_stubs)
    reg_.keepAgreedExtremities(
        out, *without_stubs, win.source.voxel_size,
        "labelled elsewhere or not at all when the skeleton's " +
            std::to_string(win.without_stubs->bumps_pruned - win.result.tree->bumps_pruned) +
            " stubby end branch(es) are removed, so not clear (end_slenderness)");
  if (confirmation_)  // before the note below, which a demotion would overwrite
    keepConfirmed(out, confirmation_->other, confirmation_->relative_tolerance, confirmation_->why);
  out.cycles_broken = win.result.cycles_broken;
  out.dropped_components = win.source.dropped_components;
  out.dropped_voxels = win.source.dropped_voxels;
  // Several subjects (or a subject and clutter of its size): the largest is
  // labelled, and the result says so.
  if (win.source.dropped_components > 0 &&
      win.source.dropped_voxels * 10 >= win.source.hull_voxels)
    out.message += std::string(out.message.empty() ? "" : "; ") +
                   "the largest of several shapes is labelled, " +
                   std::to_string(win.source.dropped_components) + " other(s) (" +
                   std::to_string(win.source.dropped_voxels) + " voxels) were dropped";
  t_match_ += msSince(t0);
  out.hypothesis = static_cast<int>(win.entry);
  return out;
}

FrameResult HypothesisSelection::report() {
  FrameResult out;
  if (aligned_.empty()) {
    out = abort_ ? std::move(*abort_) : frame_;
  } else {
    const Aligned& win = aligned_[best()];
    winner_tag_ = win.source.tag;
    out = realign(win);
  }
  if (tried_.size() > 1) out.hypotheses = std::move(tried_);
  return out;
}

void HypothesisSelection::keepConfirmed(FrameResult& reported, const FrameResult& other,
                                        double relative_tolerance, const std::string& why) const {
  if (!winner_tag_ || !(reported.matched || reported.partial)) return;
  const ModelTree& model = reg_.getModel();
  const auto degree = model.degrees();
  std::vector<Eigen::Vector3d> ends;
  for (const LabelledPart& p : reported.parts) {
    const int m = model.partIndex(p.name);
    if (m >= 0 && degree[static_cast<std::size_t>(m)] == 1) ends.push_back(p.position);
  }
  double extent = 0;
  for (std::size_t i = 0; i < ends.size(); ++i)
    for (std::size_t j = i + 1; j < ends.size(); ++j) extent = std::max(extent, (ends[i] - ends[j]).norm());
  // The registration's last alignment is the winner's (report()).
  FrameResult seen;
  seen.partial = true;
  if (other.matched || other.partial) seen.parts = other.parts;
  reg_.keepAgreedExtremities(reported, seen, relative_tolerance * extent, why);
}

}  // namespace topopose::matching
