/** \file impl/topological_thinning.hpp
 * \brief Template body of TopologicalThinning<PointT>. */
#pragma once

#include "topopose/thinning/topological_thinning.h"

#include "topopose/common/error.h"
#include "topopose/common/voxel_grid_pcl.h"

#include <pcl/console/print.h>

#include <cmath>
#include <limits>

namespace topopose::thinning {

template <typename PointT>
void TopologicalThinning<PointT>::applyFilter(PointCloud& output) {
  output.clear();
  output.width = 0;
  output.height = 1;
  output.is_dense = true;
  result_ = ThinningResult{};
  if (!(voxel_size_ > 0.0) || !std::isfinite(voxel_size_)) {
    PCL_ERROR("[topopose::%s::applyFilter] voxel size must be positive (got %g)\n",
              filter_name_.c_str(), voxel_size_);
    return;
  }
  // The hull as a plain cloud of positions, with the input index of each.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  std::vector<int> source;
  xyz.reserve(indices_->size());
  for (const auto i : *indices_) {
    const PointT& p = (*input_)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    xyz.push_back(pcl::PointXYZ(p.x, p.y, p.z));
    source.push_back(static_cast<int>(i));
  }
  if (xyz.empty()) return;
  // As PCL's filters do, bad input is reported with PCL_ERROR and gives an
  // empty output: the stage never throws from filter().
  VoxelGrid grid;
  try {
    grid = fromPointCloud(xyz, voxel_size_, origin_, 0);
  } catch (const InputError& e) {
    PCL_ERROR("[topopose::%s::applyFilter] %s\n", filter_name_.c_str(), e.what());
    return;
  }
  // The first input point of each voxel carries the other fields (labels...).
  std::vector<int> first(grid.size(), -1);
  for (std::size_t k = 0; k < xyz.size(); ++k) {
    const Eigen::Vector3i v = grid.toVoxel(xyz[k].getVector3fMap().template cast<double>());
    if (grid.contains(v) && first[grid.index(v)] < 0) first[grid.index(v)] = source[k];
  }
  ThinningOptions opts = opts_;
  opts.anchors.clear();
  for (const auto& a : anchors_) opts.anchors.push_back(grid.toVoxel(a));
  result_ = thinACK3a(grid, opts);
  output.reserve(result_.remaining);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!grid[i]) continue;
    PointT q = first[i] >= 0 ? (*input_)[first[i]] : PointT();
    const Eigen::Vector3d c = grid.toWorld(i);
    q.x = static_cast<float>(c.x());
    q.y = static_cast<float>(c.y());
    q.z = static_cast<float>(c.z());
    output.push_back(q);
  }
  output.width = static_cast<std::uint32_t>(output.size());
  output.height = 1;
}

}  // namespace topopose::thinning
