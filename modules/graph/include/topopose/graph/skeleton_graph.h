/** \file skeleton_graph.h
 * \brief From a curvilinear skeleton to the data tree (ALGORITHMS.md section 3):
 * a kind per skeleton voxel (classifySkeleton), the edge-weighted tree of
 * ending points, junction clusters and runs of linking points (buildTree),
 * with cycle breaking at the thinnest point of the shape and limb tips on
 * the hull. Plain functions on VoxelGrid: see skeleton_graph_estimation.h for
 * the PCL-style wrapper.
 *
 * The rules buildTree follows, what a user of the tree may rely on (the
 * vertices, edges and weights, cycles and their cuts, stumps, bumps, limb
 * tips, radii), are in docs/ALGORITHMS.md section 3, "The rules of the
 * tree".
 */
#pragma once

#include "topopose/common/tree.h"
#include "topopose/common/voxel_grid.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace topopose::graph {

/** \brief The kind of a skeleton voxel by its number of 26-neighbours in the
 * skeleton: 0 isolated, 1 ending, 2 linking, more intersection. */
enum class VoxelKind : std::uint8_t {
  Empty = 0,         ///< not a skeleton voxel
  Isolated = 1,      ///< no neighbour
  Ending = 2,        ///< one neighbour
  Linking = 3,       ///< two neighbours
  Intersection = 4   ///< three or more
};

/** \brief "empty", "isolated", "ending", "linking", "intersection". */
const char* toString(VoxelKind kind);

/** \brief A kind per voxel of the grid (same index as the grid), Empty where
 * the grid is empty. */
std::vector<VoxelKind> classifySkeleton(const VoxelGrid& skeleton);

/** \brief Number of occupied 26-neighbours of voxel v (outside the grid: empty). */
int countNeighbours26(const VoxelGrid& grid, const Eigen::Vector3i& v);

/** \brief What buildTree does with a cycle of the skeleton (a tunnel of the
 * hull, e.g. a hand on the hip). */
enum class CyclePolicy {
  Break,  ///< cut each cycle at the thinnest point of the shape (default)
  Abort   ///< keep the cycles and set has_cycle (the paper's behaviour)
};

/** \brief Options of buildTree and buildTreeAlternatives (lengths in voxels
 * unless said). */
struct TreeOptions {
  /** \brief The hull the skeleton was thinned from, on the same lattice
   * (same voxel size; its origin may differ by whole voxels). Optional: it
   * gives limb tips and the thinnest point of each cycle. Not owned. */
  const VoxelGrid* hull = nullptr;
  /** \brief Anchor voxels, lattice coordinates of the skeleton grid (voxels
   * that are not skeleton voxels are ignored). */
  std::vector<Eigen::Vector3i> anchors;
  CyclePolicy on_cycle = CyclePolicy::Break;  ///< cut cycles (default) or keep them and report has_cycle
  /** \brief Remove the short stump a cut leaves on a thick junction (hull only). */
  bool prune_cut_stumps = true;
  double stump_factor = 1.5;  ///< a stump is removed when its length is at most this many junction radii plus one voxel (default 1.5)
  /** \brief Remove bumps (see above): branches whose limb is shorter than
   * this many times the radius of the body at their junction; 0 (the
   * default): keep them. 2 is the value measured in docs/ALGORITHMS.md. */
  double bump_factor = 0.0;
  /** \brief Remove stubby ends: branches from a junction to a free ending
   * whose skeleton length is less than this many times their mean radius
   * (a ridge or knob of the hull, not a limb; docs/ALGORITHMS.md section
   * 3); counted with the bumps. 0 (the default): keep them. The built-in
   * hand model's check uses 5. */
  double end_slenderness = 0.0;
  /** \brief Remove forks of a cut face: branches from a junction to a free
   * ending within this many voxels of a face of the hull's box that an
   * anchor lies on (where a limb leaves the volume, thinning leaves spurs
   * towards the rim of its cut face; docs/ALGORITHMS.md section 3); counted
   * with the bumps. Needs a hull and anchors; 0: keep them. */
  int face_fork_voxels = 3;
  /** \brief Voxels of mean thickness by which one side of a cycle's thin
   * stretch must be thinner than the other for the cut to move to its end. */
  double taper_margin = 0.2;
  /** \brief Least number of voxels of a branch's end that make its limb end,
   * and the geodesic voxels between a limb's cross-section and its farthest
   * voxel (limb tips, see above). */
  int tip_direction_voxels = 4;
  /** \brief Voxels: the band below the farthest distance whose voxels give
   * the direction of a limb tip (see above). */
  double tip_band = 1.0;
  /** \brief Voxels: the band below the farthest geodesic distance whose
   * voxels make a limb's cap seen from its cross-section (see above). */
  double tip_band_geodesic = 1.2;
  /** \brief Degrees: a tip that turns back from its branch's direction (the
   * branch point tip_direction_voxels or a radius back to the ending) by
   * more than this lies in hull beside the limb, not at its end: the tip is
   * then the skeleton's end (docs/ALGORITHMS.md section 3). 180: off. */
  double tip_max_turn_degrees = 120.0;
};

/** \brief The data tree of a skeleton; see the file comment for the rules.
 * Throws std::invalid_argument when the hull is not on the skeleton's lattice. */
SkeletonTree buildTree(const VoxelGrid& skeleton, const TreeOptions& options = {});

/** \brief The trees of the other ways to cut the skeleton's cycles, for a
 * caller that can judge them (the matching against a model): each cut at
 * either end of its thin stretch or at its thinnest voxel (see the file
 * comment), every combination, when there are at most `max_trees` (with the
 * default 9: one or two cuts). The default tree (buildTree) comes first;
 * trees with the same cuts are given once. Only the default tree without a
 * hull, without cycles, with more cuts (a hull full of small tunnels), or
 * with CyclePolicy::Abort. `with_bumps`, when given, gets each tree as it was
 * before its bumps were pruned (its forks of a cut face already gone,
 * TreeOptions::face_fork_voxels), in the same order (the same tree when no
 * bump was pruned; its `bumps_pruned` counts the forks): a caller can check
 * that a labelling does not hang on what the rule removed. `without_stubs`,
 * when given, gets each tree also without its stubby ends
 * (TreeOptions::end_slenderness), in the same order, and the returned trees
 * then keep them: one pass gives both (the frame pipeline's stub check).
 *
 * Why: where a hand rests on the hip the visual hull is thin all along the
 * arm, and whether the arm stays whole on the shoulder (cut at the hand) or
 * hangs from the hip (cut at the shoulder) is not decided by thickness
 * alone; a model tree decides it at once. */
std::vector<SkeletonTree> buildTreeAlternatives(const VoxelGrid& skeleton,
                                                const TreeOptions& options, int max_trees = 9,
                                                std::vector<SkeletonTree>* with_bumps = nullptr,
                                                std::vector<SkeletonTree>* without_stubs = nullptr);

/** \brief Anchors for an incomplete model, when only the hull and the
 * skeleton are known (not the acquisition box): the ending points of the
 * skeleton that lie on a face of the hull's bounding box where the hull is
 * cut flat, i.e. the 3x3 square around the ending point in that face is all
 * hull (a limb that leaves the acquisition box; a skeleton end elsewhere sits
 * a limb radius inside the limb's end, and a thin tip that reaches the box
 * has no full square around it). In skeleton lattice coordinates; same
 * lattice requirement as buildTree. */
std::vector<Eigen::Vector3i> anchorsOnHullBox(const VoxelGrid& skeleton, const VoxelGrid& hull);

/** \brief Lattice offset o such that skeleton voxel v is hull voxel v + o;
 * throws std::invalid_argument when the grids are not on one lattice. */
Eigen::Vector3i latticeOffset(const VoxelGrid& from, const VoxelGrid& to);

}  // namespace topopose::graph
