/** \file identity_tracking.h
 * \brief Identities kept through a take, and each frame's labelling chosen
 * with its neighbours' help (docs/ALGORITHMS.md section 7).
 *
 * Shape cannot tell a subject's left hand from its right, so each frame's
 * labelling picks one of the two sides of every symmetric pair of the model
 * (hand_l/hand_r, foot_l/foot_r) arbitrarily, at the same alignment cost;
 * and the matching keeps, besides its own labelling, the best ones that put
 * a part elsewhere (FrameResult::labellings). This pass chooses, for every
 * labelled frame, one of its labellings and which pairs to swap, so that
 * the parts move least from frame to frame: a dynamic programme over the
 * frames (Viterbi) whose states are (labelling, swap pattern) and whose
 * cost is, in units of the body's size (the median extent of the segment's
 * frames): each part's distance from where the path predicts it (where it
 * was last seen plus a share of its last velocity) per frame number since,
 * plus alignment_weight times how much more a labelling costs than the
 * frame's own (normalised distance), plus the facing cue and the front.
 * Facing cue: the model's `facing` parts (a person's feet, toes forward)
 * point where the subject faces, which tells its left (up x forward); a pair
 * whose left part lies on that frame's right by d costs facing_weight x d.
 * When the subject's front is known, each pair is named so that its left
 * part (hand_l) is on the subject's left (up x front) in the first frame of
 * the segment where both are labelled (a cost that outweighs any other).
 * With neither, the first frame of a segment keeps its own labelling.
 * Frames without parts (aborted) are bridged when the gap is at most
 * `max_gap` frame numbers, and a longer gap starts a new segment. An
 * ambiguous frame (aborted so, with labellings) between two labelled frames
 * of one segment is lifted when one of its labellings lies clearly nearer
 * the path between them; a labelled frame whose extremity lies far from
 * where both neighbours put it is flagged (a jump), not changed. A segment
 * whose parts move a body size in less than ~7 frames (independent poses,
 * frames far apart in time; docs/ALGORITHMS.md section 7) is not a take:
 * each frame keeps its own labelling, named by its own facing cue and the
 * front alone, and none is lifted or flagged. Symmetric
 * groups of more than two parts are left as they are. Deterministic (ties:
 * the frame's own labelling, fewer swaps, then the lower pattern); linear in
 * the frames.
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/result.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace topopose::sequence {

/** \brief Options of trackIdentities (`topopose track`); distances in body
 * sizes (the median extent of a segment's frames). */
struct TrackOptions {
  int max_gap = 5;  ///< frame numbers between two labelled frames still bridged
  /** \brief Where the subject faces at the start of each segment (a rig's
   * `front`); nullopt: the sides are consistent but not absolute. */
  std::optional<Eigen::Vector3d> front;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< world up, for the left of `front`
  /** \brief Weight of the facing cue (0: off): in each frame, the model's
   * facing parts (a person's feet) point where the subject faces, which
   * tells its left; a labelling pays this weight times how far (body sizes,
   * across) a pair's left part lies on the right of it. */
  double facing_weight = 0.25;
  /** \brief Share of a part's last velocity (on the path being scored)
   * carried into where it should be in the next frame; the motion cost is
   * the distance from there. 0: from its last place. */
  double velocity = 0.5;
  /** \brief Cost of a labelling other than the frame's own, per unit of
   * normalised alignment distance above the frame's (against motion in body
   * sizes); 0: every frame keeps its own labelling (only swaps). */
  double alignment_weight = 4.0;
  /** \brief An ambiguous frame is lifted when its best labelling, placed on
   * the path between its neighbours, is nearer it by at least this (body
   * sizes, summed over the parts) than any other; 0: never lifted. */
  double lift_margin = 0.05;
  /** \brief An extremity farther than this (body sizes) from the straight
   * path between its place in the frames before and after is a jump. */
  double jump = 0.25;
};

/** \brief Of a symmetric pair, the part on the subject's left: the one
 * whose name ends in "l" when the other's ends in "r" (hand_l/hand_r,
 * foot_fl/foot_fr), else the first. */
const std::string& leftOf(const std::string& a, const std::string& b);

/** \brief What the pass did to one frame (also stored in its result). */
struct FrameTrack : TrackInfo {
  int frame = 0;  ///< the frame number
};

/** \brief What the pass made of the take. A frame's `track` and these
 * counts compare it with the matching's own output: a pass over results an
 * earlier pass made composes with it (run again, it changes nothing). */
struct TrackReport {
  std::vector<FrameTrack> frames;  ///< one per result, in frame order
  int changed = 0;                 ///< frames swapped, relabelled or lifted
  int relabelled = 0;              ///< frames that report another of their labellings
  int lifted = 0;                  ///< ambiguous frames labelled from their neighbours
  int jumps = 0;                   ///< labelled frames with a jump
  int segments = 0;                ///< runs of labelled frames bridged together
};

/** \brief Sequence stage: keeps left and right through a take.
 *
 * Chooses each frame's labelling and swaps the symmetric pairs of
 * `results` (sorted by frame first) so that identities hold through the
 * take (the dynamic programme of the file comment; docs/ALGORITHMS.md
 * section 7); sets every result's `track` (docs/FORMATS.md section 3) and
 * returns what the pass did. Options: TrackOptions (max_gap 5 frames,
 * velocity 0.5, alignment_weight 4, facing_weight 0.25, lift_margin 0.05
 * and jump 0.25 body sizes; front unset).
 *
 * \code
 * #include <topopose/io/model_io.h>
 * #include <topopose/io/result_io.h>
 * #include <topopose/sequence/identity_tracking.h>
 *
 * std::vector<topopose::FrameResult> take;
 * for (int f = 0; f < 6; ++f)
 *   take.push_back(topopose::io::readResult("out/frames/" + std::to_string(f) + ".json"));
 * topopose::sequence::TrackOptions opt;
 * opt.front = Eigen::Vector3d(0, -1, 0);  // where the subject faces at first
 * const topopose::sequence::TrackReport report = topopose::sequence::trackIdentities(
 *     take, topopose::io::readModel("human", {"data/models"}), opt);
 * \endcode
 */
TrackReport trackIdentities(std::vector<FrameResult>& results, const ModelTree& model,
                            const TrackOptions& options = {});

}  // namespace topopose::sequence
