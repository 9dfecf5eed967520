/** \file voxel_grid_pcl.h
 * \brief VoxelGrid <-> pcl::PointCloud of voxel centres on a lattice
 * (origin, voxel size), so the stages compose with the rest of PCL.
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <optional>

namespace topopose {

/** \brief The centres of the occupied voxels, in index order. */
pcl::PointCloud<pcl::PointXYZ> toPointCloud(const VoxelGrid& grid);
/** \brief The same into `cloud` (replaced; unorganised, width = size). */
void toPointCloud(const VoxelGrid& grid, pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief Snaps the points (NaNs skipped) to the lattice of the given voxel
 * size through `origin` (default: the minimum corner of the points, i.e. the
 * centre of the lowest voxel), and returns the grid that just holds them,
 * with `pad` empty voxels on every side. Throws InputError when the cloud has
 * no finite point, the voxel size is not positive, or the grid would have
 * more than `max_voxels` voxels (checked before it is allocated: a reader
 * passes its own bound, so that a few far points cannot ask for gigabytes). */
VoxelGrid fromPointCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, double voxel_size,
                         const std::optional<Eigen::Vector3d>& origin = std::nullopt,
                         int pad = 0, double max_voxels = 2e9);

}  // namespace topopose
