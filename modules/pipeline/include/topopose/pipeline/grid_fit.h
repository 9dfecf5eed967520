/** \file grid_fit.h
 * \brief `--grid auto`: a grid that fits the subject. The thickness of a
 * subject's thin limbs (fingers, arms and legs, a tail) does not change with
 * its pose or with the volume drawn around it, and at the grids where the
 * pipeline's rules were measured (bench/accuracy: 100, or 64 for the animal
 * scans) those limbs are 1.7-2.8 voxels in radius on every set but one scan
 * (3.3; the median per set, 2.2 over them). So a frame is labelled at a first grid, its
 * tree's end limbs give their radius in voxels, and when that lies outside
 * [kThinLimbs, kThickLimbs] (a volume much larger than the subject, or much
 * smaller), the frame is made again at the grid that puts the limbs at
 * kLimbRadiusVoxels (ALGORITHMS.md section 1, "A grid that fits the
 * subject", has the measurements).
 */
#pragma once

#include "topopose/common/tree.h"
#include "topopose/common/voxel_grid.h"

#include <optional>

namespace topopose::pipeline {

/** \brief The end limbs' radius, in voxels, that a refitted grid aims at:
 * the median over the bench's captures at their grids. */
constexpr double kLimbRadiusVoxels = 2.2;
/** \brief Limbs thinner than this many voxels make the frame again on a
 * finer grid (at the bench's grids, about 1% of frames read below it; at
 * half those grids, as in a volume twice as large, 95%). */
constexpr double kThinLimbs = 1.4;
/** \brief Limbs thicker than this many voxels make the frame again on a
 * coarser grid. */
constexpr double kThickLimbs = 3.6;
/** \brief The largest grid a refit takes (memory and time grow with its
 * cube). */
constexpr int kMaxFittedGrid = 256;

/** \brief The median radius (world units) of the end limbs of `tree`:
 * its edges to an ending (not to a border anchor) longer than 4 voxels of
 * `voxel_size`, each by its mean hull radius (of an even count, the upper
 * middle one); none when there is no such edge, the tree has no radii, an
 * edge names a vertex it does not have, or the tree has more vertices than
 * the alignment takes (matching::AlignmentLimits, 40): such a tree is a
 * comb of noise branches, whose ends are not the subject's limbs (a PCL
 * scan at grid 100 reads 1.0 voxel on 58 of them). */
std::optional<double> endLimbRadius(const SkeletonTree& tree, double voxel_size);

/** \brief The grid fitted to limbs `radius_voxels` voxels in radius on a
 * hull of `grid`: `grid` itself when they lie within [kThinLimbs,
 * kThickLimbs], else ceil(grid x kLimbRadiusVoxels / radius_voxels) within
 * [VoxelGrid::kMinGridSize, kMaxFittedGrid]. */
int fittedGrid(int grid, double radius_voxels);

/** \brief What fitting the grid of one hull found. */
struct GridFit {
  int first_grid = 0;          ///< the grid the limbs were measured on
  int grid = 0;                ///< the fitted grid (first_grid when it fits)
  std::optional<double> limb_radius;  ///< the end limbs' radius on the first hull (voxels)
};

/** \brief The fit of a raw hull made at `grid` (voxels along the volume's
 * longest side), for a caller without a tree of it (`topopose hull --grid
 * auto`): post-processed (closing 1, border anchors when `incomplete`),
 * thinned (ACK3a), its tree's end limbs measured. */
GridFit fitHullGrid(VoxelGrid hull, int grid, bool incomplete);

/** \brief Sets the grid of `source` (a hull::VisualHullSource,
 * DepthHullSource or CloudVoxelizer holding its frame) to the one fitted on
 * its hull at its own grid (fitHullGrid). InputErrors of the source pass on,
 * its grid unchanged. */
template <class Source>
GridFit fitSourceGrid(Source& source, bool incomplete) {
  VoxelGrid hull;
  source.compute(hull);
  const GridFit fit = fitHullGrid(std::move(hull), source.getGridSize(), incomplete);
  source.setGridSize(fit.grid);
  return fit;
}

}  // namespace topopose::pipeline
