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

template <typename PointInT, typename PointOutT>
class SkeletonGraphEstimation : public pcl::Feature<PointInT, PointOutT> {
 public:
  using Ptr = std::shared_ptr<SkeletonGraphEstimation<PointInT, PointOutT>>;
  using ConstPtr = std::shared_ptr<const SkeletonGraphEstimation<PointInT, PointOutT>>;
  using PointCloudIn = typename pcl::Feature<PointInT, PointOutT>::PointCloudIn;
  using PointCloudInConstPtr = typename PointCloudIn::ConstPtr;
  using PointCloudOut = typename pcl::Feature<PointInT, PointOutT>::PointCloudOut;

  SkeletonGraphEstimation() { this->feature_name_ = "SkeletonGraphEstimation"; }

  /** \brief Lattice spacing of the skeleton (and hull) points; required. */
  void setVoxelSize(double s) { voxel_size_ = s; }
  double getVoxelSize() const { return voxel_size_; }
  /** \brief A point of the lattice (default: the hull's minimum corner when a
   * hull is set, else the skeleton's). */
  void setOrigin(const Eigen::Vector3d& o) { origin_ = o; }
  /** \brief The hull the skeleton was thinned from (same lattice): limb tips
   * and the thinnest point of each cycle. */
  void setHullCloud(const PointCloudInConstPtr& hull) { hull_ = hull; }
  /** \brief Anchor points (world; snapped to the lattice). */
  void setAnchors(const std::vector<Eigen::Vector3d>& anchors) { anchors_ = anchors; }
  void setCyclePolicy(CyclePolicy p) { options_.on_cycle = p; }
  CyclePolicy getCyclePolicy() const { return options_.on_cycle; }
  /** \brief Other tree options (hull and anchors are set above). */
  void setTreeOptions(const TreeOptions& o) { options_ = o; }

  /** \brief The tree of the last compute() (empty before). */
  const SkeletonTree& getTree() const { return tree_; }
  /** \brief The skeleton grid of the last compute(). */
  const VoxelGrid& getSkeletonGrid() const { return skeleton_; }

 protected:
  using pcl::Feature<PointInT, PointOutT>::input_;
  using pcl::Feature<PointInT, PointOutT>::indices_;

  /** \brief No neighbour search is needed: only the base checks. */
  bool initCompute() override;
  bool deinitCompute() override { return true; }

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
