/** \file components.h
 * \brief The 26-connected components of a voxel grid's occupied voxels, for
 * every stage that keeps the largest shape (the hull's post-processing and
 * scene focus, the tree's skeleton).
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <cstddef>
#include <vector>

namespace topopose {

/** \brief Labels the 26-connected components of the occupied voxels:
 * labels[i] = the component of voxel i (1..n, in the order of each
 * component's lowest voxel index) or 0 for background; returns n, with the
 * size of each component in `sizes` (sizes[0] = 0). */
int label26(const VoxelGrid& grid, std::vector<int>& labels, std::vector<std::size_t>& sizes);

/** \brief The label of the largest component of `sizes` (as label26 gives
 * them; ties: the lowest label, i.e. the lowest first voxel index), 0 when
 * there is none. */
int largestLabel(const std::vector<std::size_t>& sizes);

}  // namespace topopose
