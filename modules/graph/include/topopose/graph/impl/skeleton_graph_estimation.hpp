/** \file skeleton_graph_estimation.hpp
 * \brief Template bodies of SkeletonGraphEstimation (instantiated in
 * src/skeleton_graph_estimation.cpp for pcl::PointXYZ -> pcl::PointXYZL and
 * pcl::PointXYZ -> pcl::Label).
 */
#pragma once

#include "topopose/graph/skeleton_graph_estimation.h"

#include "topopose/common/error.h"
#include "topopose/common/voxel_grid_pcl.h"

#include <pcl/common/io.h>

#include <cmath>
#include <limits>
#include <string>

namespace topopose::graph {

namespace detail {

template <typename PointT>
bool finitePoint(const PointT& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The grid holding the given points snapped to the lattice through `origin`
// (topopose::fromPointCloud, with its checks); an empty grid when there is
// no finite point, or when they span more voxels than a grid may hold
// (reported with PCL_ERROR, as PCL's own stages report bad input).
template <typename PointT>
VoxelGrid gridOfPoints(const pcl::PointCloud<PointT>& cloud, const pcl::Indices* indices,
                       double s, const Eigen::Vector3d& origin, const std::string& who) {
  pcl::PointCloud<pcl::PointXYZ> points;
  const std::size_t n = indices ? indices->size() : cloud.size();
  points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const PointT& p = cloud[indices ? static_cast<std::size_t>((*indices)[k]) : k];
    if (finitePoint(p)) points.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  }
  if (points.empty()) return VoxelGrid();
  try {
    return fromPointCloud(points, s, origin);
  } catch (const InputError& e) {
    PCL_ERROR("[topopose::%s::compute] %s.\n", who.c_str(), e.what());
    return VoxelGrid();
  }
}

template <typename PointT>
Eigen::Vector3d minCornerOf(const pcl::PointCloud<PointT>& cloud) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& p : cloud)
    if (finitePoint(p)) lo = lo.cwiseMin(Eigen::Vector3d(p.x, p.y, p.z));
  return lo;
}

template <typename PointOutT>
void setKind(PointOutT& out, VoxelKind k) {
  out.label = static_cast<std::uint32_t>(k);
}

}  // namespace detail

template <typename PointInT, typename PointOutT>
bool SkeletonGraphEstimation<PointInT, PointOutT>::initCompute() {
  if (!pcl::PCLBase<PointInT>::initCompute()) {
    PCL_ERROR("[topopose::%s::initCompute] Init failed.\n", this->getClassName().c_str());
    return false;
  }
  if (!(voxel_size_ > 0.0)) {
    PCL_ERROR("[topopose::%s::initCompute] The voxel size is not set.\n",
              this->getClassName().c_str());
    return false;
  }
  return true;
}

template <typename PointInT, typename PointOutT>
void SkeletonGraphEstimation<PointInT, PointOutT>::computeFeature(PointCloudOut& output) {
  tree_ = SkeletonTree();
  Eigen::Vector3d origin;
  if (origin_) {
    origin = *origin_;
  } else if (hull_ && !hull_->empty()) {
    origin = detail::minCornerOf(*hull_);
  } else {
    origin = detail::minCornerOf(*input_);
  }
  skeleton_ = detail::gridOfPoints(*input_, indices_.get(), voxel_size_, origin, this->getClassName());
  TreeOptions o = options_;
  o.hull = nullptr;
  o.anchors.clear();
  if (hull_ && !hull_->empty()) {
    hull_grid_ = detail::gridOfPoints(*hull_, nullptr, voxel_size_, origin, this->getClassName());
    if (hull_grid_.size() > 0) o.hull = &hull_grid_;
  }
  for (std::size_t k = 0; k < indices_->size(); ++k) {
    const PointInT& p = (*input_)[static_cast<std::size_t>((*indices_)[k])];
    if constexpr (pcl::traits::has_xyz_v<PointOutT>) {
      output[k].x = p.x;
      output[k].y = p.y;
      output[k].z = p.z;
    }
    detail::setKind(output[k], VoxelKind::Empty);
  }
  if (skeleton_.size() == 0) {
    output.is_dense = false;
    return;
  }
  for (const auto& a : anchors_) o.anchors.push_back(skeleton_.toVoxel(a));
  const std::vector<VoxelKind> kinds = classifySkeleton(skeleton_);
  for (std::size_t k = 0; k < indices_->size(); ++k) {
    const PointInT& p = (*input_)[static_cast<std::size_t>((*indices_)[k])];
    if (!detail::finitePoint(p)) continue;
    const Eigen::Vector3i v = skeleton_.toVoxel(Eigen::Vector3d(p.x, p.y, p.z));
    if (skeleton_.contains(v)) detail::setKind(output[k], kinds[skeleton_.index(v)]);
  }
  tree_ = buildTree(skeleton_, o);
}

}  // namespace topopose::graph
