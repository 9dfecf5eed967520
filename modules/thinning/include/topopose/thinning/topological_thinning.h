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

/** \brief Thinning stage: a pcl::Filter from hull voxel centres to skeleton voxel centres.
 *
 * Snaps the input points to their lattice (voxel size, origin), thins the
 * volume by ACK3a, asymmetric curvilinear thinning on critical kernels, to
 * a one-voxel-thin curve skeleton with the topology of the hull, and
 * outputs the centres of the skeleton voxels, with the fields of the input
 * points they came from (docs/ALGORITHMS.md section 2; skeleton.pcd:
 * docs/FORMATS.md section 6). The grid API is thinACK3a() / skeletonize()
 * in thinning.h.
 *
 * Parameters (world units: the cloud's, metres for the shipped models):
 * - setVoxelSize(): lattice step of the input points; required, > 0.
 * - setOrigin(): a voxel centre of the lattice (default: the points' minimum corner).
 * - setAnchors() / setBorderAnchors(): voxels never removed (default none / false).
 * - setPersistence(): ACK3p persistence in iterations (default 0: ACK3a).
 * - setSelectionRule(): which voxel a critical clique keeps (default SelectionRule::Raster).
 * - setStrictThinness(): ThinningOptions::strict_thinness (default true).
 * - setThreads(): worker threads (default 1; 0 = all); no effect on the result.
 *
 * Errors, as PCL's filters report them: filter() never throws for bad
 * input; a voxel size not set or points spanning more voxels than a grid
 * may hold are reported with PCL_ERROR and give an empty output.
 *
 * \code
 * #include <topopose/common/voxel_grid_pcl.h>
 * #include <topopose/thinning/topological_thinning.h>
 *
 * // hull: a topopose::VoxelGrid from a hull source
 * pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(
 *     new pcl::PointCloud<pcl::PointXYZ>(topopose::toPointCloud(hull)));
 * topopose::thinning::TopologicalThinning<pcl::PointXYZ> thin;
 * thin.setInputCloud(cloud);
 * thin.setVoxelSize(hull.voxelSize());
 * thin.setOrigin(hull.origin());
 * thin.setSelectionRule(topopose::thinning::SelectionRule::MaxDistance);
 * pcl::PointCloud<pcl::PointXYZ> skeleton;
 * thin.filter(skeleton);
 * \endcode
 *
 * \tparam PointT point type with x, y, z (instantiated for pcl::PointXYZ and pcl::PointXYZL)
 */
template <typename PointT>
class TopologicalThinning : public pcl::Filter<PointT> {
  using pcl::Filter<PointT>::filter_name_;
  using pcl::Filter<PointT>::input_;
  using pcl::Filter<PointT>::indices_;

 public:
  using PointCloud = typename pcl::Filter<PointT>::PointCloud;  ///< the input and output cloud type
  using Ptr = std::shared_ptr<TopologicalThinning<PointT>>;  ///< shared pointer, as PCL classes have
  using ConstPtr = std::shared_ptr<const TopologicalThinning<PointT>>;  ///< shared pointer to const

  TopologicalThinning() { filter_name_ = "TopologicalThinning"; }
  /** \brief "TopologicalThinning" (public here, for messages of callers). */
  using pcl::Filter<PointT>::getClassName;

  /** \brief Lattice spacing (required, > 0). */
  void setVoxelSize(double voxel_size) { voxel_size_ = voxel_size; }
  double getVoxelSize() const { return voxel_size_; }  ///< see setVoxelSize()
  /** \brief A lattice point (the centre of some voxel); default: the
   * minimum corner of the input points. */
  void setOrigin(const Eigen::Vector3d& origin) { origin_ = origin; }
  const std::optional<Eigen::Vector3d>& getOrigin() const { return origin_; }  ///< see setOrigin() (none: from the cloud)
  void clearOrigin() { origin_.reset(); }  ///< back to the default origin
  /** \brief World positions of voxels never removed (snapped to the lattice;
   * those on no input voxel are ignored). */
  void setAnchors(const std::vector<Eigen::Vector3d>& anchors) { anchors_ = anchors; }
  const std::vector<Eigen::Vector3d>& getAnchors() const { return anchors_; }  ///< see setAnchors()
  /** \brief Also anchor the border centroids of the bounding box of the
   * input points (incomplete models). Default false. */
  void setBorderAnchors(bool on) { opts_.border_anchors = on; }
  bool getBorderAnchors() const { return opts_.border_anchors; }  ///< see setBorderAnchors()
  /** \brief ACK3p persistence (0: ACK3a). Default 0. */
  void setPersistence(int p) { opts_.persistence = p; }
  int getPersistence() const { return opts_.persistence; }  ///< see setPersistence()
  /** \brief Which voxel a critical clique keeps. Default Raster. */
  void setSelectionRule(SelectionRule rule) { opts_.selection = rule; }
  SelectionRule getSelectionRule() const { return opts_.selection; }  ///< see setSelectionRule()
  /** \brief Worker threads (0: all cores); the result does not depend on it. */
  void setThreads(int threads) { opts_.threads = threads; }
  int getThreads() const { return opts_.threads; }  ///< see setThreads()
  /** \brief See ThinningOptions::strict_thinness. Default true. */
  void setStrictThinness(bool on) { opts_.strict_thinness = on; }
  bool getStrictThinness() const { return opts_.strict_thinness; }  ///< see setStrictThinness()

  /** \brief What the last filter() call did (iterations, anchors used...). */
  const ThinningResult& getResult() const { return result_; }

 protected:
  /** \brief Thins the input (called by filter()); output: the skeleton voxel
   * centres. */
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
