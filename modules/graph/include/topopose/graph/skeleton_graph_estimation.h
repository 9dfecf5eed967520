/** \file skeleton_graph_estimation.h
 * \brief SkeletonGraphEstimation: the pcl::Feature-style face of the graph
 * stage. Input: the voxel centres of a skeleton on a lattice (voxel size,
 * optional origin); output: one point per input point (per index) labelled
 * with its VoxelKind (1 isolated, 2 ending, 3 linking, 4 intersection); and
 * the data tree of the skeleton (getTree), built by buildTree
 * (skeleton_graph.h, where the rules are).
 *
 * \code
 * topopose::graph::SkeletonGraphEstimation<pcl::PointXYZ, pcl::PointXYZL> est;
 * est.setInputCloud(skeleton_cloud);
 * est.setVoxelSize(0.024);
 * est.setHullCloud(hull_cloud);            // optional: limb tips, thinnest cuts
 * pcl::PointCloud<pcl::PointXYZL> kinds;
 * est.compute(kinds);
 * const topopose::SkeletonTree& tree = est.getTree();
 * \endcode
 */
#pragma once

#include "topopose/common/tree.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/graph/skeleton_graph.h"

#include <pcl/features/feature.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <optional>
#include <vector>

namespace topopose::graph {

/** \brief Tree stage: a pcl::Feature that classifies skeleton points and builds the data tree.
 *
 * Snaps the skeleton's voxel centres to their lattice, gives each input
 * point its VoxelKind by its 26-neighbour count (stored in the output
 * point's `label`), and builds the data tree of the skeleton: endings and
 * junction clusters become vertices, the runs of linking voxels between
 * them weighted edges (world length), cycles cut where the hull is thinnest
 * (docs/ALGORITHMS.md section 3; the "tree" object: docs/FORMATS.md
 * section 3). buildTree() in skeleton_graph.h is the grid API.
 *
 * Parameters (world units: the cloud's, metres for the shipped models):
 * - setVoxelSize(): lattice step of the skeleton (and hull) points; required.
 * - setOrigin(): a voxel centre of the lattice (default: the hull's minimum
 *   corner when a hull is set, else the skeleton's).
 * - setHullCloud(): the hull on the same lattice (default none): limb tips
 *   on the hull surface, edge radii and the thinnest point of each cycle.
 * - setAnchors(): world points kept as anchor vertices (default none).
 * - setCyclePolicy(): CyclePolicy::Break (default) or CyclePolicy::Abort.
 * - setTreeOptions(): the other TreeOptions (bump_factor default 0: off, ...).
 *
 * Errors, as PCL's features report them: compute() never throws for bad
 * input; no voxel size, or points spanning more voxels than a grid may hold,
 * are reported with PCL_ERROR, and the output is empty (or every point
 * VoxelKind::Empty) with an empty getTree().
 *
 * \code
 * #include <topopose/graph/skeleton_graph_estimation.h>
 *
 * // skeleton, hull: pcl::PointCloud<pcl::PointXYZ>::Ptr of voxel centres
 * topopose::graph::SkeletonGraphEstimation<pcl::PointXYZ, pcl::PointXYZL> est;
 * est.setInputCloud(skeleton);
 * est.setVoxelSize(0.024);
 * est.setHullCloud(hull);  // optional
 * pcl::PointCloud<pcl::PointXYZL> kinds;  // label = VoxelKind, one per input point
 * est.compute(kinds);
 * const topopose::SkeletonTree& tree = est.getTree();
 * \endcode
 *
 * \tparam PointInT skeleton (and hull) point type, with x, y, z
 * \tparam PointOutT output point type with a `label` field (pcl::PointXYZL, pcl::Label)
 */
template <typename PointInT, typename PointOutT>
class SkeletonGraphEstimation : public pcl::Feature<PointInT, PointOutT> {
 public:
  using Ptr = std::shared_ptr<SkeletonGraphEstimation<PointInT, PointOutT>>;  ///< shared pointer, as PCL classes have
  using ConstPtr = std::shared_ptr<const SkeletonGraphEstimation<PointInT, PointOutT>>;  ///< shared pointer to const
  using PointCloudIn = typename pcl::Feature<PointInT, PointOutT>::PointCloudIn;  ///< skeleton cloud type
  using PointCloudInConstPtr = typename PointCloudIn::ConstPtr;  ///< pointer to a skeleton or hull cloud
  using PointCloudOut = typename pcl::Feature<PointInT, PointOutT>::PointCloudOut;  ///< output cloud type

  SkeletonGraphEstimation() { this->feature_name_ = "SkeletonGraphEstimation"; }

  /** \brief Lattice spacing of the skeleton (and hull) points; required. */
  void setVoxelSize(double s) { voxel_size_ = s; }
  double getVoxelSize() const { return voxel_size_; }  ///< see setVoxelSize()
  /** \brief A point of the lattice (default: the hull's minimum corner when a
   * hull is set, else the skeleton's). */
  void setOrigin(const Eigen::Vector3d& o) { origin_ = o; }
  const std::optional<Eigen::Vector3d>& getOrigin() const { return origin_; }  ///< see setOrigin() (none: from the cloud)
  /** \brief The hull the skeleton was thinned from (same lattice): limb tips
   * and the thinnest point of each cycle. */
  void setHullCloud(const PointCloudInConstPtr& hull) { hull_ = hull; }
  const PointCloudInConstPtr& getHullCloud() const { return hull_; }  ///< see setHullCloud()
  /** \brief Anchor points (world; snapped to the lattice). */
  void setAnchors(const std::vector<Eigen::Vector3d>& anchors) { anchors_ = anchors; }
  const std::vector<Eigen::Vector3d>& getAnchors() const { return anchors_; }  ///< see setAnchors()
  /** \brief Cut the skeleton's cycles (Break, default) or keep them (Abort:
   * has_cycle set). */
  void setCyclePolicy(CyclePolicy p) { options_.on_cycle = p; }
  CyclePolicy getCyclePolicy() const { return options_.on_cycle; }  ///< see setCyclePolicy()
  /** \brief Other tree options (hull and anchors are set above). */
  void setTreeOptions(const TreeOptions& o) { options_ = o; }
  const TreeOptions& getTreeOptions() const { return options_; }  ///< see setTreeOptions()

  /** \brief The tree of the last compute() (empty before). */
  const SkeletonTree& getTree() const { return tree_; }
  /** \brief The skeleton grid of the last compute(). */
  const VoxelGrid& getSkeletonGrid() const { return skeleton_; }

 protected:
  using pcl::Feature<PointInT, PointOutT>::input_;
  using pcl::Feature<PointInT, PointOutT>::indices_;

  /** \brief No neighbour search is needed: only the base checks. */
  bool initCompute() override;
  bool deinitCompute() override { return true; }  ///< nothing to release

 private:
  void computeFeature(PointCloudOut& output) override;

  double voxel_size_ = 0.0;
  std::optional<Eigen::Vector3d> origin_;
  PointCloudInConstPtr hull_;
  std::vector<Eigen::Vector3d> anchors_;
  TreeOptions options_;
  VoxelGrid skeleton_;
  VoxelGrid hull_grid_;
  SkeletonTree tree_;
};

}  // namespace topopose::graph
