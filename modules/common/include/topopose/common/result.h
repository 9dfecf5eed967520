/** \file result.h
 * \brief The result of one frame (FORMATS.md section 3): status and reason,
 * the labelled parts, the data tree, the grid and the timings. Produced by
 * the matching stage and the pipeline, written and read by io.
 */
#pragma once

#include "topopose/common/tree.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace topopose {

/** \brief Why a frame was not matched (FORMATS.md section 3). */
enum class AbortReason {
  None,
  InputError,
  EmptyHull,
  HullTouchesBorder,
  SkeletonHasCycle,
  TreeTooLarge,
  DistanceAboveThreshold,
  ConstraintsUnsatisfiable,
  Ambiguous  ///< two different labellings cost nearly the same (confidence below the minimum)
};

/** \brief "input_error", "empty_hull", ... ("" for None). */
const char* toString(AbortReason reason);
/** \brief Inverse of toString(AbortReason); nothing for an unknown name. */
std::optional<AbortReason> abortReasonFromString(const std::string& name);

/** \brief A labelled model part. */
struct LabelledPart {
  std::string name;  ///< model part name ("head", "hand_l", ...)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();           ///< limb tip or junction
  Eigen::Vector3d skeleton_position = Eigen::Vector3d::Zero();  ///< the matched tree vertex
  int vertex = -1;                                              ///< id of the matched tree vertex
  /** \brief 0..1: how much better the labelling is than the best one that
   * puts this part elsewhere (FORMATS.md section 3); unset when not computed. */
  std::optional<double> confidence;
};

/** \brief One labelling of a frame's data tree and its alignment cost. */
struct Labelling {
  double distance = 0.0;            ///< normalised alignment distance
  std::vector<LabelledPart> parts;  ///< as FrameResult::parts (no confidences)
};

/** \brief One alternative the pipeline aligned for a frame (a hull closing
 * and a way of cutting the skeleton's loops) and how it fared. */
struct HypothesisInfo {
  std::string name;      ///< e.g. "closing 1, cut 0"
  std::string status;    ///< "matched", "partial" or "aborted"
  std::optional<double> distance;  ///< its alignment distance, when it was aligned
};

/** \brief What the sequence pass made of a frame, against the matching's
 * own output (FORMATS.md section 3, `track`). */
struct TrackInfo {
  /** \brief The labelling reported: an index into FrameResult::labellings
   * (0: the frame's own alignment; also 0 when there are none). */
  int labelling = 0;
  bool changed = false;  ///< the pass swapped pairs, chose another labelling or lifted the frame
  bool lifted = false;   ///< an ambiguous frame the pass labelled from its neighbours
  std::vector<std::string> swapped;  ///< "hand_l/hand_r" for each swapped pair
  std::vector<std::string> jumps;    ///< extremities far from where both neighbours put them
  /** \brief "motion", "segment start", "front", "facing", "independent"
   * (a frame of a segment that is not a take, without a cue or a front),
   * "lifted", "ambiguous" (not lifted), "no parts". */
  std::string why;

  /** \brief Field by field equality. */
  bool operator==(const TrackInfo& o) const {
    return labelling == o.labelling && changed == o.changed && lifted == o.lifted &&
           swapped == o.swapped && jumps == o.jumps && why == o.why;
  }
  /** \brief Not operator==. */
  bool operator!=(const TrackInfo& o) const { return !(*this == o); }
};

/** \brief The grid a frame was computed on. */
struct GridInfo {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< voxels along x, y, z
  double voxel_size = 0.0;  ///< voxel edge (world units, metres)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< centre of voxel (0,0,0)
  /** \brief `--grid auto`: the grid the frame was first made at, whose end
   * limbs decided this grid (0: a grid given, not fitted). */
  int first_grid = 0;
  /** \brief `--grid auto`: the end limbs' radius on the first grid, in its
   * voxels (0: no end limb to measure, the first grid kept). */
  double limb_radius = 0.0;
};

/** \brief The settings a result was made with (FORMATS.md section 3,
 * `settings`): each a name and its value as JSON text ("100", "\"human\"",
 * "[0,0,1]"), in the order they are written. Two results were made alike
 * when their settings are equal. */
using ResultSettings = std::vector<std::pair<std::string, std::string>>;

/** \brief The result of one frame (FORMATS.md section 3): status, labelled
 * parts, data tree, grid, timings and what made it. Written by
 * io::resultToJson. */
struct FrameResult {
  int frame = 0;  ///< frame number in the capture
  /** \brief Status "matched" (every extremity of the model labelled, each on
   * an ending of the data tree), "partial" (partial: some labelled, the
   * others in `missing`; reason None) or "aborted" (neither). */
  bool matched = false;
  bool partial = false;  ///< status "partial" (see matched)
  /** \brief Partial: the model extremities not found. Ambiguous: those its
   * own labelling could not place (stubs, resting ends), when any. */
  std::vector<std::string> missing;
  AbortReason reason = AbortReason::None;  ///< why the frame was aborted (None otherwise)
  std::string message;   ///< the reason, for a person
  std::optional<double> distance;  ///< normalised alignment distance (unset when not aligned)
  double threshold = 0.0;  ///< T_d: frames above this distance are aborted
  std::string model;  ///< name of the model tree
  std::optional<GridInfo> grid;  ///< the grid of the hull (unset when there was none)
  std::map<std::string, double> timings_ms;  ///< hull, thinning, graph, matching, total
  std::vector<LabelledPart> parts;  ///< labelled parts (empty when aborted)
  std::optional<SkeletonTree> tree;  ///< the data tree that was aligned
  int cycles_broken = 0;  ///< skeleton cycles cut to get a tree
  /** \brief Short branches of the skeleton removed as bumps of the hull
   * (docs/ALGORITHMS.md section 3). */
  int bumps_pruned = 0;
  /** \brief 0..1, the smallest part confidence (unset when not computed). */
  std::optional<double> confidence;
  /** \brief The distinct labellings the matching weighed, best first (at
   * most 8): the alignment's own (before stubs, resting ends or ambiguous
   * parts are dropped), then for each labelled extremity the best alignment
   * that puts it elsewhere, against which its confidence is measured. Each
   * stands for its left/right variants too: swapping the parts of a
   * symmetric group costs nothing. Empty when confidences were not computed. */
  std::vector<Labelling> labellings;
  std::vector<HypothesisInfo> hypotheses;  ///< what the pipeline tried (empty: one tree)
  std::optional<TrackInfo> track;          ///< set by the sequence pass
  int hypothesis = -1;                     ///< index of the one reported
  ResultSettings settings;                 ///< what made it (empty: not recorded)
  /** \brief Shapes of the hull other than the largest (other subjects,
   * clutter), dropped before thinning: how many and their voxels. */
  std::size_t dropped_components = 0;
  std::size_t dropped_voxels = 0;  ///< voxels of those shapes

  /** \brief "matched", "partial" or "aborted". */
  const char* status() const { return matched ? "matched" : partial ? "partial" : "aborted"; }

  /** \brief Marks the frame aborted with a reason and a message; clears
   * parts (and `missing`, but for an ambiguous frame). */
  void abort(AbortReason r, const std::string& why) {
    matched = false;
    partial = false;
    if (r != AbortReason::Ambiguous) missing.clear();
    reason = r;
    message = why;
    parts.clear();
  }
};

}  // namespace topopose
