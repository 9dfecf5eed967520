/** \file volume_io.h
 * \brief Volumes as PCD files of voxel centres (PointXYZ, binary by default)
 * that carry their lattice: a header comment (FORMATS.md section 6) gives
 * the voxel size, the origin (the centre of voxel (0,0,0)) and the grid's
 * dimensions, so that a volume read back is the grid that was written.
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <optional>
#include <string>

namespace topopose::io {

/** \brief The lattice and grid of a volume file. */
struct VolumeLattice {
  double voxel_size = 0.0;  ///< lattice step (world units, metres)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< centre of voxel (0,0,0)
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< voxels along x, y, z
};

/** \brief Writes the centres of the occupied voxels (binary PCD unless
 * `ascii`) with the grid's lattice in a header comment, atomically. */
void writeVolume(const VoxelGrid& grid, const std::string& path, bool ascii = false);

/** \brief The lattice a volume file declares in its header ("# topopose
 * lattice ..." in a PCD, "comment topopose lattice ..." in a PLY); nullopt
 * when it declares none (a file from another tool). InputError when the
 * file cannot be read or the declaration is malformed. */
std::optional<VolumeLattice> readVolumeLattice(const std::string& path);

/** \brief Reads a PCD (or PLY) of voxel centres.
 *
 * A file that declares its lattice is read into exactly its grid; a
 * `voxel_size` or `origin` given must agree with it (the same size; an
 * origin on the same lattice), else InputError naming both values. A file
 * that declares none needs `voxel_size`; its lattice goes through `origin`
 * (default: the minimum corner of the points) and its grid is the points'
 * bounding box with `pad` empty voxels around. Either way every point must
 * be a voxel centre of the lattice (within a tenth of a voxel): a point off
 * it is an InputError naming the point, not a voxel moved. InputError
 * naming the file when it is missing, corrupt or empty. */
VoxelGrid readVolume(const std::string& path, std::optional<double> voxel_size = std::nullopt,
                     const std::optional<Eigen::Vector3d>& origin = std::nullopt, int pad = 0);

}  // namespace topopose::io
