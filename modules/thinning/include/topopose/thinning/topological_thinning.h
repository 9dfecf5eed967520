/** \file topological_thinning.h
 * \brief TopologicalThinning<PointT>: a pcl::Filter that thins a cloud of
 * voxel centres (a hull on a lattice: voxel size + origin) to its
 * curvilinear skeleton by ACK3a (thinning.h) and outputs the skeleton's
 * voxel centres. Instantiated for pcl::PointXYZ and pcl::PointXYZL; other
 * point types: include impl/topological_thinning.hpp.
 *
 * \code
 * topopose::thinning::TopologicalThinning<pcl::PointXYZ> thin;
 * thin.setInputCloud(hull);      // voxel centres
 * thin.setVoxelSize(0.02);
 * thin.setSelectionRule(topopose::thinning::SelectionRule::MaxDistance);
 * pcl::PointCloud<pcl::PointXYZ> skeleton;
 * thin.filter(skeleton);
 * \endcode
 */
#pragma once

#include "topopose/thinning/thinning.h"

#include <pcl/filters/filter.h>
#include <pcl/point_types.h>

#include <memory>
#include <optional>
#include <vector>

namespace topopose::thinning {

template <typename PointT>
class TopologicalThinning : public pcl::Filter<PointT> {
  using pcl::Filter<PointT>::filter_name_;
  using pcl::Filter<PointT>::input_;
  using pcl::Filter<PointT>::indices_;

 public:
  using PointCloud = typename pcl::Filter<PointT>::PointCloud;
  using Ptr = std::shared_ptr<TopologicalThinning<PointT>>;
  using ConstPtr = std::shared_ptr<const TopologicalThinning<PointT>>;

  TopologicalThinning() { filter_name_ = "TopologicalThinning"; }
  /** \brief "TopologicalThinning" (public here, for messages of callers). */
  using pcl::Filter<PointT>::getClassName;

  /** \brief Lattice spacing (required, > 0). */
  void setVoxelSize(double voxel_size) { voxel_size_ = voxel_size; }
  double getVoxelSize() const { return voxel_size_; }
  /** \brief A lattice point (the centre of some voxel); default: the
   * minimum corner of the input points. */
  void setOrigin(const Eigen::Vector3d& origin) { origin_ = origin; }
  void clearOrigin() { origin_.reset(); }
  /** \brief World positions of voxels never removed (snapped to the lattice;
   * those on no input voxel are ignored). */
  void setAnchors(const std::vector<Eigen::Vector3d>& anchors) { anchors_ = anchors; }
  /** \brief Also anchor the border centroids of the bounding box of the
   * input points (incomplete models). Default false. */
  void setBorderAnchors(bool on) { opts_.border_anchors = on; }
  /** \brief ACK3p persistence (0: ACK3a). Default 0. */
  void setPersistence(int p) { opts_.persistence = p; }
  int getPersistence() const { return opts_.persistence; }
  /** \brief Which voxel a critical clique keeps. Default Raster. */
  void setSelectionRule(SelectionRule rule) { opts_.selection = rule; }
  SelectionRule getSelectionRule() const { return opts_.selection; }
  /** \brief Worker threads (0: all cores); the result does not depend on it. */
  void setThreads(int threads) { opts_.threads = threads; }
  /** \brief See ThinningOptions::strict_thinness. Default true. */
  void setStrictThinness(bool on) { opts_.strict_thinness = on; }

  /** \brief What the last filter() call did (iterations, anchors used...). */
  const ThinningResult& getResult() const { return result_; }

 protected:
  void applyFilter(PointCloud& output) override;

 private:
  double voxel_size_ = 0.0;
  std::optional<Eigen::Vector3d> origin_;
  std::vector<Eigen::Vector3d> anchors_;
  ThinningOptions opts_;
  ThinningResult result_;
};

}  // namespace topopose::thinning

#ifdef PCL_NO_PRECOMPILE
#include "topopose/thinning/impl/topological_thinning.hpp"
#endif
