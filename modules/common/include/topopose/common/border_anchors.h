/** \file border_anchors.h
 * \brief The border anchors of an incomplete model (docs/ALGORITHMS.md
 * section 1): where a limb leaves the acquisition volume, the hull is cut
 * by the grid's outer layer, and the thinning and the tree keep one voxel
 * of each cut. One implementation for the hull stage (which reports them)
 * and the thinning (which can find them itself).
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <Eigen/Core>

#include <vector>

namespace topopose {

/** \brief The object voxels on the outer layer of the grid, grouped into
 * 26-connected components within that layer; per component, its voxel
 * nearest the component's centroid (ties: the lowest index). Sorted by
 * index. An empty grid, or one whose object does not reach its outer
 * layer, gives none. */
std::vector<Eigen::Vector3i> borderAnchors(const VoxelGrid& grid);

}  // namespace topopose
