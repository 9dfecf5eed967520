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

struct FrameParameters {
  /** \brief Tunnel closing radii (voxels) tried as hypotheses, in this order.
   * Silhouette and depth hulls: 0, 1, 2 (the default); a cloud voxelised by
   * CloudVoxelizer closes its own gaps: {0}. */
  std::vector<int> closings{0, 1, 2};
  /** \brief The closing whose abort is reported when every hypothesis aborts
   * (-1: 1 when several closings are tried, else the only one). */
  int default_closing = -1;
  Pick pick = Pick::Closing;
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

class FramePipeline {
 public:
  void setModel(const ModelTree& model) { model_ = model; }
  const ModelTree& getModel() const { return model_; }
  void setParameters(const FrameParameters& p) { params_ = p; }
  const FrameParameters& getParameters() const { return params_; }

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
