/** \file skeleton_graph.h
 * \brief From a curvilinear skeleton to the data tree (ALGORITHMS.md section 3):
 * a kind per skeleton voxel (classifySkeleton), the edge-weighted tree of
 * ending points, junction clusters and runs of linking points (buildTree),
 * with cycle breaking at the thinnest point of the shape and limb tips on
 * the hull. Plain functions on VoxelGrid: see skeleton_graph_estimation.h for
 * the PCL-style wrapper.
 *
 * The rules buildTree follows (what a user of the tree may rely on):
 * - Only the largest 26-connected component of the skeleton is used (ties:
 *   the one with the lowest voxel index); an empty skeleton gives an empty tree.
 * - Vertices: each ending point (1 skeleton neighbour), each 26-connected
 *   cluster of intersection points (more than 2 neighbours; position: the
 *   cluster mean), each anchor voxel (a linking anchor splits its run), and
 *   the single voxel of a one-voxel skeleton (kind Isolated). A closed curve
 *   without any other vertex gets one vertex of kind Linking (its first voxel
 *   in index order), so that the curve is a cycle.
 * - Edges: one per run of linking points between two vertices, and one per
 *   pair of vertices whose voxels touch directly. A run of a single linking
 *   voxel whose two neighbours touch each other only closes a triangle of
 *   mutually adjacent voxels (no tunnel) and is ignored.
 * - Weight (world units): voxel_size x (L + n), where L is the length of the
 *   polyline through the voxel centres of the run, from the vertex voxel at one
 *   end to the vertex voxel at the other (steps of 1, sqrt 2, sqrt 3), and n
 *   the number of the edge's ends that are ending points (each adds 1 voxel:
 *   the ending voxel itself, ALGORITHMS.md section 3).
 * - Anchors: the vertex holding an anchor voxel is flagged `anchor`, and its
 *   edges are `infinite` (their weight is still the length above).
 * - A vertex left with exactly two edges and no anchor (a kink of the curve
 *   where a few voxels have 3 neighbours, or a junction whose third branch
 *   was the stump of a cut cycle) is merged away: its two edges become one,
 *   weights added (plus the distance between the two voxels where the runs
 *   met the vertex).
 * - Cycles (the edges minus the vertices plus one is the number of
 *   independent cycles): with CyclePolicy::Abort the graph is returned as it
 *   is with `has_cycle` set (the caller reports `skeleton_has_cycle`); a
 *   cycle through a single vertex is split at its middle voxel by a vertex of
 *   kind Linking, so that no edge joins a vertex to itself (two parallel
 *   edges instead). With
 *   CyclePolicy::Break (default) each independent cycle is cut once:
 *   the cut edges are those left out of a maximum spanning tree keyed by the
 *   edge's thickness (the smallest distance to the background of its inner
 *   voxels, from the hull's Euclidean distance transform), so each cut edge is
 *   the thinnest of the cycle it closes. It is cut in its thin stretch: the
 *   inner voxels around the thinnest one (ties: nearest the middle of the
 *   run) that are at most one voxel thicker. When one side of that stretch is
 *   thinner on average (by `taper_margin`), the cut is at that side's end:
 *   limbs taper towards their free end, so the thinner side is where a limb
 *   rests on the body (a visual hull is thick where a hand lies on the hip,
 *   thin along the forearm), and the cut there leaves the limb whole on its
 *   own junction; otherwise at the thinnest voxel. Without a hull, the key is
 *   the edge length (each cycle loses its longest edge) and the cut is at the
 *   middle voxel. The cut voxel is removed; each half that keeps an inner
 *   voxel ends in a new Ending vertex at the voxel next to the cut, weighted
 *   by the same rule (its run from its old vertex to the new end, +1 voxel
 *   for the new ending). An edge without inner voxels is simply removed.
 *   `cycles_broken` counts the cuts, `cycle_cuts` holds the world position
 *   of each cut voxel (for an edge without inner voxels: the middle of it).
 * - Stumps (with a hull only, `prune_cut_stumps`): a half that hangs from a
 *   junction and is no longer than `stump_factor` x the distance to the
 *   background at that junction + 1 voxel never left the body part it grows
 *   from (the hip side of a hand resting on the hip): it is removed, and the
 *   junction, left with two edges, is merged away.
 * - Bumps (with a hull, `bump_factor` k > 0): a branch from a junction to a
 *   free ending (not an anchor, not a cut end) whose limb, its skeleton
 *   length from the junction's voxel to the ending plus the ending's
 *   distance to the background (the skeleton stops about a limb radius
 *   short of the limb's end), is shorter than k x the junction's distance
 *   to the background (the largest over its voxels: the radius of the body
 *   the branch leaves) is a bump of the hull, not a limb: a ripple of a
 *   noisy depth surface, a lump of a visual hull. It is removed, the
 *   junction merged away when it is left with two edges, and the test run
 *   again, the branch shortest against its junction first, until no branch
 *   is one. A junction keeps at least two branches, so a tree never loses
 *   all its limbs to the rule. `bumps_pruned` counts them. Limb tips are
 *   found before the rule runs (below), so a tree keeps its tips with or
 *   without its bumps. A short branch may also be a real limb's stub (an
 *   arm along the body): buildTreeAlternatives gives the tree with its
 *   bumps too, and the frame pipeline keeps only the labels both agree on.
 *   What k is and why: docs/ALGORITHMS.md section 3.
 * - Limb tips (with a hull): for every ending vertex that is not an anchor,
 *   the limb's end is the part of the hull nearest (breadth-first through the
 *   hull, 26-connected, from every skeleton voxel at once) to the last k
 *   voxels of its branch, k = max(`tip_direction_voxels`, the distance to
 *   the background at the ending point). Distances through that part
 *   (Dijkstra, steps to the 98 primitive offsets of the 5x5x5 cube) from the branch point
 *   k voxels back give its cap, the voxels within `tip_band_geodesic` of the
 *   farthest, and its cross-section `tip_direction_voxels` before that, whose
 *   centroid lies on the limb's axis however the limb bends at its end (a
 *   foot at a right angle to its shin, too short to grow a skeleton branch,
 *   ends at the toe, not under the heel). From that centroid, in the mean
 *   direction u of the cap voxels whose distance from it is within
 *   `tip_band` voxels of the farthest one (the apex of the cap; less
 *   sensitive to the lattice than one voxel), the tip is on that ray at the
 *   cap's extent along u plus half a voxel (the surface lies between the
 *   last centre inside and the first outside). A limb end too short for a
 *   cross-section is seen the same way from the branch point k voxels back.
 *   An ending made by a cycle cut (`TreeVertex::cut`) is where a limb
 *   touched the body: the hull past it may be that body, so its tip is kept
 *   within 2 x its distance to the background (`tip_capped` when it had to
 *   be; docs/ALGORITHMS.md section 7).
 *   Measured on synthetic subjects (exact solids, grids 64 and 100, 48
 *   poses each; test_graph_synthetic runs 24 of them): humans 0.42 voxel
 *   from the true limb end on average, 7 of 480 tips beyond one voxel, 1.27
 *   at worst (the top of a tilted, nearly round head, off across the head's
 *   axis; a foot two voxels thick at grid 64); hands 0.37 (none beyond one
 *   voxel, 0.95 at worst); quadrupeds 0.37 (1 of 576, 1.21); the skeleton
 *   end is 2.5-7.5 voxels away.
 *   Without a hull the tip is the skeleton end itself.
 * - Radii (with a hull; without one they stay 0, unknown): every edge of the
 *   returned tree, including the halves of a cut cycle and the edges of
 *   every tree of buildTreeAlternatives, gets the Euclidean distance from
 *   the centre of each voxel of its run to the centre of the nearest
 *   background voxel of the hull (outside the hull's grid counts as
 *   background), times the voxel size. The run's voxels are those strictly
 *   between its two vertex voxels (the linking voxels, and for an edge made
 *   by merging a vertex away, that vertex's voxels on the run); an edge
 *   whose two vertex voxels touch directly uses those two voxels. Vertex
 *   voxels are left out because a junction sits inside the thicker body
 *   part its branches leave. `radius` is the mean over those n voxels,
 *   `radius_a` (`radius_b`) the mean over the k = max(1, floor(n / 3)) of
 *   them nearest vertex a (b); for n < 3 the k voxels are the first and
 *   the last one. A limb's radius near its junction includes where the run
 *   crosses the body it leaves, so it is larger than the limb's own radius
 *   there. On a voxelised cylinder of radius r (voxel centres within r of
 *   its axis) the radius is a little above r (the nearest background centre
 *   lies beyond r; 4.12 voxels for r = 4 on an axis-aligned one).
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
 * before its bumps were pruned, in the same order (the same tree when
 * `bumps_pruned` is 0): a caller can check that a labelling does not hang
 * on what the rule removed.
 *
 * Why: where a hand rests on the hip the visual hull is thin all along the
 * arm, and whether the arm stays whole on the shoulder (cut at the hand) or
 * hangs from the hip (cut at the shoulder) is not decided by thickness
 * alone; a model tree decides it at once. */
std::vector<SkeletonTree> buildTreeAlternatives(const VoxelGrid& skeleton,
                                                const TreeOptions& options, int max_trees = 9,
                                                std::vector<SkeletonTree>* with_bumps = nullptr);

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
