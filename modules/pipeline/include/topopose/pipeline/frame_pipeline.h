/** \file frame_pipeline.h
 * \brief The whole method on one frame's hull: post-processing with each
 * tunnel closing of the hypotheses (closing, largest component, cavities,
 * anchors) -> ACK3a thinning -> data trees (every way of cutting the loops)
 * -> alignment of each with the model -> the winner, aligned again with its
 * stubs, resting ends and confidences. What `topopose run` does after it
 * has the hull, as a library call (docs/ALGORITHMS.md section 7 has the
 * rules and the measurements that chose them).
 *
 * \code
 *   topopose::pipeline::FramePipeline labeller;
 *   labeller.setModel(topopose::io::readModel("human", dirs));
 *   topopose::VoxelGrid hull;           // from a hull source: visual hull,
 *   voxelizer.compute(hull);            // depth hull or CloudVoxelizer
 *   const topopose::FrameResult r = labeller.process(hull);
 *   if (r.matched) for (const auto& p : r.parts) use(p.name, p.position);
 * \endcode
 *
 * process() is const and may be called from several threads at once.
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/result.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/matching/tree_matching_registration.h"

#include <vector>

namespace topopose::pipeline {

/** \brief How the winner among the hypotheses is chosen. */
enum class Pick {
  /** Matched before partial before aborted, then the smallest closing, then
   * the lowest distance (the default: a larger closing's smoother hull often
   * wins on distance with a wrong tree). */
  Closing,
  /** Matched before partial before aborted, then the lowest distance. */
  Distance,
};

/** \brief Parameters of FramePipeline (the options of `topopose run` that act
 * on one frame). */
struct FrameParameters {
  /** \brief Tunnel closing radii (voxels) tried as hypotheses, in this order.
   * Silhouette and depth hulls: 0, 1, 2 (the default); a cloud voxelised by
   * CloudVoxelizer closes its own gaps: {0}. */
  std::vector<int> closings{0, 1, 2};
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
  /** \brief The alignment's parameters (threshold, up, confidences, stubs,
   * ...). Stubs, resting ends and confidences judge the winner only. */
  matching::MatchingParameters matching;
};

/** \brief What one frame's stages produced (kept only when asked for). */
struct FrameStages {
  VoxelGrid hull;      ///< the winner's post-processed hull
  VoxelGrid skeleton;  ///< its skeleton
};

/** \brief Frame pipeline: one frame's raw hull to labelled parts.
 *
 * Runs the stages after the hull on one frame: for each tunnel closing of
 * FrameParameters::closings, post-processing (closing, largest component,
 * cavities, anchors for an incomplete model), ACK3a thinning, the data
 * trees of every way of cutting the skeleton's loops and their alignment
 * with the model; then picks the winner and aligns it again with its stubs,
 * resting ends and confidences (docs/ALGORITHMS.md section 7; the result:
 * docs/FORMATS.md section 3). process() is const and may run on several
 * threads at once.
 *
 * Parameters (FrameParameters; voxel units unless said):
 * - closings: tunnel closing radii tried, in voxels (default {0, 1, 2};
 *   {0} for a CloudVoxelizer hull).
 * - pick: Pick::Closing (default) or Pick::Distance.
 * - persistence: ACK3p persistence in iterations (default 0: ACK3a).
 * - abort_on_cycle: abort instead of cutting a cycle (default false).
 * - bump_factor: prune branches shorter than this many body radii (default 0: off).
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
 * // hull: a topopose::VoxelGrid from VisualHullSource, DepthHullSource or CloudVoxelizer
 * topopose::pipeline::FrameStages stages;  // optional: the winner's hull and skeleton
 * const topopose::FrameResult r = labeller.process(hull, &stages);
 * if (r.matched)
 *   for (const topopose::LabelledPart& p : r.parts) std::cout << p.name << '\n';
 * \endcode
 */
class FramePipeline {
 public:
  void setModel(const ModelTree& model) { model_ = model; }  ///< the model tree (required)
  const ModelTree& getModel() const { return model_; }  ///< see setModel()
  void setParameters(const FrameParameters& p) { params_ = p; }  ///< the parameters (default FrameParameters{})
  const FrameParameters& getParameters() const { return params_; }  ///< the parameters in use

  /** \brief Labels the frame whose raw hull (before post-processing) is
   * `hull`: a FrameResult with status, reason, parts, confidences,
   * hypotheses, the grid and timings (ms: hull for the post-processing,
   * thinning, graph, matching). `stages`, when given, receives the
   * reported hypothesis' hull and skeleton. Never throws for a bad frame:
   * an empty hull, a border contact of a complete model, a skeleton with a
   * cycle are aborted frames. */
  FrameResult process(VoxelGrid hull, FrameStages* stages = nullptr) const;

 private:
  ModelTree model_;
  FrameParameters params_;
};

}  // namespace topopose::pipeline
