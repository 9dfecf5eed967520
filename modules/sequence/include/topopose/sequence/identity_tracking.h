/** \file identity_tracking.h
 * \brief Left and right kept through a take. Shape cannot tell a subject's
 * left hand from its right, so each frame's labelling picks one of the two
 * sides of every symmetric pair of the model (hand_l/hand_r, foot_l/foot_r)
 * arbitrarily, at the same alignment cost. This pass chooses, for every
 * labelled frame, which pairs to swap so that the parts move least from
 * frame to frame: a dynamic programme over the frames (Viterbi), whose
 * states are the 2^g swap patterns of the model's g pairs and whose cost is
 * the sum over consecutive labelled frames of each part's distance from
 * where the path predicts it: where it was last seen plus a share of its
 * last velocity.
 * Each frame adds the cost of its facing cue: the model's `facing` parts (a
 * person's feet, toes forward) point where the subject faces, which tells
 * its left (up x forward); a pair whose left part lies on that frame's
 * right by d costs facing_weight x d. When the subject's front is known,
 * each pair is named so that its left part (hand_l) is on the subject's
 * left (up x front) in the first frame of the segment where both are
 * labelled (a cost that outweighs any other). With neither, the first
 * frame of a segment keeps its own labelling. Frames without parts
 * (aborted) are bridged when the gap is at most `max_gap` frame numbers, and
 * a longer gap starts a new segment. Symmetric groups of more than two parts
 * are left as they are. Deterministic (ties: fewer swaps, then the lower
 * pattern); linear in the frames.
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/result.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace topopose::sequence {

struct TrackOptions {
  int max_gap = 5;  ///< frame numbers between two labelled frames still bridged
  /** \brief Where the subject faces at the start of each segment (a rig's
   * `front`); nullopt: the sides are consistent but not absolute. */
  std::optional<Eigen::Vector3d> front;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< world up, for the left of `front`
  /** \brief Weight of the facing cue (0: off): in each frame, the model's
   * facing parts (a person's feet) point where the subject faces, which
   * tells its left; a labelling pays this weight times how far (world
   * units, across) a pair's left part lies on the right of it. */
  double facing_weight = 0.25;
  /** \brief Share of a part's last velocity (on the path being scored)
   * carried into where it should be in the next frame; the motion cost is
   * the distance from there. 0: from its last place. */
  double velocity = 0.5;
};

/** \brief Of a symmetric pair, the part on the subject's left: the one
 * whose name ends in "l" when the other's ends in "r" (hand_l/hand_r,
 * foot_fl/foot_fr), else the first. */
const std::string& leftOf(const std::string& a, const std::string& b);

/** \brief What the pass did to one frame. */
struct FrameTrack {
  int frame = 0;
  bool changed = false;              ///< some pair was swapped
  std::vector<std::string> swapped;  ///< "hand_l/hand_r" for each swapped pair
  /** \brief "motion", "segment start", "front" (a segment start named by
   * the subject's front), "no parts". */
  std::string why;
};

struct TrackReport {
  std::vector<FrameTrack> frames;  ///< one per result, in frame order
  int changed = 0;                 ///< frames whose labelling was swapped
  int segments = 0;                ///< runs of labelled frames bridged together
};

/** \brief Swaps the symmetric pairs of `results` (sorted by frame first) so
 * that identities hold through the take; returns what changed. */
TrackReport trackIdentities(std::vector<FrameResult>& results, const ModelTree& model,
                            const TrackOptions& options = {});

}  // namespace topopose::sequence
