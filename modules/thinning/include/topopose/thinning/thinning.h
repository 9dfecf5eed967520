/** \file thinning.h
 * \brief Curvilinear skeleton of a voxel set by ACK3a, the asymmetric
 * parallel thinning on critical kernels (Bertrand & Couprie; ALGORITHMS.md
 * section 2), on a VoxelGrid: thinACK3a() thins in place, skeletonize()
 * returns a thinned copy. Options: anchors (voxels never removed; the border
 * centroids of an incomplete model), persistence (ACK3p), the rule that
 * picks the voxel kept in a critical clique, threads (the result does not
 * depend on their number).
 *
 * Object: 26-adjacency, background: 6-adjacency. Topology (components,
 * cavities, tunnels) is preserved; the result is one voxel thick.
 */
#pragma once

#include "topopose/common/border_anchors.h"
#include "topopose/common/voxel_grid.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topopose::thinning {

/** \brief Which voxel of a critical clique is kept (Select in ALGORITHMS.md). */
enum class SelectionRule {
  Raster,      ///< the first in raster order (smallest linear index)
  MaxDistance  ///< the largest Euclidean distance to the background (better
               ///< centred); ties: the first in raster order
};

/** \brief Parameters of thinACK3a(). */
struct ThinningOptions {
  /** Lattice coordinates of voxels that are never removed (voxels outside
   * the grid or empty are ignored). */
  std::vector<Eigen::Vector3i> anchors;
  /** Also anchor the border centroids, borderAnchors(grid) (incomplete
   * models: the limb that leaves the acquisition space keeps its end). */
  bool border_anchors = false;
  /** ACK3p persistence: a 1D isthmus enters the constraint set only once it
   * has been an isthmus for this many iterations; 0 is ACK3a. Larger values
   * prune short spurious branches, and shorten every branch by about as many
   * voxels. */
  int persistence = 0;
  SelectionRule selection = SelectionRule::Raster;  ///< which voxel a critical clique keeps (default Raster)
  /** Worker threads (0: the hardware concurrency). */
  int threads = 1;
  /** Stop after this many iterations (0: until stable). */
  int max_iterations = 0;
  /** After ACK3a is stable, remove one by one (raster order, until none is
   * left) the simple voxels that are neither ending points (one neighbour)
   * nor anchors. ACK3a keeps every voxel that was once a 1D isthmus; a few
   * of them become simple later (the corner of an L whose neighbours touch),
   * which leaves 3-voxel triangles that look like junctions. Removing simple
   * voxels one at a time never changes topology. false: plain ACK3a. */
  bool strict_thinness = true;
};

/** \brief What thinACK3a() did. */
struct ThinningResult {
  int iterations = 0;          ///< iterations run, the last one removing nothing
  std::size_t removed = 0;     ///< voxels removed
  std::size_t remaining = 0;   ///< voxels of the skeleton
  std::size_t leftovers = 0;   ///< simple voxels removed by strict_thinness
  /** The anchors used (given + border), as lattice coordinates. */
  std::vector<Eigen::Vector3i> anchors;
};

/** \brief Thins the occupied voxels of `grid` in place by ACK3a (ACK3p when
 * opts.persistence > 0). Voxels on the outer layer of the grid are handled
 * (the grid is treated as surrounded by background). */
ThinningResult thinACK3a(VoxelGrid& grid, const ThinningOptions& opts = {});

/** \brief A thinned copy of `grid` (same dims, origin, voxel size). */
VoxelGrid skeletonize(const VoxelGrid& grid, const ThinningOptions& opts = {},
                      ThinningResult* result = nullptr);

/** \brief The border centroids of an incomplete model
 * (common/border_anchors.h): per 26-component of the object voxels on the
 * grid's outer layer, its voxel nearest the centroid; sorted by index. */
using topopose::borderAnchors;

/** \brief The 26-bit neighbourhood mask of (x, y, z) (bit layout in
 * topology_tables.h); voxels outside the grid count as empty. */
std::uint32_t neighbourhoodMask(const VoxelGrid& grid, int x, int y, int z);


}  // namespace topopose::thinning
