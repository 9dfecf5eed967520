/** \file postprocess.h
 * \brief What every hull gets before thinning (ALGORITHMS.md section 1):
 * closing of small tunnels, the largest 26-connected component, cavities
 * filled, the border anchors of incomplete models, the border and empty
 * checks, and padding by empty voxels. Plain functions on VoxelGrid.
 */
#pragma once

#include "topopose/common/border_anchors.h"
#include "topopose/common/components.h"
#include "topopose/common/voxel_grid.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace topopose::hull {

/** \brief Options of postprocessHull. */
struct PostprocessOptions {
  /** \brief Radius k (voxels) of the morphological closing (3x3x3 cube,
   * k times) applied first, to fill the small handles a visual hull gets
   * where limbs touch; 0 = off. Thinning keeps every tunnel, so an unclosed
   * handle becomes a skeleton cycle. */
  int closing = 1;
  bool keep_largest = true;   ///< keep only the largest 26-connected component
  bool fill_cavities = true;  ///< fill the 6-connected background pockets (a body has none)
  /** \brief Incomplete model (hand: the forearm leaves the volume): compute
   * the border anchors instead of flagging a border contact. */
  bool incomplete = false;
  int pad = 2;  ///< empty voxels added on every side at the end (thinning needs them)
};

/** \brief What postprocessHull did and found. */
struct HullReport {
  std::size_t dropped_components = 0;  ///< 26-components other than the largest, removed
  std::size_t dropped_voxels = 0;      ///< their voxels
  std::size_t cavities_filled = 0;     ///< background pockets filled
  std::size_t cavity_voxels = 0;       ///< their voxels
  std::size_t closing_voxels = 0;      ///< voxels the closing added
  /** \brief Incomplete models: one voxel per 26-component of the border
   * voxels, the one nearest the component's centroid; coordinates in the
   * returned (padded) grid. */
  std::vector<Eigen::Vector3i> anchors;
  bool touches_border = false;  ///< the hull touched the grid border (before padding)
  bool empty = false;           ///< nothing left: the frame's reason is empty_hull
};

/** \brief Closing, largest component, cavity filling, anchors, padding, in
 * that order; `grid` is replaced by the padded result. */
HullReport postprocessHull(VoxelGrid& grid, const PostprocessOptions& options = {});

/** \brief Morphological closing by a (2k+1)^3 cube (separable); the grid
 * is treated as extended by empty voxels, so the result contains the input.
 * Returns the number of voxels added. */
std::size_t closeHull(VoxelGrid& grid, int k);

/** \brief Closing that also fills the inside: dilate by k, fill the
 * cavities of the dilated set, erode by k (grid extended by empty voxels as
 * above). Turns sparse samples of a closed surface (gaps up to ~2k voxels)
 * into a solid; a plain closing of isolated samples would not join them.
 * Returns the number of voxels added. */
std::size_t closeAndFill(VoxelGrid& grid, int k);

/** \brief Dilation by a (2k+1)^3 cube; outside the grid is empty. */
void dilate(VoxelGrid& grid, int k);
/** \brief Erosion by a (2k+1)^3 cube; outside the grid is empty (so the
 * border layer erodes). */
void erode(VoxelGrid& grid, int k);

/** \brief The 26-connected components of the occupied voxels
 * (common/components.h). */
using topopose::label26;

/** \brief Keeps the largest 26-connected component (ties: the one with the
 * lowest first voxel index). Returns {components dropped, voxels dropped}. */
std::pair<std::size_t, std::size_t> keepLargestComponent(VoxelGrid& grid);

/** \brief Fills the background voxels that are not 6-connected to the grid
 * border. Returns {pockets filled, voxels filled}. */
std::pair<std::size_t, std::size_t> fillCavities(VoxelGrid& grid);

/** \brief The border anchors (common/border_anchors.h): per 26-component
 * of the object voxels on the grid's outer layer, its voxel nearest the
 * centroid; sorted by index. */
using topopose::borderAnchors;

}  // namespace topopose::hull
