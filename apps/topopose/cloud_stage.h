// The hull of one cloud frame, made the same way by `topopose run` and
// `topopose hull`: the crop box, the room's planes and the subject's own
// box (--drop-planes), and what a person should know of how it was made.
#pragma once

#include "topopose/common/voxel_grid.h"
#include "topopose/hull/cloud_voxelizer.h"

#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace topopose::app {

/** \brief The cloud options run and hull share. */
struct CloudChoices {
  int grid = 100;          ///< voxels along the longest side of the volume (kAutoGrid: fitted to the subject, in cloudHull)
  double thickness = 0.3;  ///< organized clouds: inside thickness behind the surface
  /** \brief --box: the points kept, and then the volume. */
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> box;
  /** \brief --drop-planes: drop the room's large planes, then voxelise the
   * largest subject the edge of the view does not cut in a box of its own. */
  bool drop_planes = false;
  /** \brief --grid auto: the subject leaves the volume (border anchors on the hull the grid is fitted on). */
  bool incomplete = false;
};

/** \brief One frame's hull from its cloud files (merged). */
struct CloudHull {
  VoxelGrid grid;
  std::size_t points = 0;  ///< the merged cloud's points
  bool depth = false;      ///< organized: carved as a depth image
  int closing = 0;         ///< unorganized: the closing radius that bridged the samples
  std::string note;        ///< --drop-planes: the planes and the subject taken ("" otherwise)
  std::string fit;         ///< --grid auto: what fitting the grid did ("" otherwise)
};

/** \brief Sets `vox`'s grid, thickness, box and scene options from `choices`. */
void configureVoxelizer(hull::CloudVoxelizer& vox, const CloudChoices& choices);

/** \brief Reads and voxelises the frame. InputError for a file that cannot
 * be read or a cloud with no point (in the box). */
CloudHull cloudHull(const std::vector<std::string>& files, const CloudChoices& choices);

}  // namespace topopose::app
