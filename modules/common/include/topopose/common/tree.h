/** \file tree.h
 * \brief The data tree extracted from a skeleton (ALGORITHMS.md section 3),
 * shared by the graph stage that builds it, the matching stage that aligns
 * it and the io module that reads and writes it (the "tree" object of
 * FORMATS.md section 3).
 */
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace topopose {

/** \brief What a tree vertex stands for. */
enum class VertexKind {
  Ending,    ///< a skeleton ending point (an extremity, or an anchor on the border)
  Junction,  ///< a 26-connected cluster of intersection points (position: its mean)
  Isolated,  ///< the single voxel of a one-vertex tree
  Linking    ///< a point on a run of linking points (only where a cycle was cut)
};

/** \brief "ending", "junction", "isolated", "linking". */
const char* toString(VertexKind kind);
/** \brief Inverse of toString; nothing for an unknown name. */
std::optional<VertexKind> vertexKindFromString(const std::string& name);

/** \brief A vertex of the data tree: a skeleton ending or junction, in world
 * coordinates. */
struct TreeVertex {
  int id = 0;  ///< index in SkeletonTree::vertices
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world position of the skeleton vertex
  VertexKind kind = VertexKind::Ending;  ///< what the vertex stands for
  bool anchor = false;  ///< a border anchor (incomplete models): its edge is infinite
  /** \brief Limb tip on the hull for an ending vertex (where the extremity
   * really is, about a limb radius beyond the skeleton end). */
  std::optional<Eigen::Vector3d> tip;
  /** \brief An ending made by cutting a cycle of the skeleton: where a limb
   * touched the body (its tip is uncertain: graph module). */
  bool cut = false;
  /** \brief A cut end whose hull reaches farther than its tip was kept
   * (within two radii of the end): where the limb really ends is unknown. */
  bool tip_capped = false;
};

/** \brief An edge of the data tree: a run of skeleton linking voxels between
 * two vertices. */
struct TreeEdge {
  int a = 0;  ///< first vertex id
  int b = 0;  ///< second vertex id
  double weight = 0.0;    ///< length in world units (see the graph module for the rule)
  bool infinite = false;  ///< an edge to a border anchor
  /** \brief Hull radius along the edge (distance to the background at its
   * skeleton voxels, world units): the mean over the whole run, and the
   * mean near each end (0: unknown, e.g. a tree read from a file without
   * radii). It tells limbs of similar length apart (head from tail, arms
   * from legs). */
  double radius = 0.0;
  double radius_a = 0.0;  ///< near vertex a
  double radius_b = 0.0;  ///< near vertex b
};

/** \brief True when `edges` (vertex index pairs) join all of `vertex_count`
 * vertices without a cycle (and every index is in range). */
bool edgesFormTree(std::size_t vertex_count, const std::vector<std::pair<int, int>>& edges);

/** \brief An edge-weighted free tree with 3D positions on its vertices.
 * Vertex ids are 0..n-1 and equal to their index in `vertices`. */
struct SkeletonTree {
  std::vector<TreeVertex> vertices;  ///< the vertices, id = index
  std::vector<TreeEdge> edges;  ///< the edges (vertex index pairs with weights)
  int cycles_broken = 0;                     ///< cycles cut to get a tree
  std::vector<Eigen::Vector3d> cycle_cuts;   ///< where each cycle was cut
  int bumps_pruned = 0;                      ///< short branches removed as bumps of the hull
  bool has_cycle = false;                    ///< the skeleton had a cycle left uncut

  /** \brief Neighbour lists (vertex index -> incident edge indices). */
  std::vector<std::vector<int>> incidentEdges() const;
  /** \brief True when the edges connect all vertices without a cycle. */
  bool isTree() const;
};

}  // namespace topopose
