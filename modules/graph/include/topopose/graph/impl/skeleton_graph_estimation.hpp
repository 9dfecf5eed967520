/** \file skeleton_graph_estimation.hpp
 * \brief Template bodies of SkeletonGraphEstimation (instantiated in
 * src/skeleton_graph_estimation.cpp for pcl::PointXYZ -> pcl::PointXYZL and
 * pcl::PointXYZ -> pcl::Label).
 */
#pragma once

#include "topopose/graph/skeleton_graph_estimation.h"

#include <pcl/common/io.h>

#include <cmath>
#include <limits>

namespace topopose::graph {

namespace detail {

template <typename PointT>
bool finitePoint(const PointT& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The grid holding the given points snapped to the lattice through `origin`.
template <typename PointT>
VoxelGrid gridOfPoints(const pcl::PointCloud<PointT>& cloud, const pcl::Indices* indices,
                       double s, const Eigen::Vector3d& origin) {
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  std::vector<Eigen::Vector3i> cells;
  const std::size_t n = indices ? indices->size() : cloud.size();
  for (std::size_t k = 0; k < n; ++k) {
    const PointT& p = cloud[indices ? static_cast<std::size_t>((*indices)[k]) : k];
    if (!finitePoint(p)) continue;
    const Eigen::Vector3d q = (Eigen::Vector3d(p.x, p.y, p.z) - origin) / s;
    const Eigen::Vector3i c(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())),
                            static_cast<int>(std::lround(q.z())));
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
    cells.push_back(c);
  }
  if (cells.empty()) return VoxelGrid();
  VoxelGrid g(hi - lo + Eigen::Vector3i::Ones(), origin + s * lo.cast<double>(), s);
  for (const auto& c : cells) g.set(c - lo, 1);
  return g;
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
  skeleton_ = detail::gridOfPoints(*input_, indices_.get(), voxel_size_, origin);
  TreeOptions o = options_;
  o.hull = nullptr;
  o.anchors.clear();
  if (hull_ && !hull_->empty()) {
    hull_grid_ = detail::gridOfPoints(*hull_, nullptr, voxel_size_, origin);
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
