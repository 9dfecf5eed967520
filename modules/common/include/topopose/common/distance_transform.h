/** \file distance_transform.h
 * \brief Exact squared Euclidean distance to the background on the voxel
 * lattice, shared by the thinning (distance selection rule) and the data tree
 * (limb thickness, limb tips). Felzenszwalb and Huttenlocher, "Distance
 * Transforms of Sampled Functions", Theory of Computing 8 (2012): one linear
 * pass per axis (the lower envelope of parabolas), here restricted in every
 * line to the span between its first and last object voxel, so that the
 * cost follows the object, not its box.
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <cstdint>
#include <vector>

namespace topopose {

/** \brief Squared distance, in voxels^2, from the centre of every voxel of a
 * dense w x h x l box (index x + w * (y + h * z), x fastest) to the centre of
 * the nearest background voxel, where background is a zero of `object` and
 * everything outside the box; 0 on background voxels. Exact (integers). */
std::vector<std::uint32_t> squaredDistanceTransform(const std::uint8_t* object, int w, int h,
                                                    int l);

/** \brief The same on a grid (outside the grid counts as empty), index as in
 * VoxelGrid; computed on the box of the occupied voxels only. */
std::vector<std::uint32_t> squaredDistanceToBackground(const VoxelGrid& grid);

}  // namespace topopose
