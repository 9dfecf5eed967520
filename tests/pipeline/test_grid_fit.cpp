// pipeline/grid_fit.h (`--grid auto`): the end limbs' radius of a tree, on
// exact small trees; the fitted grid's arithmetic; and on a voxelised star
// with limbs of known radius, the radius read and the grid it gets.
#include "topopose/pipeline/grid_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace {

using namespace topopose;

TreeVertex vertex(int id, const Eigen::Vector3d& at, VertexKind kind) {
  TreeVertex v;
  v.id = id;
  v.position = at;
  v.kind = kind;
  return v;
}

// A tree: vertex 0 a junction, edges to endings 1..n with the given
// (length, radius), and one edge to a border anchor.
SkeletonTree star(const std::vector<std::pair<double, double>>& limbs) {
  SkeletonTree t;
  t.vertices.push_back(vertex(0, Eigen::Vector3d::Zero(), VertexKind::Junction));
  for (const auto& [length, radius] : limbs) {
    const int id = static_cast<int>(t.vertices.size());
    t.vertices.push_back(vertex(id, Eigen::Vector3d(length, 0, 0), VertexKind::Ending));
    TreeEdge e;
    e.a = 0;
    e.b = id;
    e.weight = length;
    e.radius = radius;
    t.edges.push_back(e);
  }
  return t;
}

// The solid `inside` voxelised in [0, 2]^3 at n voxels along a side.
VoxelGrid voxelise(const std::function<bool(const Eigen::Vector3d&)>& inside, int n) {
  VoxelGrid g = VoxelGrid::fromBox(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 2, 2), n);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (inside(g.toWorld(i))) g.set(g.coords(i), 1);
  return g;
}

// A ball of radius 0.2 at the centre with six limbs of radius r, 0.8 long
// from the centre, along the axes.
std::function<bool(const Eigen::Vector3d&)> starSolid(double r) {
  return [r](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - Eigen::Vector3d(1, 1, 1);
    if (q.norm() < 0.2) return true;
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d across = q;
      across[axis] = 0;
      if (std::abs(q[axis]) < 0.8 && across.norm() < r) return true;
    }
    return false;
  };
}

}  // namespace

TEST(GridFit, TheEndLimbsRadiusIsTheMedianOfTheLongEnoughEndEdges) {
  // Voxel 0.01: edges of 0.04 or less are too short to be limbs.
  EXPECT_EQ(pipeline::endLimbRadius(star({{0.5, 0.03}, {0.4, 0.05}, {0.3, 0.04}}), 0.01), 0.04);
  EXPECT_EQ(pipeline::endLimbRadius(star({{0.5, 0.03}, {0.04, 0.09}, {0.3, 0.04}}), 0.01), 0.04);
  SkeletonTree t = star({{0.5, 0.03}, {0.3, 0.04}});
  t.edges[1].infinite = true;  // a limb leaving the volume is not an end limb
  EXPECT_EQ(pipeline::endLimbRadius(t, 0.01), 0.03);
  // An edge between two junctions is not an end limb.
  SkeletonTree chain = star({{0.5, 0.03}});
  chain.vertices.push_back(vertex(2, Eigen::Vector3d(0, 1, 0), VertexKind::Junction));
  chain.vertices.push_back(vertex(3, Eigen::Vector3d(0, 2, 0), VertexKind::Ending));
  chain.vertices.push_back(vertex(4, Eigen::Vector3d(0, 3, 0), VertexKind::Ending));
  chain.edges.push_back({0, 2, 1.0, false, 0.2});
  chain.edges.push_back({2, 3, 1.0, false, 0.05});
  chain.edges.push_back({2, 4, 1.0, false, 0.07});
  EXPECT_EQ(pipeline::endLimbRadius(chain, 0.01), 0.05);  // of 0.03, 0.05, 0.07
  // A tree too large to align (more than 40 vertices) is noise: not measured.
  std::vector<std::pair<double, double>> comb(39, {0.5, 0.01});
  EXPECT_EQ(pipeline::endLimbRadius(star(comb), 0.001), 0.01);  // 40 vertices
  comb.emplace_back(0.5, 0.01);
  EXPECT_FALSE(pipeline::endLimbRadius(star(comb), 0.001));  // 41
  // No radius, no edge long enough, no edge: nothing to measure.
  EXPECT_FALSE(pipeline::endLimbRadius(star({{0.5, 0.0}}), 0.01));
  EXPECT_FALSE(pipeline::endLimbRadius(star({{0.03, 0.05}}), 0.01));
  EXPECT_FALSE(pipeline::endLimbRadius(SkeletonTree{}, 0.01));
}

TEST(GridFit, OnlyLimbsTooThinOrTooThickChangeTheGrid) {
  EXPECT_EQ(pipeline::fittedGrid(100, 2.2), 100);
  EXPECT_EQ(pipeline::fittedGrid(100, pipeline::kThinLimbs), 100);
  EXPECT_EQ(pipeline::fittedGrid(100, pipeline::kThickLimbs), 100);
  EXPECT_EQ(pipeline::fittedGrid(100, 1.1), 200);  // a volume twice the subject's size
  EXPECT_EQ(pipeline::fittedGrid(100, 4.4), 50);
  EXPECT_EQ(pipeline::fittedGrid(100, 1.3), 170);  // 169.2, rounded up
  EXPECT_EQ(pipeline::fittedGrid(100, 0.5), pipeline::kMaxFittedGrid);
  EXPECT_EQ(pipeline::fittedGrid(10, 8.0), VoxelGrid::kMinGridSize);
  EXPECT_EQ(pipeline::fittedGrid(100, 0.0), 100);  // nothing measured
}

TEST(GridFit, AStarsLimbsAreReadAndTheGridFitsThem) {
  // Limbs of radius 0.05: 2.5 voxels at grid 100 (voxel 0.02), kept; 1.2 at
  // grid 48, made finer; 5 at grid 200, made coarser.
  for (int n : {48, 100, 200}) {
    const pipeline::GridFit fit = pipeline::fitHullGrid(voxelise(starSolid(0.05), n), n, false);
    ASSERT_TRUE(fit.limb_radius) << n;
    const double voxel = 2.0 / n;
    // The mean distance to the background along the limb's skeleton: the
    // radius, a little more for the ball's share of the run and half a voxel
    // of digitisation.
    EXPECT_GT(*fit.limb_radius * voxel, 0.05) << n;
    EXPECT_LT(*fit.limb_radius * voxel, 1.25 * 0.05 + 0.5 * voxel) << n;
    EXPECT_EQ(fit.first_grid, n);
    EXPECT_EQ(fit.grid, pipeline::fittedGrid(n, *fit.limb_radius)) << n;
  }
  EXPECT_EQ(pipeline::fitHullGrid(voxelise(starSolid(0.05), 100), 100, false).grid, 100);
  EXPECT_GT(pipeline::fitHullGrid(voxelise(starSolid(0.05), 48), 48, false).grid, 72);
  EXPECT_LT(pipeline::fitHullGrid(voxelise(starSolid(0.05), 200), 200, false).grid, 150);
  // Nothing to thin: the grid is kept.
  const pipeline::GridFit none =
      pipeline::fitHullGrid(voxelise([](const Eigen::Vector3d&) { return false; }, 40), 40, false);
  EXPECT_FALSE(none.limb_radius);
  EXPECT_EQ(none.grid, 40);
}
