/** \file frame_pipeline.h
 * \brief The whole method on one frame: its hull (from a hull source given
 * the frame's silhouettes, depth images or cloud, or given), post-processing
 * with each tunnel closing of the hypotheses (closing, largest component,
 * cavities, anchors) -> ACK3a thinning -> data trees (every way of cutting
 * the loops) -> alignment of each with the model -> the winner, aligned
 * again with its stubs, resting ends and confidences
 * (matching::HypothesisSelection). What `topopose run` does with each frame,
 * as a library call (docs/ALGORITHMS.md section 7 has the rules and the
 * measurements that chose them).
 *
 * \code
 *   topopose::pipeline::FramePipeline labeller;
 *   labeller.setModel(topopose::io::readModel("human", dirs));
 *   voxelizer.setInputCloud(cloud);   // or a VisualHullSource, DepthHullSource
 *   const topopose::FrameResult r = labeller.process(voxelizer);
 *   if (r.matched) for (const auto& p : r.parts) use(p.name, p.position);
 * \endcode
 *
 * process() is const and may be called from several threads at once.
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/result.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/matching/hypothesis_selection.h"
#include "topopose/matching/tree_matching_registration.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace topopose::hull {
class VisualHullSource;
class DepthHullSource;
class CloudVoxelizer;
}  // namespace topopose::hull

namespace topopose::pipeline {

/** \brief How the winner among the hypotheses is chosen (Closing, the
 * default, or Distance: matching/hypothesis_selection.h). */
using Pick = matching::Pick;

/** \brief Parameters of FramePipeline (the options of `topopose run` that act
 * on one frame). */
struct FrameParameters {
  /** \brief Tunnel closing radii (voxels) tried as hypotheses, in this order.
   * Silhouette and depth hulls: 0, 1, 2 (the default); a cloud voxelised by
   * CloudVoxelizer closes its own gaps: {0}. */
  std::vector<int> closings{0, 1, 2};
  /** \brief The closings tried for a hull made by a CloudVoxelizer given to
   * process(): {0} (the default; the voxelizer closes its own gaps). */
  std::vector<int> cloud_closings{0};
  /** \brief The closing whose abort is reported when every hypothesis aborts
   * (-1: 1 when several closings are tried, else the only one). */
  int default_closing = -1;
  Pick pick = Pick::Closing;  ///< how the winner is chosen (default Closing)
  int persistence = 0;          ///< ACK3p persistence of the thinning (0: ACK3a)
  bool abort_on_cycle = false;  ///< a cyclic skeleton aborts (the paper) instead of being cut
  /** \brief Skeleton branches shorter than this many radii of the body at
   * their junction are bumps, removed (graph::TreeOptions::bump_factor; 0,
   * the default: kept). Where the tree with its bumps labels an extremity
   * elsewhere, it is reported missing. */
  double bump_factor = 0.0;
  /** \brief The stub check (graph::TreeOptions::end_slenderness): the
   * winner keeps an extremity only where its tree without the end branches
   * shorter than this many times their mean radius puts it too. Below 0
   * (the default): the model's (ModelTree::end_slenderness; the built-in
   * hand's 5); 0: off. */
  double end_slenderness = -1.0;
  /** \brief With a hull source: the frame is labelled again on a hull of
   * this grid (voxels along the volume's longest side), and an extremity is
   * reported only where both grids put it (within check_tolerance), so that
   * a label that depends on the resolution is reported missing (0, the
   * default: off; docs/ALGORITHMS.md section 7 has what 64 does on the
   * bench). Not used by process(VoxelGrid), which has no source. */
  int check_grid = 0;
  /** \brief How far apart the two grids may put an extremity: this share of
   * the extent of the labelled extremities (default 0.15). */
  double check_tolerance = 0.15;
  /** \brief With a hull source (`--grid auto`): after labelling the frame
   * at the source's grid, when its tree's end limbs are thinner than
   * kThinLimbs or thicker than kThickLimbs voxels in radius, the frame is
   * made and labelled again at the grid that puts them at
   * kLimbRadiusVoxels (pipeline/grid_fit.h); the first labelling's time
   * counts in timings "first", and the result's grid records the first
   * grid and the radius (default false). */
  bool fit_grid = false;
  /** \brief The alignment's parameters (threshold, up, confidences, stubs,
   * ...). Stubs, resting ends and confidences judge the winner only. */
  matching::MatchingParameters matching;
};

/** \brief What one frame's stages produced (kept only when asked for). */
struct FrameStages {
  VoxelGrid hull;      ///< the winner's post-processed hull
  VoxelGrid skeleton;  ///< its skeleton
};

/** \brief Frame pipeline: one frame to labelled parts.
 *
 * Makes the frame's hull when given a hull source (VisualHullSource,
 * DepthHullSource, CloudVoxelizer holding the frame), then runs the stages
 * after the hull: for each tunnel closing of
 * FrameParameters::closings, post-processing (closing, largest component,
 * cavities, anchors for an incomplete model), ACK3a thinning, the data
 * trees of every way of cutting the skeleton's loops and their alignment
 * with the model; then picks the winner and aligns it again with its stubs,
 * resting ends and confidences (docs/ALGORITHMS.md section 7; the result:
 * docs/FORMATS.md section 3). process() is const and may run on several
 * threads at once.
 *
 * Parameters (FrameParameters; voxel units unless said):
 * - closings: tunnel closing radii tried, in voxels (default {0, 1, 2}).
 * - cloud_closings: those tried on a CloudVoxelizer's hull (default {0}).
 * - pick: Pick::Closing (default) or Pick::Distance.
 * - persistence: ACK3p persistence in iterations (default 0: ACK3a).
 * - abort_on_cycle: abort instead of cutting a cycle (default false).
 * - bump_factor: prune branches shorter than this many body radii (default 0: off).
 * - end_slenderness: the stub check's slenderness (default -1: the model's).
 * - check_grid: label again at this grid and keep only the extremities both
 *   put within check_tolerance (default 0.15) x their extent (default 0: off).
 * - fit_grid: make the frame again at a grid fitted to its subject's end
 *   limbs when they are too thin or too thick in voxels (default false).
 * - matching: the MatchingParameters (threshold default 2.0, up default +z, ...).
 *
 * \code
 * #include <topopose/io/model_io.h>
 * #include <topopose/pipeline/frame_pipeline.h>
 *
 * topopose::pipeline::FramePipeline labeller;
 * labeller.setModel(topopose::io::readModel("human", {"data/models"}));
 * topopose::pipeline::FrameParameters params;
 * params.matching.up = Eigen::Vector3d::UnitZ();
 * labeller.setParameters(params);
 * topopose::hull::VisualHullSource views;  // or a DepthHullSource, CloudVoxelizer, VoxelGrid
 * views.setRig(rig);
 * views.setFrameImages(topopose::io::readFrameImages(rig, frame));
 * topopose::pipeline::FrameStages stages;  // optional: the winner's hull and skeleton
 * const topopose::FrameResult r = labeller.process(views, &stages);
 * if (r.matched)
 *   for (const topopose::LabelledPart& p : r.parts) std::cout << p.name << '\n';
 * \endcode
 */
class FramePipeline {
 public:
  void setModel(const ModelTree& model) { model_ = model; }  ///< the model tree (required)
  const ModelTree& getModel() const { return model_; }  ///< see setModel()
  /** \brief The parameters (default FrameParameters{}); InputError, the
   * parameters unchanged, for a check_grid out of the grid's range or a
   * check_tolerance not above 0. */
  void setParameters(const FrameParameters& p);
  const FrameParameters& getParameters() const { return params_; }  ///< the parameters in use

  /** \brief Labels the frame whose raw hull (before post-processing) is
   * `hull`: a FrameResult with status, reason, parts, confidences,
   * hypotheses, the grid and timings (ms: hull for the post-processing,
   * thinning, graph, matching). `stages`, when given, receives the
   * reported hypothesis' hull and skeleton. Never throws for a bad frame:
   * an empty hull, a border contact of a complete model, a skeleton with a
   * cycle are aborted frames. */
  FrameResult process(VoxelGrid hull, FrameStages* stages = nullptr) const;
  /** \brief Labels the frame of silhouettes (or raw footage) that `source`
   * holds (its rig, grid and frame images set): its visual hull, then
   * process(VoxelGrid). The hull's time counts in timings "hull"; an
   * InputError of the source (a camera that sees none of the volume) is an
   * aborted frame, `input_error`. The source is not thread-safe: one per
   * thread. With check_grid, the source computes a second hull at that grid
   * (its own grid is restored; a VisualHullSource then builds its
   * projection tables twice per frame), timed as "check". */
  FrameResult process(hull::VisualHullSource& source, FrameStages* stages = nullptr) const;
  /** \brief The same for the depth images `source` holds (its depth rig,
   * grid, thickness and images set; an auto volume that finds no
   * foreground is an aborted frame). */
  FrameResult process(hull::DepthHullSource& source, FrameStages* stages = nullptr) const;
  /** \brief The same for the cloud `voxelizer` holds (its input cloud and
   * options set), with FrameParameters::cloud_closings; with drop planes,
   * the result's message says what was dropped and kept
   * (CloudVoxelizer::sceneSummary()). */
  FrameResult process(hull::CloudVoxelizer& voxelizer, FrameStages* stages = nullptr) const;

  /** \brief Stages 3 and 4 on a skeleton thinned from `hull` (a
   * post-processed hull on the skeleton's lattice), as for one closing in
   * process(): the data trees of every way of cutting its loops, each
   * aligned, the winner aligned again with its checks. `anchors`: skeleton
   * voxels where a limb leaves the volume (an incomplete model's border
   * anchors). What `topopose tree --model` writes the tree of. */
  FrameResult processSkeleton(const VoxelGrid& hull, const VoxelGrid& skeleton,
                              const std::vector<Eigen::Vector3i>& anchors = {}) const;
  /** \brief Stage 4 on one data tree, with the checks the winner of
   * process() gets (stubs, resting ends, confidences): what `topopose
   * match` does. */
  FrameResult processTree(const SkeletonTree& tree) const;

 private:
  // The hull `compute` makes (at its source's own grid, or at the grid
  // given), then process() with `closings`, checked at check_grid.
  FrameResult processHull(const std::function<void(VoxelGrid&, int)>& compute,
                          const std::vector<int>& closings, FrameStages* stages) const;
  // `check`: the frame labelled at check_grid, when checked.
  FrameResult processRaw(VoxelGrid raw, const std::vector<int>& closings, FrameStages* stages,
                         const FrameResult* check = nullptr) const;
  FrameResult emptyResult() const;  // model, threshold

  ModelTree model_;
  FrameParameters params_;
};

}  // namespace topopose::pipeline
