/** \file hypothesis_selection.h
 * \brief Choosing among a frame's hypotheses: data trees of one frame (every
 * closing of its hull, every way of cutting its skeleton's loops), each
 * aligned with the model; the winner is aligned again with the checks that
 * rank no hypothesis (stubs, resting ends, confidences). The rules are in
 * docs/ALGORITHMS.md section 7. pipeline::FramePipeline feeds it the trees
 * of each closing; `topopose match` feeds it the one tree it is given, so
 * both label a tree alike. Needs no PCL.
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/result.h"
#include "topopose/common/tree.h"
#include "topopose/matching/tree_matching_registration.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace topopose::matching {

/** \brief How the winner among the hypotheses is chosen. */
enum class Pick {
  /** Matched before partial before aborted, then the smallest closing, then
   * the lowest distance (the default: a larger closing's smoother hull often
   * wins on distance with a wrong tree). */
  Closing,
  /** Matched before partial before aborted, then the lowest distance. */
  Distance,
};

/** \brief Where one hypothesis' trees come from. */
struct HypothesisSource {
  std::string name;  ///< e.g. "closing 1" (a tree of several gets ", cut i")
  int closing = 0;   ///< its hull's tunnel closing radius (voxels)
  std::size_t hull_voxels = 0;         ///< its post-processed hull's voxels (0: no hull)
  std::size_t dropped_components = 0;  ///< what post-processing dropped (other shapes)
  std::size_t dropped_voxels = 0;      ///< their voxels
  double voxel_size = 0.0;  ///< the lattice's spacing (world units)
  std::size_t tag = 0;      ///< the caller's own index (its stages), given back by winnerTag()
};

/** \brief The hypotheses of one frame and the choice among them.
 *
 * \code
 * #include <topopose/io/model_io.h>
 * #include <topopose/matching/hypothesis_selection.h>
 *
 * const topopose::ModelTree model = topopose::io::readModel("human", {"data/models"});
 * topopose::matching::HypothesisSelection pick(model, topopose::matching::MatchingParameters{},
 *                                              topopose::matching::Pick::Closing,
 *                                              topopose::FrameResult{});
 * pick.addTrees({cut0, cut1}, {}, {"skeleton"});  // two ways of cutting one skeleton's loop
 * const topopose::FrameResult r = pick.report();  // r.hypotheses lists both, r.hypothesis the winner
 * \endcode
 */
class HypothesisSelection {
 public:
  /** \brief `frame`: what every hypothesis' result starts from (model name,
   * threshold, grid). `params`: the alignment's; its stubs, resting ends and
   * confidences judge the winner only. `default_closing`: the closing whose
   * abort is reported when nothing could be aligned (-1: the first abort). */
  HypothesisSelection(const ModelTree& model, const MatchingParameters& params, Pick pick,
                      const FrameResult& frame, int default_closing = -1);

  /** \brief A hypothesis that ended before alignment (an empty hull, a
   * border contact, a cycle kept), with its tree when it has one. */
  void addAborted(const HypothesisSource& source, AbortReason why, const std::string& text,
                  std::optional<SkeletonTree> tree = std::nullopt);
  /** \brief Aligns each tree of one hypothesis. `with_bumps[i]`, when
   * given, is tree i before its bumps were pruned: the winner keeps a label
   * only where both put it. `without_stubs[i]`, when given, is tree i
   * without its stubby end branches (graph::TreeOptions::end_slenderness,
   * the model's check): likewise, when it lacks any branch tree i has. */
  void addTrees(const std::vector<SkeletonTree>& trees,
                std::vector<SkeletonTree> with_bumps, const HypothesisSource& source,
                std::vector<SkeletonTree> without_stubs = {});

  /** \brief Before report(): the winner keeps only the extremities that
   * `other` confirms (keepConfirmed(), with `relative_tolerance` and `why`). */
  void setConfirmation(const FrameResult& other, double relative_tolerance, const std::string& why);

  /** \brief True when, picking by closing, a tree of `closing` matched: the
   * larger closings need not be tried. */
  bool settled(int closing) const;
  /** \brief The result: the winner aligned again with every check, or the
   * abort to report when nothing was aligned; `hypotheses` lists them all
   * when there are several. Call once. */
  FrameResult report();
  /** \brief After report(), on its result `reported`: keeps only the
   * extremities that `other` (the same frame labelled another way: on a
   * hull of another grid) puts within `relative_tolerance` x the extent of
   * the reported extremities (their largest distance apart) of the same
   * place, a part of a symmetric group counting as any of its group; the
   * others are reported missing with `why`, and a matched frame becomes
   * partial. An `other` with no labels confirms none. Nothing changes for
   * an aborted `reported`. */
  void keepConfirmed(FrameResult& reported, const FrameResult& other, double relative_tolerance,
                     const std::string& why) const;
  /** \brief The tag of the reported hypothesis (after report(); none when
   * nothing was aligned). */
  std::optional<std::size_t> winnerTag() const { return winner_tag_; }
  /** \brief Milliseconds spent aligning, so far. */
  double matchingMs() const { return t_match_; }

 private:
  struct Aligned {
    FrameResult result;
    HypothesisSource source;
    std::size_t entry = 0;                   // into tried_
    std::optional<SkeletonTree> with_bumps;  // its tree before bumps were pruned, when any were
    std::optional<SkeletonTree> without_stubs;  // its tree without stubby ends, when it had any
  };
  std::size_t best() const;
  FrameResult realign(const Aligned& win);

  MatchingParameters full_;  // with the winner's checks
  Pick pick_;
  FrameResult frame_;
  int default_closing_;
  TreeMatchingRegistration reg_;
  std::vector<HypothesisInfo> tried_;
  std::vector<Aligned> aligned_;
  std::optional<FrameResult> abort_;  // reported when nothing could be aligned
  std::optional<std::size_t> winner_tag_;
  struct Confirmation {
    FrameResult other;
    double relative_tolerance;
    std::string why;
  };
  std::optional<Confirmation> confirmation_;
  double t_match_ = 0;
};

}  // namespace topopose::matching
