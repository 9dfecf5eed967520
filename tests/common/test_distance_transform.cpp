// The exact squared distance transform against a brute-force nearest
// background voxel, on dense random grids, sparse blobs far from the faces
// (lines with long empty stretches), objects touching the faces (outside is
// background), and the raw-box entry point; occupiedBounds and cropped.
#include "topopose/common/distance_transform.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace {

using topopose::VoxelGrid;
using V3i = Eigen::Vector3i;

std::uint32_t bruteForce(const VoxelGrid& g, const V3i& p) {
  if (!g.at(p)) return 0;
  long best = 1L << 40;
  for (int z = -1; z <= g.nz(); ++z)
    for (int y = -1; y <= g.ny(); ++y)
      for (int x = -1; x <= g.nx(); ++x)
        if (!g.get(x, y, z)) best = std::min(best, long((V3i(x, y, z) - p).squaredNorm()));
  return static_cast<std::uint32_t>(best);
}

VoxelGrid randomGrid(std::mt19937& rng, const V3i& dims, double p, const V3i& lo, const V3i& hi) {
  VoxelGrid g(dims, Eigen::Vector3d::Zero(), 1.0);
  std::bernoulli_distribution occ(p);
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) g.set(x, y, z, occ(rng) ? 1 : 0);
  return g;
}

TEST(DistanceTransform, MatchesBruteForce) {
  std::mt19937 rng(7);
  std::vector<VoxelGrid> grids;
  for (int trial = 0; trial < 4; ++trial) {  // dense, touching the faces
    const V3i dims(9 + trial, 7, 8 - trial);
    grids.push_back(randomGrid(rng, dims, 0.75, V3i::Zero(), dims - V3i::Ones()));
  }
  grids.push_back(randomGrid(rng, V3i(12, 7, 8), 0.75, V3i(3, 1, 2), V3i(8, 4, 4)));  // a blob inside
  grids.push_back(randomGrid(rng, V3i(20, 18, 16), 0.97, V3i(2, 3, 1), V3i(17, 14, 13)));  // thick
  grids.push_back(randomGrid(rng, V3i(16, 16, 16), 0.08, V3i(0, 0, 0), V3i(15, 15, 15)));  // sparse
  VoxelGrid full(V3i(6, 5, 4), Eigen::Vector3d::Zero(), 1.0);
  std::fill(full.data().begin(), full.data().end(), 1);
  grids.push_back(full);
  grids.emplace_back(V3i(5, 5, 5), Eigen::Vector3d::Zero(), 1.0);  // empty
  for (std::size_t k = 0; k < grids.size(); ++k) {
    const VoxelGrid& g = grids[k];
    const auto d = topopose::squaredDistanceToBackground(g);
    const auto box = topopose::squaredDistanceTransform(g.data().data(), g.nx(), g.ny(), g.nz());
    ASSERT_EQ(d.size(), g.size());
    ASSERT_EQ(box.size(), g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      const V3i p = g.coords(i);
      const std::uint32_t want = bruteForce(g, p);
      ASSERT_EQ(d[i], want) << "grid " << k << ", voxel " << p.transpose();
      ASSERT_EQ(box[i], want) << "grid " << k << ", voxel " << p.transpose() << " (box)";
    }
  }
}

TEST(VoxelGrid, OccupiedBounds) {
  VoxelGrid g(V3i(9, 8, 7), Eigen::Vector3d::Zero(), 1.0);
  V3i lo(-5, -5, -5), hi(-5, -5, -5);
  EXPECT_FALSE(g.occupiedBounds(lo, hi));
  EXPECT_EQ(lo, V3i(-5, -5, -5));
  g.set(4, 3, 2, 1);
  ASSERT_TRUE(g.occupiedBounds(lo, hi));
  EXPECT_EQ(lo, V3i(4, 3, 2));
  EXPECT_EQ(hi, V3i(4, 3, 2));
  g.set(8, 0, 5, 7);
  g.set(0, 7, 3, 1);
  ASSERT_TRUE(g.occupiedBounds(lo, hi));
  EXPECT_EQ(lo, V3i(0, 0, 2));
  EXPECT_EQ(hi, V3i(8, 7, 5));
}

TEST(VoxelGrid, CroppedKeepsWorldPositionsAndIsEmptyBeyondTheGrid) {
  VoxelGrid g(V3i(6, 5, 4), Eigen::Vector3d(1.0, 2.0, 3.0), 0.5);
  g.set(0, 0, 0, 1);
  g.set(5, 4, 3, 1);
  g.set(2, 3, 1, 1);
  const VoxelGrid c = g.cropped(V3i(-2, 1, 0), V3i(3, 7, 1));
  EXPECT_EQ(c.dims(), V3i(6, 7, 2));
  EXPECT_TRUE(c.origin().isApprox(g.toWorld(V3i(-2, 1, 0))));
  EXPECT_EQ(c.count(), 1u);
  EXPECT_EQ(c.at(V3i(2, 3, 1) - V3i(-2, 1, 0)), 1);
  const VoxelGrid far = g.cropped(V3i(10, 10, 10), V3i(11, 11, 11));  // all beyond the grid
  EXPECT_EQ(far.count(), 0u);
}

}  // namespace
