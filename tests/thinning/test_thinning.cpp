// ACK3a thinning: topology preserved (checked by independent routines),
// one voxel thick, known answers, rotations, anchors, persistence, and the
// same result whatever the thread count.
#include "topopose/thinning/thinning.h"

#include "shapes.h"
#include "test_support.h"
#include "topology_check.h"

#include <random>

namespace {

using namespace topopose;
using namespace topopose::test;
using thinning::SelectionRule;
using thinning::ThinningOptions;

#if defined(TOPOPOSE_SANITIZED)
constexpr int kRandomVolumes = 12;
#else
constexpr int kRandomVolumes = 60;
#endif

// Every skeleton voxel that is simple (by the independent BFS) must be an
// ending point or an anchor.
void expectNoSimpleExceptEnds(const VoxelGrid& s, const std::vector<Eigen::Vector3i>& anchors,
                              const std::string& what) {
  for (int z = 0; z < s.nz(); ++z)
    for (int y = 0; y < s.ny(); ++y)
      for (int x = 0; x < s.nx(); ++x) {
        if (!s.at(x, y, z) || !bfsSimple(s, x, y, z)) continue;
        if (neighbours26(s, x, y, z) == 1) continue;
        bool anchored = false;
        for (const auto& a : anchors) anchored = anchored || a == Eigen::Vector3i(x, y, z);
        EXPECT_TRUE(anchored) << what << ": simple voxel (" << x << "," << y << "," << z
                              << ") with " << neighbours26(s, x, y, z) << " neighbours";
      }
}

bool subsetOf(const VoxelGrid& a, const VoxelGrid& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] && !b[i]) return false;
  return true;
}

VoxelGrid thin(const VoxelGrid& g, SelectionRule rule = SelectionRule::Raster, int persistence = 0,
               int threads = 1, bool strict = true) {
  ThinningOptions o;
  o.strict_thinness = strict;
  o.selection = rule;
  o.persistence = persistence;
  o.threads = threads;
  return thinning::skeletonize(g, o);
}

TEST(Thinning, TopologyPreservedOnRandomVolumes) {
  std::mt19937 rng(7);
  int thin_checked = 0;
  for (int i = 0; i < kRandomVolumes; ++i) {
    const bool holes = i % 3 != 0;
    const VoxelGrid g = randomVolume(rng, 20, 48, holes);
    const SelectionRule rule = i % 2 ? SelectionRule::MaxDistance : SelectionRule::Raster;
    const VoxelGrid s = thin(g, rule, i % 4 == 3 ? 2 : 0);
    const std::string what = "volume " + std::to_string(i);
    const Topology before = topologyOf(g), after = topologyOf(s);
    ASSERT_EQ(before, after) << what << " (" << g.count() << " voxels -> " << s.count() << ")";
    EXPECT_TRUE(subsetOf(s, g)) << what;
    if (g.empty()) continue;
    EXPECT_GT(s.count(), 0u) << what;
    if (before.background == 1) {  // no cavity: the skeleton is made of curves
      EXPECT_FALSE(hasSquare(s)) << what;
      expectNoSimpleExceptEnds(s, {}, what);
      ++thin_checked;
    }
    // Plain ACK3a (no final removal of leftover simple voxels): the same
    // topology, no 2x2 square, and a superset of the strict result.
    const VoxelGrid plain = thin(g, rule, i % 4 == 3 ? 2 : 0, 1, false);
    ASSERT_EQ(topologyOf(plain), before) << what << " (plain ACK3a)";
    EXPECT_TRUE(subsetOf(s, plain)) << what;
    if (before.background == 1) {
      EXPECT_FALSE(hasSquare(plain)) << what;
    }
  }
  EXPECT_GT(thin_checked, kRandomVolumes / 4);
}

TEST(Thinning, BallGivesOneVoxel) {
  for (double r : {1.0, 3.0, 6.0, 8.0, 10.0}) {
    for (auto rule : {SelectionRule::Raster, SelectionRule::MaxDistance}) {
      const VoxelGrid s = thin(ballShape(r), rule);
      EXPECT_EQ(s.count(), 1u) << "radius " << r;
    }
  }
}

TEST(Thinning, SmallCasesKeepTopology) {
  // Two voxels face to face: a critical 2-clique, one voxel kept.
  VoxelGrid two(Eigen::Vector3i(2, 1, 1), Eigen::Vector3d::Zero(), 1.0);
  two.set(0, 0, 0, 1);
  two.set(1, 0, 0, 1);
  VoxelGrid s = thin(two);
  EXPECT_EQ(s.count(), 1u);
  EXPECT_TRUE(s.at(0, 0, 0));  // raster order keeps the first
  // Three voxels meeting only at a vertex (the vertex is an essential
  // 0-face without an antipodal pair): must not vanish.
  VoxelGrid tri(Eigen::Vector3i(2, 2, 2), Eigen::Vector3d::Zero(), 1.0);
  tri.set(1, 0, 0, 1);
  tri.set(0, 1, 0, 1);
  tri.set(0, 0, 1, 1);
  s = thin(tri);
  EXPECT_EQ(s.count(), 1u);
  // A 2x2x2 cube, touching the grid border on every side.
  VoxelGrid cube(Eigen::Vector3i(2, 2, 2), Eigen::Vector3d::Zero(), 1.0);
  for (std::size_t i = 0; i < cube.size(); ++i) cube[i] = 1;
  EXPECT_EQ(thin(cube).count(), 1u);
  // Empty stays empty.
  VoxelGrid empty(Eigen::Vector3i(5, 5, 5), Eigen::Vector3d::Zero(), 1.0);
  EXPECT_EQ(thin(empty).count(), 0u);
  // A 1-voxel-thick diagonal line is already a skeleton: only its ends may go.
  VoxelGrid line(Eigen::Vector3i(8, 8, 8), Eigen::Vector3d::Zero(), 1.0);
  for (int i = 0; i < 8; ++i) line.set(i, i, i, 1);
  s = thin(line);
  EXPECT_GE(s.count(), 6u);
  EXPECT_EQ(objectComponents(s), 1);
}

TEST(Thinning, SolidTorusGivesClosedCurve) {
  for (auto rule : {SelectionRule::Raster, SelectionRule::MaxDistance}) {
    const VoxelGrid g = torusShape(12.0, 4.0);
    const VoxelGrid s = thin(g, rule);
    EXPECT_EQ(topologyOf(s), topologyOf(g));
    EXPECT_EQ(eulerCharacteristic(s), 0);
    EXPECT_GT(s.count(), 30u);
    for (int z = 0; z < s.nz(); ++z)
      for (int y = 0; y < s.ny(); ++y)
        for (int x = 0; x < s.nx(); ++x)
          if (s.at(x, y, z)) {
            EXPECT_EQ(neighbours26(s, x, y, z), 2) << x << "," << y << "," << z;
          }
  }
}

TEST(Thinning, CylinderGivesTwoEnds) {
  for (auto rule : {SelectionRule::Raster, SelectionRule::MaxDistance}) {
    const CurveCounts c = curveCounts(thin(cylinderShape(30.0, 4.0), rule));
    EXPECT_EQ(c.ends, 2);
    EXPECT_EQ(c.junctions, 0);
    const CurveCounts d = curveCounts(
        thin(capsuleShape(Eigen::Vector3i(34, 30, 26), {4, 5, 6}, {28, 23, 19}, 3.3), rule));
    EXPECT_EQ(d.ends, 2);
    EXPECT_EQ(d.junctions, 0);
  }
}

TEST(Thinning, StarGivesOneEndPerArmAndOneJunction) {
  for (int arms = 3; arms <= 6; ++arms) {
    for (auto rule : {SelectionRule::Raster, SelectionRule::MaxDistance}) {
      const VoxelGrid g = starShape(arms);
      const VoxelGrid s = thin(g, rule);
      const CurveCounts c = curveCounts(s);
      EXPECT_EQ(c.ends, arms) << arms << " arms";
      EXPECT_EQ(c.junctions, 1) << arms << " arms";
      EXPECT_EQ(topologyOf(s), topologyOf(g));
    }
  }
}

TEST(Thinning, HollowSphereKeepsItsCavity) {
  const VoxelGrid g = hollowSphereShape(11.0, 6.0);
  ASSERT_EQ(backgroundComponents(g), 2);
  const VoxelGrid s = thin(g);
  EXPECT_EQ(topologyOf(s), topologyOf(g));
  EXPECT_EQ(eulerCharacteristic(s), 2);
  EXPECT_EQ(backgroundComponents(s), 2);
  // A closed surface, not a curve: far more voxels than any curve in it.
  EXPECT_GT(s.count(), 200u);
  EXPECT_LT(s.count(), g.count() / 2);
}

TEST(Thinning, RotationsKeepCountsOfEndsAndJunctions) {
  std::vector<VoxelGrid> shapes = {starShape(4), starShape(5), cylinderShape(24, 3.5),
                                   capsuleShape(Eigen::Vector3i(30, 28, 24), {4, 5, 6},
                                                {25, 21, 17}, 3.0)};
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    for (auto rule : {SelectionRule::Raster, SelectionRule::MaxDistance}) {
      const CurveCounts a = curveCounts(thin(shapes[k], rule));
      const VoxelGrid rz = rotateZ90(shapes[k]);
      const CurveCounts b = curveCounts(thin(rz, rule));
      const CurveCounts c = curveCounts(thin(rotateX90(shapes[k]), rule));
      const CurveCounts d = curveCounts(thin(rotateZ90(rotateZ90(rz)), rule));
      for (const CurveCounts& o : {b, c, d}) {
        EXPECT_EQ(o.ends, a.ends) << "shape " << k;
        EXPECT_EQ(o.junctions, a.junctions) << "shape " << k;
      }
    }
  }
}

TEST(Thinning, AnchorsSurvive) {
  const VoxelGrid g = cylinderShape(30.0, 4.0);
  ThinningOptions o;
  // A voxel on the surface in the middle and one at an end face.
  Eigen::Vector3i side(g.nx() / 2, 0, g.nz() / 2), end(2, g.ny() / 2, g.nz() / 2);
  while (!g.at(side)) ++side.y();
  while (!g.at(end)) ++end.x();
  o.anchors = {side, end, Eigen::Vector3i(-5, 0, 0)};  // the last is outside: ignored
  thinning::ThinningResult r;
  const VoxelGrid s = thinning::skeletonize(g, o, &r);
  EXPECT_TRUE(s.at(side));
  EXPECT_TRUE(s.at(end));
  EXPECT_EQ(r.anchors.size(), 2u);
  EXPECT_EQ(topologyOf(s), topologyOf(g));
  EXPECT_FALSE(hasSquare(s));
  expectNoSimpleExceptEnds(s, o.anchors, "anchored cylinder");
  // The side anchor grows a branch to the axis: 3 ends (2 tips + anchor) and a junction.
  const CurveCounts c = curveCounts(s);
  EXPECT_EQ(c.ends, 3);
  EXPECT_EQ(c.junctions, 1);
}

TEST(Thinning, BorderAnchorsKeepTheLimbThatLeavesTheGrid) {
  // A capsule cut by the grid on one side (an incomplete model: the forearm
  // leaves the acquisition space), plus a second stub through another face.
  const Eigen::Vector3i dims(30, 24, 24);
  VoxelGrid g = voxelise(dims, [](const Eigen::Vector3d& p) {
    return segmentDistance(p, {-5, 11.5, 11.3}, {20, 11.5, 11.3}) <= 4.0 ||
           segmentDistance(p, {14, 11.5, 11.3}, {14, 30, 11.3}) <= 2.5;
  });
  const auto anchors = thinning::borderAnchors(g);
  ASSERT_EQ(anchors.size(), 2u);
  // On the border, at the centre of the cut disc.
  EXPECT_EQ(anchors[0].x(), 0);
  EXPECT_NEAR(anchors[0].y(), 11.5, 0.6);
  EXPECT_NEAR(anchors[0].z(), 11.3, 0.8);
  EXPECT_EQ(anchors[1].y(), dims.y() - 1);
  ThinningOptions o;
  o.border_anchors = true;
  thinning::ThinningResult r;
  const VoxelGrid s = thinning::skeletonize(g, o, &r);
  ASSERT_EQ(r.anchors.size(), 2u);
  for (const auto& a : anchors) EXPECT_TRUE(s.at(a));
  EXPECT_EQ(topologyOf(s), topologyOf(g));
  const CurveCounts c = curveCounts(s);
  EXPECT_EQ(c.ends, 3);  // the free tip and the two anchors
  EXPECT_EQ(c.junctions, 1);
  // Without anchors the skeleton does not reach the cut faces.
  const VoxelGrid free_s = thin(g);
  EXPECT_FALSE(free_s.at(anchors[0]));
}

TEST(Thinning, PersistenceRemovesSpuriousBranchesOfANoisyCylinder) {
  int spurious_without = 0, spurious_with = 0;
  const int trials = 4;
  for (int t = 0; t < trials; ++t) {
    std::mt19937 rng(100 + t);
    VoxelGrid g = cylinderShape(40.0, 5.0);
    addSurfaceNoise(g, rng, 60);
    addSurfaceNoise(g, rng, 30);  // some bumps on bumps
    const CurveCounts a = curveCounts(thin(g, SelectionRule::Raster, 0));
    const VoxelGrid sp = thin(g, SelectionRule::Raster, 3);
    const CurveCounts b = curveCounts(sp);
    spurious_without += a.ends - 2;
    spurious_with += b.ends - 2;
    EXPECT_EQ(b.ends, 2) << "trial " << t;
    EXPECT_EQ(b.junctions, 0) << "trial " << t;
    EXPECT_EQ(topologyOf(sp), topologyOf(g));
  }
  // The noise does grow branches without persistence (else the test proves nothing).
  EXPECT_GT(spurious_without, trials);
  EXPECT_EQ(spurious_with, 0);
}

TEST(Thinning, DistanceSelectionCentresTheCurve) {
  // A slanted capsule: the skeleton of the distance rule stays near the axis.
  const Eigen::Vector3d a(5, 6, 7), b(34, 24, 20);
  const VoxelGrid g = capsuleShape(Eigen::Vector3i(40, 31, 28), a, b, 4.5);
  auto meanOffAxis = [&](const VoxelGrid& s) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s[i]) {
        sum += segmentDistance(s.coords(i).cast<double>(), a, b);
        ++n;
      }
    return sum / std::max(1, n);
  };
  const double centred = meanOffAxis(thin(g, SelectionRule::MaxDistance));
  EXPECT_LT(centred, 1.0);
  EXPECT_LT(meanOffAxis(thin(g, SelectionRule::Raster)), 2.0);
}

TEST(Thinning, SameResultForAnyThreadCount) {
  std::mt19937 rng(99);
  std::vector<VoxelGrid> shapes;
#if defined(TOPOPOSE_SANITIZED)
  shapes.push_back(randomVolume(rng, 40, 48, true));
#else
  shapes.push_back(randomVolume(rng, 60, 72, true));
  shapes.push_back(randomVolume(rng, 60, 72, false));
  shapes.push_back(ballShape(26));  // > 2048 border voxels per thread
#endif
  for (const auto& g : shapes) {
    for (auto rule : {SelectionRule::Raster, SelectionRule::MaxDistance}) {
      const VoxelGrid one = thin(g, rule, 0, 1);
      for (int t : {2, 3, 4}) EXPECT_TRUE(thin(g, rule, 0, t) == one) << t << " threads";
      EXPECT_TRUE(thin(g, rule, 2, 3) == thin(g, rule, 2, 1));
    }
  }
}

}  // namespace
