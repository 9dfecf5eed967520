/** \file volume_io.h
 * \brief Volumes as PCD files of voxel centres (PointXYZ, binary by default)
 * on a lattice given by a voxel size and an origin (FORMATS.md section 6).
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <optional>
#include <string>

namespace topopose::io {

/** \brief Writes the centres of the occupied voxels (binary PCD unless
 * `ascii`), atomically. */
void writeVolume(const VoxelGrid& grid, const std::string& path, bool ascii = false);

/** \brief Reads a PCD (or PLY) of voxel centres and snaps them to the lattice
 * of `voxel_size` through `origin` (default: the minimum corner of the
 * points), with `pad` empty voxels around. InputError naming the file when it
 * is missing, corrupt or empty. */
VoxelGrid readVolume(const std::string& path, double voxel_size,
                     const std::optional<Eigen::Vector3d>& origin = std::nullopt, int pad = 0);

}  // namespace topopose::io
