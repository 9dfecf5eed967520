#include "topopose/pipeline/grid_fit.h"

#include "topopose/graph/skeleton_graph.h"
#include "topopose/hull/postprocess.h"
#include "topopose/matching/homeomorphic_alignment.h"
#include "topopose/thinning/thinning.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace topopose::pipeline {

std::optional<double> endLimbRadius(const SkeletonTree& tree, double voxel_size) {
  // A tree too large to align is a comb of noise branches (a scan's rough
  // surface at too fine a grid): its ends are not the subject's limbs.
  if (tree.vertices.size() > static_cast<std::size_t>(matching::AlignmentLimits{}.max_data_vertices))
    return std::nullopt;
  std::vector<int> degree(tree.vertices.size(), 0);
  for (const TreeEdge& e : tree.edges) {
    if (e.a < 0 || e.b < 0 || static_cast<std::size_t>(std::max(e.a, e.b)) >= degree.size())
      return std::nullopt;
    ++degree[static_cast<std::size_t>(e.a)];
    ++degree[static_cast<std::size_t>(e.b)];
  }
  std::vector<double> radii;
  for (const TreeEdge& e : tree.edges)
    if (!e.infinite && e.radius > 0 && e.weight > 4 * voxel_size &&
        (degree[static_cast<std::size_t>(e.a)] == 1 || degree[static_cast<std::size_t>(e.b)] == 1))
      radii.push_back(e.radius);
  if (radii.empty()) return std::nullopt;
  const auto mid = radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2);
  std::nth_element(radii.begin(), mid, radii.end());
  return *mid;
}

int fittedGrid(int grid, double radius_voxels) {
  if (!(radius_voxels > 0) || (radius_voxels >= kThinLimbs && radius_voxels <= kThickLimbs))
    return grid;
  const double n = std::ceil(grid * kLimbRadiusVoxels / radius_voxels);
  return static_cast<int>(std::clamp(n, static_cast<double>(VoxelGrid::kMinGridSize),
                                     static_cast<double>(kMaxFittedGrid)));
}

GridFit fitHullGrid(VoxelGrid hull, int grid, bool incomplete) {
  GridFit fit;
  fit.first_grid = fit.grid = grid;
  const double voxel = hull.voxelSize();
  hull::PostprocessOptions post;
  post.closing = 1;
  post.incomplete = incomplete;
  const hull::HullReport report = hull::postprocessHull(hull, post);
  if (report.empty) return fit;
  thinning::ThinningOptions thin;
  thin.anchors = report.anchors;
  thin.selection = thinning::SelectionRule::MaxDistance;
  const VoxelGrid skeleton = thinning::skeletonize(hull, thin);
  graph::TreeOptions options;
  options.hull = &hull;
  options.anchors = report.anchors;
  const std::optional<double> r = endLimbRadius(graph::buildTree(skeleton, options), voxel);
  if (!r) return fit;
  fit.limb_radius = *r / voxel;
  fit.grid = fittedGrid(grid, *fit.limb_radius);
  return fit;
}

}  // namespace topopose::pipeline
