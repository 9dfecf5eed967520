// Hand-made skeletons with known trees: voxel kinds, vertices (a junction
// cluster is one vertex), weights by the documented rule, loops, anchors,
// cycle breaking at the thinnest point, limb tips, and the PCL wrapper.
#include "topopose/graph/skeleton_graph.h"
#include "topopose/graph/skeleton_graph_estimation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using topopose::SkeletonTree;
using topopose::TreeVertex;
using topopose::VertexKind;
using topopose::VoxelGrid;
using namespace topopose::graph;
using V3i = Eigen::Vector3i;
using V3d = Eigen::Vector3d;

constexpr double kS = 0.5;  // voxel size of the hand-made grids

VoxelGrid grid(int n = 48) { return VoxelGrid(V3i::Constant(n), V3d(1.0, -2.0, 0.5), kS); }

// A 26-connected digital segment from a to b (both included).
void drawLine(VoxelGrid& g, const V3i& a, const V3i& b) {
  const int n = (b - a).cwiseAbs().maxCoeff();
  for (int i = 0; i <= n; ++i) {
    const V3d p = a.cast<double>() + (n ? double(i) / n : 0.0) * (b - a).cast<double>();
    g.set(V3i(int(std::lround(p.x())), int(std::lround(p.y())), int(std::lround(p.z()))), 1);
  }
}

// Voxels within radius r of the segment a-b.
void drawCapsule(VoxelGrid& g, const V3d& a, const V3d& b, double r) {
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const V3d p(x, y, z);
        const V3d ab = b - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        if ((a + t * ab - p).norm() <= r) g.set(x, y, z, 1);
      }
}

int countKind(const SkeletonTree& t, VertexKind k) {
  return int(std::count_if(t.vertices.begin(), t.vertices.end(),
                           [k](const TreeVertex& v) { return v.kind == k; }));
}

std::vector<double> sortedWeights(const SkeletonTree& t) {
  std::vector<double> w;
  for (const auto& e : t.edges) w.push_back(e.weight);
  std::sort(w.begin(), w.end());
  return w;
}

double totalWeight(const SkeletonTree& t) {
  double s = 0;
  for (const auto& e : t.edges) s += e.weight;
  return s;
}

V3d world(const VoxelGrid& g, const V3i& v) { return g.toWorld(v); }

TEST(ClassifySkeleton, KindsByNeighbourCount) {
  VoxelGrid g = grid(16);
  drawLine(g, V3i(2, 5, 5), V3i(8, 5, 5));   // a line...
  drawLine(g, V3i(5, 6, 5), V3i(5, 10, 5));  // ... with a branch up from its middle
  g.set(12, 12, 12, 1);                      // and an isolated voxel
  const auto k = classifySkeleton(g);
  EXPECT_EQ(k[g.index(2, 5, 5)], VoxelKind::Ending);
  EXPECT_EQ(k[g.index(8, 5, 5)], VoxelKind::Ending);
  EXPECT_EQ(k[g.index(5, 10, 5)], VoxelKind::Ending);
  EXPECT_EQ(k[g.index(3, 5, 5)], VoxelKind::Linking);
  EXPECT_EQ(k[g.index(5, 8, 5)], VoxelKind::Linking);
  EXPECT_EQ(k[g.index(5, 5, 5)], VoxelKind::Intersection);  // (4,5) (6,5) (5,6)
  EXPECT_EQ(k[g.index(4, 5, 5)], VoxelKind::Intersection);  // (3,5) (5,5) (5,6)
  EXPECT_EQ(k[g.index(5, 6, 5)], VoxelKind::Intersection);  // (4,5) (5,5) (6,5) (5,7)
  EXPECT_EQ(k[g.index(12, 12, 12)], VoxelKind::Isolated);
  EXPECT_EQ(k[g.index(0, 0, 0)], VoxelKind::Empty);
  EXPECT_EQ(countNeighbours26(g, V3i(5, 6, 5)), 4);
  EXPECT_STREQ(toString(VoxelKind::Intersection), "intersection");
}

TEST(BuildTree, EmptySkeletonGivesEmptyTree) {
  const SkeletonTree t = buildTree(grid(8));
  EXPECT_TRUE(t.vertices.empty());
  EXPECT_TRUE(t.edges.empty());
  EXPECT_FALSE(t.has_cycle);
}

TEST(BuildTree, IsolatedVoxelIsAOneVertexTree) {
  VoxelGrid g = grid(8);
  g.set(3, 4, 5, 1);
  const SkeletonTree t = buildTree(g);
  ASSERT_EQ(t.vertices.size(), 1u);
  EXPECT_EQ(t.vertices[0].kind, VertexKind::Isolated);
  EXPECT_TRUE(t.vertices[0].position.isApprox(world(g, V3i(3, 4, 5))));
  EXPECT_TRUE(t.edges.empty());
  EXPECT_TRUE(t.isTree());
}

TEST(BuildTree, StraightLineIsOneEdgeOfItsLengthPlusOneVoxelPerEnd) {
  VoxelGrid g = grid(16);
  drawLine(g, V3i(2, 3, 4), V3i(11, 3, 4));  // 10 voxels, 9 steps
  const SkeletonTree t = buildTree(g);
  ASSERT_EQ(t.vertices.size(), 2u);
  ASSERT_EQ(t.edges.size(), 1u);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 2);
  EXPECT_NEAR(t.edges[0].weight, kS * (9 + 2), 1e-12);
  EXPECT_FALSE(t.edges[0].infinite);
  EXPECT_TRUE(t.isTree());
  EXPECT_EQ(t.cycles_broken, 0);
  // Without a hull the tip is the skeleton end itself; no cycle was cut.
  for (const auto& v : t.vertices) {
    ASSERT_TRUE(v.tip.has_value());
    EXPECT_TRUE(v.tip->isApprox(v.position));
    EXPECT_FALSE(v.cut);
  }
}

TEST(BuildTree, DiagonalStepsCountSqrt2AndSqrt3) {
  VoxelGrid g = grid(16);
  const std::vector<V3i> path = {{2, 2, 2}, {3, 3, 2}, {4, 4, 3}, {5, 4, 3}, {6, 5, 4}};
  for (const auto& p : path) g.set(p, 1);
  const SkeletonTree t = buildTree(g);
  ASSERT_EQ(t.edges.size(), 1u);
  const double len = std::sqrt(2.0) + std::sqrt(3.0) + 1.0 + std::sqrt(3.0);
  EXPECT_NEAR(t.edges[0].weight, kS * (len + 2), 1e-12);
}

TEST(BuildTree, TwoAdjacentVoxelsAreTwoEndingsAndOneEdge) {
  VoxelGrid g = grid(8);
  g.set(2, 2, 2, 1);
  g.set(3, 3, 3, 1);
  const SkeletonTree t = buildTree(g);
  ASSERT_EQ(t.vertices.size(), 2u);
  ASSERT_EQ(t.edges.size(), 1u);
  EXPECT_NEAR(t.edges[0].weight, kS * (std::sqrt(3.0) + 2), 1e-12);
}

TEST(BuildTree, JunctionClusterOfSeveralVoxelsIsOneVertexAtItsMean) {
  // A T: the line y = 10, x = 5..15 and a branch x = 10, y = 11..16. The
  // intersection points are (9,10) (10,10) (11,10) (10,11): one cluster.
  VoxelGrid g = grid(24);
  drawLine(g, V3i(5, 10, 7), V3i(15, 10, 7));
  drawLine(g, V3i(10, 11, 7), V3i(10, 16, 7));
  const SkeletonTree t = buildTree(g);
  ASSERT_EQ(t.vertices.size(), 4u);
  ASSERT_EQ(t.edges.size(), 3u);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 3);
  ASSERT_EQ(countKind(t, VertexKind::Junction), 1);
  const auto j = std::find_if(t.vertices.begin(), t.vertices.end(),
                              [](const TreeVertex& v) { return v.kind == VertexKind::Junction; });
  const V3d mean = (world(g, {9, 10, 7}) + world(g, {10, 10, 7}) + world(g, {11, 10, 7}) +
                    world(g, {10, 11, 7})) / 4.0;
  EXPECT_TRUE(j->position.isApprox(mean, 1e-12));
  EXPECT_FALSE(j->tip.has_value());
  // Runs measured from the cluster voxel they leave: (9,10)->(5,10) 4 steps,
  // (11,10)->(15,10) 4, (10,11)->(10,16) 5; +1 voxel for each ending.
  const std::vector<double> expected = {kS * 5, kS * 5, kS * 6};
  const auto w = sortedWeights(t);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(w[i], expected[i], 1e-12);
  EXPECT_TRUE(t.isTree());
}

TEST(BuildTree, StarWithAShortArmHasAnEdgeWithoutLinkingVoxels) {
  // Four diagonal arms in a plane from one intersection voxel; one of them is
  // a single voxel, an ending touching the junction directly.
  VoxelGrid g = grid(24);
  const V3i c(12, 12, 12);
  drawLine(g, c, c + 6 * V3i(1, 1, 0));
  drawLine(g, c, c + 5 * V3i(-1, 1, 0));
  drawLine(g, c, c + 4 * V3i(1, -1, 0));
  g.set(c + V3i(-1, -1, 0), 1);
  const SkeletonTree t = buildTree(g);
  ASSERT_EQ(t.vertices.size(), 5u);
  ASSERT_EQ(t.edges.size(), 4u);
  EXPECT_EQ(countKind(t, VertexKind::Junction), 1);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 4);
  const double r2 = std::sqrt(2.0);
  const std::vector<double> expected = {kS * (r2 + 1), kS * (4 * r2 + 1), kS * (5 * r2 + 1),
                                        kS * (6 * r2 + 1)};
  const auto w = sortedWeights(t);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(w[i], expected[i], 1e-12);
}

TEST(BuildTree, SixArmStarAndItsRotationGiveTheSameTree) {
  VoxelGrid g = grid(32), r = grid(32);
  const V3i c(15, 15, 15);
  const std::vector<V3i> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  // Arms of length 5..10, with a bend so the star has no symmetry.
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const V3i a = c + 2 * dirs[i];
    drawLine(g, c, a);
    drawLine(g, a, a + int(3 + i) * dirs[i] + V3i(0, 0, 0) + 2 * dirs[(i + 2) % 6]);
  }
  // r: g rotated by 90 degrees about z, (x, y) -> (-y, x) around the centre.
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) {
      const V3i p = g.coords(i) - c;
      r.set(c + V3i(-p.y(), p.x(), p.z()), 1);
    }
  const SkeletonTree a = buildTree(g), b = buildTree(r);
  EXPECT_TRUE(a.isTree());
  EXPECT_EQ(a.vertices.size(), b.vertices.size());
  EXPECT_EQ(countKind(a, VertexKind::Ending), countKind(b, VertexKind::Ending));
  EXPECT_EQ(countKind(a, VertexKind::Ending), 6);
  const auto wa = sortedWeights(a), wb = sortedWeights(b);
  ASSERT_EQ(wa.size(), wb.size());
  for (std::size_t i = 0; i < wa.size(); ++i) EXPECT_NEAR(wa[i], wb[i], 1e-12);
}

TEST(BuildTree, OnlyTheLargestComponentIsUsed) {
  VoxelGrid g = grid(24);
  drawLine(g, V3i(2, 2, 2), V3i(20, 2, 2));
  drawLine(g, V3i(2, 10, 2), V3i(6, 10, 2));
  g.set(15, 15, 15, 1);
  const SkeletonTree t = buildTree(g);
  ASSERT_EQ(t.edges.size(), 1u);
  EXPECT_NEAR(t.edges[0].weight, kS * (18 + 2), 1e-12);
}

// A thin square ring of side n in the plane z = c.z(), corner c, without its
// four corner voxels (a corner voxel would give its two neighbours a third
// neighbour each: a thinned curve has none). 4(n-1) voxels, length 4(n-2) + 4 sqrt 2.
void drawRing(VoxelGrid& g, const V3i& c, int n) {
  drawLine(g, c + V3i(1, 0, 0), c + V3i(n - 1, 0, 0));
  drawLine(g, c + V3i(n, 1, 0), c + V3i(n, n - 1, 0));
  drawLine(g, c + V3i(n - 1, n, 0), c + V3i(1, n, 0));
  drawLine(g, c + V3i(0, n - 1, 0), c + V3i(0, 1, 0));
}

TEST(BuildTree, ClosedCurveIsACycle) {
  VoxelGrid g = grid(24);
  drawRing(g, V3i(4, 4, 8), 12);
  TreeOptions o;
  o.on_cycle = CyclePolicy::Abort;
  const SkeletonTree t = buildTree(g, o);
  EXPECT_TRUE(t.has_cycle);
  EXPECT_FALSE(t.isTree());
  // One vertex on the curve, and one more in the middle of the loop: two
  // parallel edges (no edge from a vertex to itself).
  ASSERT_EQ(t.vertices.size(), 2u);
  EXPECT_EQ(countKind(t, VertexKind::Linking), 2);
  ASSERT_EQ(t.edges.size(), 2u);
  for (const auto& e : t.edges) EXPECT_NE(e.a, e.b);
  EXPECT_EQ(std::min(t.edges[0].a, t.edges[0].b), std::min(t.edges[1].a, t.edges[1].b));
  EXPECT_NEAR(totalWeight(t), kS * (40 + 4 * std::sqrt(2.0)), 1e-12);  // 44 steps round
  EXPECT_EQ(t.cycles_broken, 0);
}

TEST(BuildTree, BrokenClosedCurveIsALineOneVoxelShorter) {
  VoxelGrid g = grid(24);
  drawRing(g, V3i(4, 4, 8), 12);
  const SkeletonTree t = buildTree(g);  // default: break, no hull: cut in the middle
  EXPECT_FALSE(t.has_cycle);
  EXPECT_TRUE(t.isTree());
  EXPECT_EQ(t.cycles_broken, 1);
  ASSERT_EQ(t.cycle_cuts.size(), 1u);
  ASSERT_EQ(t.vertices.size(), 2u);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 2);
  ASSERT_EQ(t.edges.size(), 1u);
  // The ring less the two steps around the cut voxel (each 1 or sqrt 2), + 1
  // voxel per ending.
  const double ring = 40 + 4 * std::sqrt(2.0);
  EXPECT_GE(t.edges[0].weight, kS * (ring - 2 * std::sqrt(2.0) + 2) - 1e-12);
  EXPECT_LE(t.edges[0].weight, kS * (ring - 2 + 2) + 1e-12);
  // The two new ends are next to the cut, on either side of it, and say so.
  for (const auto& v : t.vertices) {
    EXPECT_TRUE(v.cut);
    EXPECT_GE((v.position - t.cycle_cuts[0]).norm(), kS - 1e-12);
    EXPECT_LE((v.position - t.cycle_cuts[0]).norm(), std::sqrt(2.0) * kS + 1e-12);
  }
}

TEST(BuildTree, TinyTriangleIsNotACycle) {
  VoxelGrid g = grid(8);
  g.set(2, 2, 2, 1);
  g.set(3, 2, 2, 1);
  g.set(2, 3, 2, 1);
  TreeOptions o;
  o.on_cycle = CyclePolicy::Abort;
  const SkeletonTree t = buildTree(g, o);
  EXPECT_FALSE(t.has_cycle);
  EXPECT_TRUE(t.isTree());
  EXPECT_EQ(t.vertices.size(), 1u);
}

// A ring with a tail: the junction where they meet, a loop edge, a tail.
VoxelGrid lollipop() {
  VoxelGrid g = grid(32);
  drawRing(g, V3i(4, 4, 8), 12);
  drawLine(g, V3i(16, 10, 8), V3i(28, 10, 8));
  return g;
}

TEST(BuildTree, LoopWithATailIsReportedWithAbort) {
  TreeOptions o;
  o.on_cycle = CyclePolicy::Abort;
  const SkeletonTree t = buildTree(lollipop(), o);
  EXPECT_TRUE(t.has_cycle);
  EXPECT_FALSE(t.isTree());
  EXPECT_EQ(countKind(t, VertexKind::Junction), 1);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 1);
  EXPECT_EQ(countKind(t, VertexKind::Linking), 1);  // splits the loop
  EXPECT_EQ(t.edges.size(), 3u);
  for (const auto& e : t.edges) EXPECT_NE(e.a, e.b);
}

TEST(BuildTree, LoopWithATailBrokenIsAThreeEndedStar) {
  const SkeletonTree t = buildTree(lollipop());
  EXPECT_FALSE(t.has_cycle);
  EXPECT_TRUE(t.isTree());
  EXPECT_EQ(t.cycles_broken, 1);
  EXPECT_EQ(countKind(t, VertexKind::Junction), 1);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 3);
  // Without a hull the loop is cut in its middle: the point of the ring
  // opposite the junction (the ring side x = 4, around y = 10).
  ASSERT_EQ(t.cycle_cuts.size(), 1u);
  const VoxelGrid g = lollipop();
  EXPECT_LE((t.cycle_cuts[0] - world(g, V3i(4, 10, 8))).norm(), 1.5 * kS);
}

TEST(BuildTree, ThetaGraphHasTwoCyclesAndBothAreBroken) {
  // Two junctions joined by three runs of different lengths.
  VoxelGrid g = grid(32);
  drawLine(g, V3i(4, 12, 8), V3i(24, 12, 8));   // the middle run (with tails)
  drawLine(g, V3i(8, 12, 8), V3i(8, 4, 8));
  drawLine(g, V3i(8, 4, 8), V3i(20, 4, 8));
  drawLine(g, V3i(20, 4, 8), V3i(20, 12, 8));
  drawLine(g, V3i(8, 12, 8), V3i(8, 24, 8));
  drawLine(g, V3i(8, 24, 8), V3i(20, 24, 8));
  drawLine(g, V3i(20, 24, 8), V3i(20, 12, 8));
  TreeOptions o;
  o.on_cycle = CyclePolicy::Abort;
  const SkeletonTree cyc = buildTree(g, o);
  EXPECT_TRUE(cyc.has_cycle);
  EXPECT_EQ(int(cyc.edges.size()) - int(cyc.vertices.size()) + 1, 2);
  const SkeletonTree t = buildTree(g);
  EXPECT_TRUE(t.isTree());
  EXPECT_EQ(t.cycles_broken, 2);
  EXPECT_EQ(t.cycle_cuts.size(), 2u);
  // Without a hull the two longest runs (the outer ones, 28 and 36 voxels) are
  // cut: the middle run stays whole between the two junctions.
  EXPECT_EQ(countKind(t, VertexKind::Junction), 2);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 6);
}

TEST(BuildTree, AnchorVertexHasAnInfiniteEdgeAndNoTip) {
  VoxelGrid g = grid(24);
  drawLine(g, V3i(2, 10, 10), V3i(12, 10, 10));
  drawLine(g, V3i(12, 10, 10), V3i(20, 18, 10));
  drawLine(g, V3i(12, 10, 10), V3i(20, 2, 10));
  TreeOptions o;
  o.anchors = {V3i(2, 10, 10), V3i(0, 0, 0) /* not a skeleton voxel: ignored */};
  const SkeletonTree t = buildTree(g, o);
  ASSERT_EQ(t.vertices.size(), 4u);
  int anchors = 0, infinite = 0;
  for (const auto& v : t.vertices)
    if (v.anchor) {
      ++anchors;
      EXPECT_TRUE(v.position.isApprox(world(g, V3i(2, 10, 10))));
      EXPECT_FALSE(v.tip.has_value());
    }
  for (const auto& e : t.edges) {
    if (e.infinite) {
      ++infinite;
      EXPECT_TRUE(t.vertices[std::size_t(e.a)].anchor || t.vertices[std::size_t(e.b)].anchor);
    }
  }
  EXPECT_EQ(anchors, 1);
  EXPECT_EQ(infinite, 1);
}

TEST(BuildTree, LinkingAnchorSplitsItsRun) {
  VoxelGrid g = grid(24);
  drawLine(g, V3i(2, 10, 10), V3i(20, 10, 10));
  TreeOptions o;
  o.anchors = {V3i(8, 10, 10)};
  const SkeletonTree t = buildTree(g, o);
  ASSERT_EQ(t.vertices.size(), 3u);
  ASSERT_EQ(t.edges.size(), 2u);
  for (const auto& e : t.edges) EXPECT_TRUE(e.infinite);
  const auto w = sortedWeights(t);
  EXPECT_NEAR(w[0], kS * (6 + 1), 1e-12);
  EXPECT_NEAR(w[1], kS * (12 + 1), 1e-12);
}

TEST(LimbTips, TipIsWhereTheBranchLeavesTheHull) {
  // A capsule of radius 4 around the segment (10,20,20)-(34,20,20) and a
  // tilted one; the skeleton is the segment: its ends sit a radius inside.
  for (const V3i& dir : {V3i(1, 0, 0), V3i(1, 1, 0), V3i(1, 1, 1)}) {
    VoxelGrid hull = grid(48), skel = grid(48);
    const V3i a = V3i(12, 12, 12), b = a + 16 * dir;
    drawCapsule(hull, a.cast<double>(), b.cast<double>(), 4.0);
    drawLine(skel, a, b);
    TreeOptions o;
    o.hull = &hull;
    const SkeletonTree t = buildTree(skel, o);
    ASSERT_EQ(t.vertices.size(), 2u);
    const V3d u = dir.cast<double>().normalized();
    const V3d tip_a = hull.toWorld(a) - 4.0 * kS * u, tip_b = hull.toWorld(b) + 4.0 * kS * u;
    for (const auto& v : t.vertices) {
      ASSERT_TRUE(v.tip.has_value());
      const V3d& expect = (v.position - hull.toWorld(a)).norm() < 1e-9 ? tip_a : tip_b;
      EXPECT_LE((*v.tip - expect).norm(), kS) << "direction " << dir.transpose();
    }
  }
}

TEST(LimbTips, HullOnAnotherOriginOfTheSameLattice) {
  VoxelGrid skel = grid(48);
  drawLine(skel, V3i(12, 20, 20), V3i(30, 20, 20));
  VoxelGrid hull(V3i(60, 60, 60), skel.origin() - V3d(3, 4, 5) * kS, kS);
  drawCapsule(hull, V3d(15, 24, 25), V3d(33, 24, 25), 3.0);
  TreeOptions o;
  o.hull = &hull;
  const SkeletonTree t = buildTree(skel, o);
  ASSERT_EQ(t.vertices.size(), 2u);
  for (const auto& v : t.vertices) {
    ASSERT_TRUE(v.tip.has_value());
    EXPECT_NEAR((*v.tip - v.position).norm(), 3.0 * kS, kS);
  }
  VoxelGrid off(V3i(8, 8, 8), skel.origin() + V3d(0.3, 0, 0) * kS, kS);
  o.hull = &off;
  EXPECT_THROW(buildTree(skel, o), std::invalid_argument);
}

TEST(LimbTips, ATipTurnedBackAlongTheLimbIsItsSkeletonEnd) {
  // A limb along x, its skeleton from x = 12 to 30 in a hull of radius 2.
  // Past its end the hull turns at a right angle (a foot, at x = 32 to
  // y = 29); with a sleeve it turns back too, from the foot's end along the
  // limb to x = 12, two voxels of background between them (an arm hanging
  // against the body, fused with it at the hand in a hull of few views).
  auto endTip = [](bool sleeve, double max_turn) {
    VoxelGrid hull = grid(48), skel = grid(48);
    drawLine(skel, V3i(12, 20, 20), V3i(30, 20, 20));
    drawCapsule(hull, V3d(12, 20, 20), V3d(30, 20, 20), 2.0);
    drawCapsule(hull, V3d(32, 20, 20), V3d(32, 27, 20), 2.0);
    if (sleeve) drawCapsule(hull, V3d(32, 27, 20), V3d(14, 27, 20), 2.0);
    TreeOptions o;
    o.hull = &hull;
    o.tip_max_turn_degrees = max_turn;
    const SkeletonTree t = buildTree(skel, o);
    EXPECT_EQ(t.vertices.size(), 2u);
    for (const auto& v : t.vertices)
      if ((v.position - hull.toWorld(V3i(30, 20, 20))).norm() < 1e-9) {
        EXPECT_TRUE(v.tip.has_value());
        return std::make_pair(v.position, v.tip.value_or(v.position));
      }
    ADD_FAILURE() << "no ending at x = 30";
    return std::make_pair(V3d(V3d::Zero()), V3d(V3d::Zero()));
  };
  // The foot: its tip is where it ends (x 32, y 29.5), about 80 degrees off
  // the limb, kept.
  const auto [end, foot] = endTip(false, 120.0);
  EXPECT_NEAR((foot - end).y(), 9.5 * kS, kS);
  EXPECT_NEAR((foot - end).x(), 2.0 * kS, kS);
  // The sleeve: the hull farthest from the limb's end is back at x = 12, a
  // turn of about 160 degrees. Found there with the rule off (180); the
  // skeleton's end with it.
  const auto [end_off, back] = endTip(true, 180.0);
  EXPECT_LT((back - end_off).x(), -16.0 * kS);
  const auto [end_on, tip] = endTip(true, 120.0);
  EXPECT_LT((tip - end_on).norm(), 1e-9);
}

// A square ring skeleton in a hull of radius 3 that narrows to radius 1
// within `narrow` voxels of `thin`.
struct NarrowRing {
  VoxelGrid skel = grid(32), hull = grid(32);
  NarrowRing(const V3i& thin, double narrow) {
    drawRing(skel, V3i(4, 4, 12), 16);
    for (std::size_t i = 0; i < skel.size(); ++i) {
      if (!skel[i]) continue;
      const V3d p = skel.coords(i).cast<double>();
      const double r = (p - thin.cast<double>()).norm() <= narrow ? 1.0 : 3.0;
      drawCapsule(hull, p, p + V3d(1e-3, 0, 0), r);
    }
  }
};

// A thick ring whose hull narrows at one place: the cut must be there.
TEST(CycleBreaking, RingIsCutWhereTheHullIsThinnest) {
  for (const V3i& thin : {V3i(10, 4, 12), V3i(20, 16, 12), V3i(4, 9, 12)}) {
    const NarrowRing ring(thin, 2.0);
    const VoxelGrid &skel = ring.skel, &hull = ring.hull;
    TreeOptions o;
    o.hull = &hull;
    const SkeletonTree t = buildTree(skel, o);
    EXPECT_TRUE(t.isTree());
    ASSERT_EQ(t.cycles_broken, 1);
    EXPECT_LE((t.cycle_cuts[0] - skel.toWorld(thin)).norm(), 2.0 * kS) << thin.transpose();
    EXPECT_EQ(countKind(t, VertexKind::Ending), 2);
  }
}

// The other ways to cut: the default tree first, then the cuts at the ends
// and at the thinnest voxel of each thin stretch, each set of cuts once;
// every tree a tree; nothing else without a hull, with Abort, or without a
// cycle; at most max_trees.
TEST(CycleBreaking, AlternativesCutEveryCycleWithinItsThinStretch) {
  const V3i thin(10, 4, 12);
  const NarrowRing ring(thin, 3.0);
  const VoxelGrid &skel = ring.skel, &hull = ring.hull;
  TreeOptions o;
  o.hull = &hull;
  const auto trees = buildTreeAlternatives(skel, o);
  ASSERT_GE(trees.size(), 2u);
  ASSERT_LE(trees.size(), 4u);  // the default and at most three places
  const SkeletonTree t0 = buildTree(skel, o);
  ASSERT_EQ(trees[0].cycle_cuts.size(), 1u);
  EXPECT_LT((trees[0].cycle_cuts[0] - t0.cycle_cuts[0]).norm(), 1e-12);
  for (std::size_t i = 0; i < trees.size(); ++i) {
    EXPECT_TRUE(trees[i].isTree());
    ASSERT_EQ(trees[i].cycles_broken, 1);
    // In the thin stretch (within 3 voxels of the thin point, one more for the lattice).
    EXPECT_LE((trees[i].cycle_cuts[0] - skel.toWorld(thin)).norm(), 4.0 * kS);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GT((trees[i].cycle_cuts[0] - trees[j].cycle_cuts[0]).norm(), 1e-9) << "a cut given twice";
  }
  EXPECT_EQ(buildTreeAlternatives(skel, o, 1).size(), 1u);
  EXPECT_EQ(buildTreeAlternatives(skel, o, 2).size(), 1u);  // 3 places > 2: the default alone
  o.on_cycle = CyclePolicy::Abort;
  EXPECT_EQ(buildTreeAlternatives(skel, o).size(), 1u);
  o.on_cycle = CyclePolicy::Break;
  o.hull = nullptr;
  EXPECT_EQ(buildTreeAlternatives(skel, o).size(), 1u);
  VoxelGrid line = grid(16);
  drawLine(line, V3i(2, 8, 8), V3i(12, 8, 8));
  o.hull = &line;
  EXPECT_EQ(buildTreeAlternatives(line, o).size(), 1u);
}

// The hand-on-hip configuration, made by hand: a thick trunk, an arm that
// leaves it at the shoulder, goes out and down, and whose hand touches the
// hip through a thin contact. Thinning keeps that tunnel: the skeleton is a
// loop shoulder -> arm -> hand -> hip -> trunk -> shoulder.
struct HandOnHip {
  VoxelGrid skel = grid(56), hull = grid(56);
  HandOnHip() {
    drawLine(skel, V3i(20, 20, 4), V3i(20, 20, 50));   // trunk, feet to head
    drawLine(skel, V3i(21, 20, 38), V3i(34, 20, 38));  // upper arm, out
    drawLine(skel, V3i(34, 20, 37), V3i(34, 20, 16));  // forearm, down
    drawLine(skel, V3i(33, 20, 16), V3i(21, 20, 16));  // hand and contact, back in
    drawCapsule(hull, V3d(20, 20, 4), V3d(20, 20, 50), 6.0);
    drawCapsule(hull, V3d(20, 20, 38), V3d(34, 20, 38), 2.5);
    drawCapsule(hull, V3d(34, 20, 38), V3d(34, 20, 16), 2.5);
    drawCapsule(hull, V3d(34, 20, 16), V3d(31, 20, 16), 2.5);  // the hand
    drawCapsule(hull, V3d(31, 20, 16), V3d(25, 20, 16), 1.0);  // the contact
  }
};

TEST(CycleBreaking, HandOnHipIsReportedWithAbort) {
  HandOnHip s;
  TreeOptions o;
  o.hull = &s.hull;
  o.on_cycle = CyclePolicy::Abort;
  const SkeletonTree t = buildTree(s.skel, o);
  EXPECT_TRUE(t.has_cycle);
  EXPECT_EQ(t.cycles_broken, 0);
}

TEST(CycleBreaking, HandOnHipGivesTheHandOnTheArmsEnd) {
  HandOnHip s;
  TreeOptions o;
  o.hull = &s.hull;
  const SkeletonTree t = buildTree(s.skel, o);
  ASSERT_TRUE(t.isTree());
  EXPECT_FALSE(t.has_cycle);
  EXPECT_EQ(t.cycles_broken, 1);
  ASSERT_EQ(t.cycle_cuts.size(), 1u);
  // Cut in the contact, not in the arm or the trunk.
  const V3d cut = (t.cycle_cuts[0] - s.skel.origin()) / kS;
  EXPECT_GE(cut.x(), 26.0);
  EXPECT_LE(cut.x(), 29.0);
  EXPECT_NEAR(cut.z(), 16.0, 1e-9);
  // The hip-side stump is pruned: feet, head, hand; one shoulder junction.
  EXPECT_EQ(countKind(t, VertexKind::Ending), 3);
  EXPECT_EQ(countKind(t, VertexKind::Junction), 1);
  bool hand = false;
  for (const auto& v : t.vertices) {
    const V3d p = (v.position - s.skel.origin()) / kS;
    if (v.kind != VertexKind::Ending) {
      EXPECT_NEAR(p.z(), 38.0, 1.0);  // the shoulder
      continue;
    }
    EXPECT_FALSE(std::abs(p.x() - 20) < 7 && std::abs(p.z() - 16) < 4) << "an end on the hip";
    if (std::abs(p.z() - 16) < 1.5 && p.x() >= 27) hand = true;
  }
  EXPECT_TRUE(hand) << "no ending at the hand";
  // Without stump pruning the hip keeps a short branch: 4 ends.
  o.prune_cut_stumps = false;
  EXPECT_EQ(countKind(buildTree(s.skel, o), VertexKind::Ending), 4);
}

// buildTree works in the box of the skeleton and the hull: the same tree
// (world positions, weights, tips, cuts) whatever empty grid surrounds them,
// with the hull on another origin, and anchors in the skeleton's lattice.
TEST(BuildTree, SameTreeWhateverEmptyGridSurroundsTheSubject) {
  HandOnHip s;
  const V3i anchor(20, 20, 4);  // the feet
  TreeOptions o;
  o.hull = &s.hull;
  o.anchors = {anchor};
  const SkeletonTree a = buildTree(s.skel, o);
  const VoxelGrid skel = s.skel.padded(7), hull = s.hull.padded(3);
  o.hull = &hull;
  o.anchors = {anchor + V3i::Constant(7)};
  const SkeletonTree b = buildTree(skel, o);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.edges.size(), b.edges.size());
  EXPECT_EQ(a.cycles_broken, b.cycles_broken);
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_LT((a.vertices[i].position - b.vertices[i].position).norm(), 1e-9);
    EXPECT_EQ(a.vertices[i].anchor, b.vertices[i].anchor);
    ASSERT_EQ(a.vertices[i].tip.has_value(), b.vertices[i].tip.has_value());
    if (a.vertices[i].tip) {
      EXPECT_LT((*a.vertices[i].tip - *b.vertices[i].tip).norm(), 1e-9);
    }
  }
  int anchors = 0;
  for (const auto& v : b.vertices) anchors += v.anchor ? 1 : 0;
  EXPECT_EQ(anchors, 1);
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(a.edges[i].a, b.edges[i].a);
    EXPECT_EQ(a.edges[i].b, b.edges[i].b);
    EXPECT_NEAR(a.edges[i].weight, b.edges[i].weight, 1e-9);
    EXPECT_EQ(a.edges[i].infinite, b.edges[i].infinite);
  }
  for (std::size_t i = 0; i < a.cycle_cuts.size(); ++i)
    EXPECT_LT((a.cycle_cuts[i] - b.cycle_cuts[i]).norm(), 1e-9);
}

TEST(AnchorsOnHullBox, EndingOnAFlatCutOfTheHullIsAnAnchor) {
  // A "forearm" cut by the box at x = 2 (flat end), a finger ending inside.
  VoxelGrid hull = grid(40), skel = grid(40);
  for (int x = 2; x <= 30; ++x)
    for (int y = 16; y <= 24; ++y)
      for (int z = 16; z <= 24; ++z) hull.set(x, y, z, 1);
  drawCapsule(hull, V3d(30, 20, 20), V3d(36, 20, 20), 1.0);
  drawLine(skel, V3i(2, 20, 20), V3i(37, 20, 20));
  const auto anchors = anchorsOnHullBox(skel, hull);
  ASSERT_EQ(anchors.size(), 1u);
  EXPECT_EQ(anchors[0], V3i(2, 20, 20));  // the thin tip at x = 37 is no anchor
}

// Voxels within a radius that goes linearly from ra at a to rb at b of the
// segment a-b (a cone with round ends).
void drawCone(VoxelGrid& g, const V3d& a, const V3d& b, double ra, double rb) {
  const V3d ab = b - a;
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const V3d p(x, y, z);
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        if ((a + t * ab - p).norm() <= ra + t * (rb - ra)) g.set(x, y, z, 1);
      }
}

// The edge's radii in voxels.
V3d radiiInVoxels(const topopose::TreeEdge& e) { return V3d(e.radius, e.radius_a, e.radius_b) / kS; }

// A capsule of radius r around the skeleton line: the edge's radius is r
// (the nearest background centre lies just beyond r), along the axes and
// tilted; near both ends too (round ends keep the distance).
TEST(EdgeRadius, CylinderGivesItsRadius) {
  for (const double r : {1.5, 2.0, 3.0, 4.0, 5.5})
    for (const V3i& dir : {V3i(1, 0, 0), V3i(1, 1, 0), V3i(1, 1, 1)}) {
      SCOPED_TRACE("r " + std::to_string(r) + ", direction " + std::to_string(dir.x()) +
                   std::to_string(dir.y()) + std::to_string(dir.z()));
      VoxelGrid hull = grid(48), skel = grid(48);
      const V3i a = V3i(10, 10, 10), b = a + 24 * dir;
      drawCapsule(hull, a.cast<double>(), b.cast<double>(), r);
      drawLine(skel, a, b);
      TreeOptions o;
      o.hull = &hull;
      const SkeletonTree t = buildTree(skel, o);
      ASSERT_EQ(t.edges.size(), 1u);
      const V3d rv = radiiInVoxels(t.edges[0]);
      EXPECT_NEAR(rv.x(), r, 0.7);
      EXPECT_NEAR(rv.y(), r, 0.7);
      EXPECT_NEAR(rv.z(), r, 0.7);
      // Without a hull: unknown.
      const SkeletonTree bare = buildTree(skel);
      ASSERT_EQ(bare.edges.size(), 1u);
      EXPECT_EQ(bare.edges[0].radius, 0.0);
      EXPECT_EQ(bare.edges[0].radius_a, 0.0);
      EXPECT_EQ(bare.edges[0].radius_b, 0.0);
    }
}

// A star of four arms of radii 1.5, 2.5, 3.5, 4.5 voxels: the edges' radii
// come in the order of their arms' (the thick arms widen the start of the
// thin ones near the junction, which does not change the order).
TEST(EdgeRadius, StarArmsInTheOrderOfTheirRadii) {
  VoxelGrid hull = grid(48), skel = grid(48);
  const V3i c(24, 24, 24);
  const std::vector<V3i> ends = {V3i(6, 24, 24), V3i(24, 42, 24), V3i(42, 24, 24), V3i(24, 24, 42)};
  const std::vector<double> radii = {3.5, 1.5, 4.5, 2.5};
  for (std::size_t i = 0; i < ends.size(); ++i) {
    drawCapsule(hull, c.cast<double>(), ends[i].cast<double>(), radii[i]);
    drawLine(skel, c, ends[i]);
  }
  TreeOptions o;
  o.hull = &hull;
  const SkeletonTree t = buildTree(skel, o);
  ASSERT_EQ(t.edges.size(), 4u);
  std::vector<double> by_arm(ends.size(), -1.0);
  for (const auto& e : t.edges) {
    const TreeVertex& end = t.vertices[std::size_t(
        t.vertices[std::size_t(e.a)].kind == VertexKind::Ending ? e.a : e.b)];
    for (std::size_t i = 0; i < ends.size(); ++i)
      if ((end.position - world(skel, ends[i])).norm() < 1e-9) by_arm[i] = e.radius / kS;
  }
  for (std::size_t i = 0; i < ends.size(); ++i) {
    ASSERT_GT(by_arm[i], 0.0) << "no edge for arm " << i;
    EXPECT_NEAR(by_arm[i], radii[i], 1.0) << "arm " << i;
    for (std::size_t j = 0; j < ends.size(); ++j)
      if (radii[i] < radii[j]) {
        EXPECT_LT(by_arm[i], by_arm[j]) << "arms " << i << ", " << j;
      }
  }
}

// A limb that tapers from radius 6 to 2 voxels: the end near the thick
// base is the thicker one, whichever way the edge is oriented, and the
// mean lies between.
TEST(EdgeRadius, TaperingLimbIsThickerAtItsBase) {
  for (const bool flip : {false, true}) {
    VoxelGrid hull = grid(48), skel = grid(48);
    const V3i base(8, 20, 20), end(38, 24, 20);
    drawCone(hull, base.cast<double>(), end.cast<double>(), 6.0, 2.0);
    if (flip)
      drawLine(skel, end, base);
    else
      drawLine(skel, base, end);
    TreeOptions o;
    o.hull = &hull;
    const SkeletonTree t = buildTree(skel, o);
    ASSERT_EQ(t.edges.size(), 1u);
    const auto& e = t.edges[0];
    const bool a_is_base = (t.vertices[std::size_t(e.a)].position - world(skel, base)).norm() < 1e-9;
    const double at_base = (a_is_base ? e.radius_a : e.radius_b) / kS;
    const double at_end = (a_is_base ? e.radius_b : e.radius_a) / kS;
    EXPECT_GT(at_base, at_end + 2.0);
    EXPECT_NEAR(at_base, 5.3, 0.8);  // the mean of 6 .. 4.7 over the first third
    EXPECT_NEAR(at_end, 2.7, 0.8);
    EXPECT_GT(e.radius / kS, at_end);
    EXPECT_LT(e.radius / kS, at_base);
    EXPECT_NEAR(e.radius / kS, 4.0, 0.7);
  }
}

// The halves of a cut cycle, the edges of every alternative tree, edges
// merged across a vertex and edges without linking voxels all get radii;
// the radii do not depend on the empty grid around the subject.
TEST(EdgeRadius, EveryEdgeOfEveryTreeHasRadii) {
  HandOnHip s;
  TreeOptions o;
  o.hull = &s.hull;
  const auto trees = buildTreeAlternatives(s.skel, o);
  ASSERT_GE(trees.size(), 2u);
  for (const auto& t : trees) {
    ASSERT_EQ(t.cycles_broken, 1);
    for (const auto& e : t.edges) {
      EXPECT_GT(e.radius, 0.0);
      EXPECT_GT(e.radius_a, 0.0);
      EXPECT_GT(e.radius_b, 0.0);
    }
  }
  // The default tree: the trunk thicker than the arm, the arm's end at the
  // hand thinner than at the shoulder.
  const SkeletonTree& t = trees[0];
  double trunk = 0.0, arm = 0.0;
  for (const auto& e : t.edges) {
    const V3d pa = (t.vertices[std::size_t(e.a)].position - s.skel.origin()) / kS;
    const V3d pb = (t.vertices[std::size_t(e.b)].position - s.skel.origin()) / kS;
    if (std::abs(pa.x() - 20) < 1.5 && std::abs(pb.x() - 20) < 1.5) trunk = std::max(trunk, e.radius);
    if (std::max(pa.x(), pb.x()) > 27) {
      arm = e.radius;
      const double at_hand = pa.x() > pb.x() ? e.radius_a : e.radius_b;
      const double at_shoulder = pa.x() > pb.x() ? e.radius_b : e.radius_a;
      EXPECT_LT(at_hand, at_shoulder);
      EXPECT_NEAR(at_hand / kS, 2.5, 0.7);
    }
  }
  EXPECT_GT(trunk, 0.0);
  EXPECT_GT(arm, 0.0);
  EXPECT_GT(trunk, arm);
  // Two voxels that touch: a run without linking voxels uses both.
  VoxelGrid pair = grid(16), blob = grid(16);
  pair.set(7, 8, 8, 1);
  pair.set(8, 8, 8, 1);
  drawCapsule(blob, V3d(7, 8, 8), V3d(8, 8, 8), 3.0);
  o.hull = &blob;
  const SkeletonTree two = buildTree(pair, o);
  ASSERT_EQ(two.edges.size(), 1u);
  EXPECT_NEAR(two.edges[0].radius / kS, 3.0, 0.7);
  EXPECT_DOUBLE_EQ(two.edges[0].radius_a, two.edges[0].radius_b);
  // Padding: the same radii.
  o.hull = &s.hull;
  const SkeletonTree a = buildTree(s.skel, o);
  const VoxelGrid skel = s.skel.padded(5), hull = s.hull.padded(2);
  o.hull = &hull;
  const SkeletonTree b = buildTree(skel, o);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_NEAR(a.edges[i].radius, b.edges[i].radius, 1e-12);
    EXPECT_NEAR(a.edges[i].radius_a, b.edges[i].radius_a, 1e-12);
    EXPECT_NEAR(a.edges[i].radius_b, b.edges[i].radius_b, 1e-12);
  }
}

TEST(SkeletonGraphEstimation, LabelsEveryPointAndBuildsTheTree) {
  VoxelGrid g = grid(24);
  drawLine(g, V3i(5, 10, 7), V3i(15, 10, 7));
  drawLine(g, V3i(10, 11, 7), V3i(10, 16, 7));
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) {
      const V3d p = g.toWorld(i);
      cloud->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
      index.push_back(i);
    }
  SkeletonGraphEstimation<pcl::PointXYZ, pcl::PointXYZL> est;
  est.setInputCloud(cloud);
  est.setVoxelSize(kS);
  pcl::PointCloud<pcl::PointXYZL> out;
  est.compute(out);
  ASSERT_EQ(out.size(), cloud->size());
  const auto kinds = classifySkeleton(g);
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].label, std::uint32_t(kinds[index[k]]));
    EXPECT_EQ(out[k].x, (*cloud)[k].x);
  }
  const SkeletonTree& t = est.getTree();
  const SkeletonTree ref = buildTree(g);
  ASSERT_EQ(t.vertices.size(), ref.vertices.size());
  const auto wa = sortedWeights(t), wb = sortedWeights(ref);
  for (std::size_t i = 0; i < wa.size(); ++i) EXPECT_NEAR(wa[i], wb[i], 1e-6);
  EXPECT_NEAR(totalWeight(t), kS * 16, 1e-6);

  // Without a voxel size the estimator refuses: empty output.
  SkeletonGraphEstimation<pcl::PointXYZ, pcl::Label> bad;
  bad.setInputCloud(cloud);
  pcl::PointCloud<pcl::Label> labels;
  bad.compute(labels);
  EXPECT_TRUE(labels.empty());
  bad.setVoxelSize(kS);
  bad.setCyclePolicy(CyclePolicy::Abort);
  bad.compute(labels);
  ASSERT_EQ(labels.size(), cloud->size());
  EXPECT_EQ(labels[0].label, std::uint32_t(kinds[index[0]]));
}

// Bumps: a cylinder of radius 5 voxels along x, its skeleton the axis, and
// side branches drawn by hand into what stands on it. The rule (header):
// a branch whose limb (skeleton length + the ending's distance to the
// background) is shorter than bump_factor x the junction's distance to the
// background is removed.
void drawBall(VoxelGrid& g, const V3d& c, double r) {
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if ((V3d(x, y, z) - c).norm() <= r) g.set(x, y, z, 1);
}

struct BumpyCylinder {
  VoxelGrid hull = grid(48), skel = grid(48);
  BumpyCylinder() {
    drawCapsule(hull, V3d(6, 24, 24), V3d(42, 24, 24), 5.0);
    drawLine(skel, V3i(6, 24, 24), V3i(42, 24, 24));
  }
  // A ball of radius 3 on the surface at x (towards +y, -y or +z), and the
  // branch from the axis to its centre.
  void bump(int x, const V3i& dir) {
    const V3i c = V3i(x, 24, 24) + 5 * dir;
    drawBall(hull, c.cast<double>(), 3.0);
    drawLine(skel, V3i(x, 24, 24), c);
  }
  // A limb of radius 2.5 and 16 voxels from the axis towards +y.
  void limb(int x) {
    drawCapsule(hull, V3d(x, 24, 24), V3d(x, 40, 24), 2.5);
    drawLine(skel, V3i(x, 24, 24), V3i(x, 40, 24));
  }
  SkeletonTree tree(double factor, std::vector<V3i> anchors = {}) const {
    TreeOptions o;
    o.hull = &hull;
    o.bump_factor = factor;
    o.anchors = std::move(anchors);
    return buildTree(skel, o);
  }
};

// Limb / junction radius: the bump's about (5 + 3) / 5.1 = 1.5, the limb's
// about (16 + 2.5) / 5.4 = 3.4 (voxel centres: the axis is 5.1 from the
// nearest background centre, a little more where the limb leaves it).
TEST(Bumps, ABumpIsPrunedAndALimbKeptByTheirSizeAgainstTheJunction) {
  BumpyCylinder c;
  c.bump(16, V3i(0, 1, 0));
  c.limb(30);
  const SkeletonTree kept = c.tree(0.0);
  EXPECT_EQ(countKind(kept, VertexKind::Ending), 4);
  EXPECT_EQ(kept.bumps_pruned, 0);
  const SkeletonTree t = c.tree(2.0);
  EXPECT_EQ(t.bumps_pruned, 1);
  EXPECT_EQ(countKind(t, VertexKind::Ending), 3);
  bool limb_end = false;
  for (const TreeVertex& v : t.vertices)
    if (v.kind == VertexKind::Ending && (v.position - world(c.skel, V3i(30, 40, 24))).norm() < 1e-9)
      limb_end = true;
  EXPECT_TRUE(limb_end) << "the limb's end is kept";
  for (const TreeVertex& v : t.vertices)
    EXPECT_GT((v.position - world(c.skel, V3i(16, 29, 24))).norm(), 1.0) << "the bump's end is gone";
  // On each side of the measured ratios.
  EXPECT_EQ(c.tree(1.2).bumps_pruned, 0);
  EXPECT_EQ(c.tree(1.8).bumps_pruned, 1);
  EXPECT_EQ(c.tree(2.6).bumps_pruned, 1);
  EXPECT_EQ(c.tree(4.5).bumps_pruned, 2);
}

// Stubby ends (end_slenderness S): a branch to a free ending whose
// skeleton length is less than S x its mean distance to the background.
// The bump's branch is 5 voxels long through a body about 4.6 voxels
// thick (slenderness about 1.1); the limb's 16 voxels, mostly of radius
// 2.5, stays at S = 5. A thick body's short end is as stubby as a bump:
// the axis's end past the limb (12 voxels of radius up to 5) goes from
// S = 3 on, once the bump's junction has merged away. So the rule is for
// models whose every extremity is slender (the hand), not for a body's head.
TEST(Bumps, AStubbyEndIsPrunedAndASlenderLimbKeptByTheirShape) {
  BumpyCylinder c;
  c.bump(16, V3i(0, 1, 0));
  c.limb(30);
  auto stubby = [&](double s) {
    TreeOptions o;
    o.hull = &c.hull;
    o.end_slenderness = s;
    return buildTree(c.skel, o);
  };
  auto hasEnd = [&](const SkeletonTree& t, const V3i& v) {
    return std::any_of(t.vertices.begin(), t.vertices.end(), [&](const TreeVertex& u) {
      return u.kind == VertexKind::Ending && (u.position - world(c.skel, v)).norm() < 1e-9;
    });
  };
  EXPECT_EQ(stubby(0.0).bumps_pruned, 0);
  EXPECT_EQ(stubby(0.9).bumps_pruned, 0);
  const SkeletonTree one = stubby(1.5);
  EXPECT_EQ(one.bumps_pruned, 1);
  EXPECT_FALSE(hasEnd(one, V3i(16, 29, 24))) << "the bump's end is gone";
  EXPECT_TRUE(hasEnd(one, V3i(42, 24, 24)));
  for (double s : {3.0, 5.0}) {
    SCOPED_TRACE("S = " + std::to_string(s));
    const SkeletonTree t = stubby(s);
    EXPECT_EQ(t.bumps_pruned, 2);
    EXPECT_EQ(countKind(t, VertexKind::Ending), 2) << "the two branches a junction keeps";
    EXPECT_TRUE(hasEnd(t, V3i(30, 40, 24))) << "the limb's end is kept";
    EXPECT_TRUE(hasEnd(t, V3i(6, 24, 24)));
    EXPECT_FALSE(hasEnd(t, V3i(16, 29, 24)));
    EXPECT_FALSE(hasEnd(t, V3i(42, 24, 24))) << "the stubby end of the axis goes";
  }
  // Asked for apart (the frame pipeline's check), the trees keep them and
  // the twins lack them, from one pass.
  TreeOptions o;
  o.hull = &c.hull;
  o.end_slenderness = 5.0;
  std::vector<SkeletonTree> without;
  const std::vector<SkeletonTree> kept = buildTreeAlternatives(c.skel, o, 9, nullptr, &without);
  ASSERT_EQ(kept.size(), 1u);
  ASSERT_EQ(without.size(), 1u);
  EXPECT_EQ(kept[0].bumps_pruned, 0);
  EXPECT_EQ(countKind(kept[0], VertexKind::Ending), 4);
  EXPECT_EQ(without[0].bumps_pruned, 2);
  EXPECT_EQ(without[0].edges.size(), stubby(5.0).edges.size());
  EXPECT_TRUE(hasEnd(without[0], V3i(30, 40, 24)));
  EXPECT_FALSE(hasEnd(without[0], V3i(16, 29, 24)));
  // Without a hull there is no radius: nothing goes.
  TreeOptions bare;
  bare.end_slenderness = 5.0;
  EXPECT_EQ(buildTree(c.skel, bare).bumps_pruned, 0);
}

// A comb of bumps on every side: all go, the junctions merge away, and the
// tree is the cylinder's axis alone, of the same weight as without them.
TEST(Bumps, ACombOfBumpsLeavesTheAxisAlone) {
  BumpyCylinder c;
  c.bump(12, V3i(0, 1, 0));
  c.bump(18, V3i(0, -1, 0));
  c.bump(24, V3i(0, 0, 1));
  c.bump(30, V3i(0, 1, 0));
  c.bump(36, V3i(0, 0, -1));
  const SkeletonTree t = c.tree(2.0);
  EXPECT_EQ(t.bumps_pruned, 5);
  ASSERT_EQ(t.edges.size(), 1u);
  ASSERT_EQ(t.vertices.size(), 2u);
  BumpyCylinder plain;
  const SkeletonTree line = plain.tree(2.0);
  ASSERT_EQ(line.edges.size(), 1u);
  EXPECT_NEAR(t.edges[0].weight, line.edges[0].weight, 1e-9);
  EXPECT_EQ(line.bumps_pruned, 0);
  EXPECT_GT(c.tree(0.0).edges.size(), 5u);
}

// A limb that leaves the volume ends in a flat face on the hull's box, and
// thinning may leave spurs from the anchor's junction towards its rim (the
// thumb of one depth camera's hands and of real depth frames was put on
// one). An end branch that ends within face_fork_voxels (3) of a face an
// anchor lies on goes; the same branch ending farther in, or a tree
// without anchors, keeps it.
TEST(Bumps, AForkOfTheFaceWhereALimbLeavesTheVolumeIsPruned) {
  struct Forearm {
    VoxelGrid hull = grid(48), skel = grid(48);
    explicit Forearm(const V3i& spur_end) {
      // A cylinder of radius 5 cut by the box's face x = 0, its axis to
      // x = 40, a limb from x = 30, and a spur from x = 8.
      drawCapsule(hull, V3d(-6, 24, 24), V3d(40, 24, 24), 5.0);
      drawCapsule(hull, V3d(30, 24, 24), V3d(30, 40, 24), 2.5);
      drawLine(skel, V3i(0, 24, 24), V3i(40, 24, 24));
      drawLine(skel, V3i(30, 24, 24), V3i(30, 40, 24));
      drawLine(skel, V3i(8, 24, 24), spur_end);
    }
    SkeletonTree tree(int reach, bool anchored = true) const {
      TreeOptions o;
      o.hull = &hull;
      o.face_fork_voxels = reach;
      if (anchored) o.anchors = {V3i(0, 24, 24)};
      return buildTree(skel, o);
    }
  };
  auto hasEnd = [](const SkeletonTree& t, const VoxelGrid& g, const V3i& v) {
    return std::any_of(t.vertices.begin(), t.vertices.end(), [&](const TreeVertex& u) {
      return u.kind == VertexKind::Ending && (u.position - world(g, v)).norm() < 1e-9;
    });
  };
  EXPECT_EQ(TreeOptions{}.face_fork_voxels, 3);
  const Forearm near(V3i(3, 27, 24));  // ends 3 voxels from the face
  const SkeletonTree pruned = near.tree(3);
  EXPECT_EQ(pruned.bumps_pruned, 1);
  EXPECT_FALSE(hasEnd(pruned, near.skel, V3i(3, 27, 24)));
  EXPECT_TRUE(hasEnd(pruned, near.skel, V3i(30, 40, 24))) << "the limb stays";
  EXPECT_TRUE(hasEnd(pruned, near.skel, V3i(40, 24, 24)));
  EXPECT_EQ(countKind(pruned, VertexKind::Junction), 1) << "the spur's junction merged away";
  EXPECT_EQ(near.tree(2).bumps_pruned, 0) << "3 voxels from the face, beyond a reach of 2";
  EXPECT_EQ(near.tree(0).bumps_pruned, 0);
  EXPECT_EQ(near.tree(3, false).bumps_pruned, 0) << "no anchor, no cut face";
  const Forearm far(V3i(8, 28, 24));  // ends 8 voxels in
  EXPECT_EQ(far.tree(3).bumps_pruned, 0);
  // The trees asked for apart lack it too: it is no limb's stub.
  TreeOptions o;
  o.hull = &near.hull;
  o.anchors = {V3i(0, 24, 24)};
  o.bump_factor = 2.0;
  o.end_slenderness = 5.0;
  std::vector<SkeletonTree> with_bumps, without_stubs;
  const auto trees = buildTreeAlternatives(near.skel, o, 9, &with_bumps, &without_stubs);
  ASSERT_EQ(trees.size(), 1u);
  EXPECT_FALSE(hasEnd(trees[0], near.skel, V3i(3, 27, 24)));
  EXPECT_FALSE(hasEnd(with_bumps[0], near.skel, V3i(3, 27, 24)));
  EXPECT_FALSE(hasEnd(without_stubs[0], near.skel, V3i(3, 27, 24)));
  EXPECT_EQ(with_bumps[0].bumps_pruned, 1);
}

// What the rule leaves alone: an anchored branch, any branch of a tree
// built without its hull, and the last two branches of a junction (a Y of
// three bumps keeps a line).
TEST(Bumps, AnchorsTreesWithoutAHullAndTheLastTwoBranchesStay) {
  BumpyCylinder c;
  c.bump(24, V3i(0, 1, 0));
  EXPECT_EQ(c.tree(2.0, {V3i(24, 29, 24)}).bumps_pruned, 0);
  EXPECT_EQ(c.tree(2.0).bumps_pruned, 1);
  TreeOptions bare;
  bare.bump_factor = 2.0;
  EXPECT_EQ(buildTree(c.skel, bare).bumps_pruned, 0);
  // A ball of radius 6 with three short branches from its centre.
  VoxelGrid hull = grid(48), skel = grid(48);
  const V3i o(24, 24, 24);
  drawBall(hull, o.cast<double>(), 6.0);
  for (const V3i& d : {V3i(1, 0, 0), V3i(-1, 1, 0), V3i(0, -1, 1)}) drawLine(skel, o, o + 3 * d);
  TreeOptions opt;
  opt.hull = &hull;
  opt.bump_factor = 2.0;
  const SkeletonTree y = buildTree(skel, opt);
  EXPECT_EQ(y.bumps_pruned, 1);
  EXPECT_EQ(countKind(y, VertexKind::Ending), 2);
  EXPECT_EQ(y.edges.size(), 1u);
}

}  // namespace

// Every parameter a setter takes is what its getter returns.
TEST(SkeletonGraphEstimationParameters, GettersReturnWhatTheSettersTook) {
  SkeletonGraphEstimation<pcl::PointXYZ, pcl::PointXYZL> est;
  EXPECT_FALSE(est.getOrigin());
  EXPECT_FALSE(est.getHullCloud());
  pcl::PointCloud<pcl::PointXYZ>::Ptr hull(new pcl::PointCloud<pcl::PointXYZ>);
  est.setVoxelSize(0.05);
  est.setOrigin(Eigen::Vector3d(1, 2, 3));
  est.setHullCloud(hull);
  est.setAnchors({Eigen::Vector3d(0, 0, 1)});
  TreeOptions o;
  o.bump_factor = 2.0;
  o.on_cycle = CyclePolicy::Abort;
  est.setTreeOptions(o);
  EXPECT_EQ(est.getVoxelSize(), 0.05);
  ASSERT_TRUE(est.getOrigin());
  EXPECT_EQ(*est.getOrigin(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(est.getHullCloud(), hull);
  ASSERT_EQ(est.getAnchors().size(), 1u);
  EXPECT_EQ(est.getTreeOptions().bump_factor, 2.0);
  EXPECT_EQ(est.getCyclePolicy(), CyclePolicy::Abort);
  est.setCyclePolicy(CyclePolicy::Break);
  EXPECT_EQ(est.getTreeOptions().on_cycle, CyclePolicy::Break);
}
