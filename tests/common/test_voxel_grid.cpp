#include "topopose/common/voxel_grid.h"
#include "topopose/common/voxel_grid_pcl.h"
#include "topopose/common/error.h"

#include <gtest/gtest.h>

using topopose::VoxelGrid;

TEST(VoxelGrid, FromBoxPutsNVoxelsOnTheLongestSideAndRoundsTheOthersUp) {
  const VoxelGrid g = VoxelGrid::fromBox({-1.2, -1.2, 0.0}, {1.2, 1.2, 2.2}, 100);
  EXPECT_EQ(g.nz(), 92);  // 2.2 / 0.024 = 91.67 -> 92
  EXPECT_EQ(g.nx(), 100);
  EXPECT_EQ(g.ny(), 100);
  EXPECT_DOUBLE_EQ(g.voxelSize(), 0.024);
  EXPECT_TRUE(g.origin().isApprox(Eigen::Vector3d(-1.188, -1.188, 0.012)));
  EXPECT_TRUE(g.minCorner().isApprox(Eigen::Vector3d(-1.2, -1.2, 0.0)));
  EXPECT_EQ(g.size(), 100u * 100u * 92u);
  EXPECT_EQ(g.count(), 0u);
}

TEST(VoxelGrid, IndexCoordsAndWorldConversionsAreInverse) {
  VoxelGrid g({7, 5, 3}, {1.0, 2.0, 3.0}, 0.5);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3i v = g.coords(i);
    EXPECT_EQ(g.index(v), i);
    EXPECT_EQ(g.toVoxel(g.toWorld(v)), v);
  }
  EXPECT_EQ(g.index(1, 0, 0), 1u);
  EXPECT_EQ(g.index(0, 1, 0), 7u);
  EXPECT_EQ(g.index(0, 0, 1), 35u);
  EXPECT_TRUE(g.toWorld(Eigen::Vector3i(2, 1, 0)).isApprox(Eigen::Vector3d(2.0, 2.5, 3.0)));
  // Nearest centre: a point 0.2 voxel off still snaps to the voxel.
  EXPECT_EQ(g.toVoxel({2.1, 2.4, 3.0}), Eigen::Vector3i(2, 1, 0));
  EXPECT_FALSE(g.contains(7, 0, 0));
  EXPECT_FALSE(g.contains(-1, 0, 0));
  EXPECT_EQ(g.get(-1, 0, 0), 0);
}

TEST(VoxelGrid, RefusesInvalidDims) {
  EXPECT_THROW(VoxelGrid({0, 1, 1}, {0, 0, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(VoxelGrid({1, 1, 1}, {0, 0, 0}, 0.0), std::invalid_argument);
  EXPECT_THROW(VoxelGrid::fromBox({0, 0, 0}, {1, 0, 1}, 10), std::invalid_argument);
}

TEST(VoxelGrid, PaddingKeepsWorldPositionsAndBorderDetection) {
  VoxelGrid g({4, 4, 4}, {0, 0, 0}, 1.0);
  g.set(0, 2, 2, 1);
  EXPECT_TRUE(g.touchesBorder());
  const VoxelGrid p = g.padded(2);
  EXPECT_EQ(p.dims(), Eigen::Vector3i(8, 8, 8));
  EXPECT_EQ(p.count(), 1u);
  EXPECT_TRUE(p.at(2, 4, 4));
  EXPECT_TRUE(p.toWorld(Eigen::Vector3i(2, 4, 4)).isApprox(g.toWorld(Eigen::Vector3i(0, 2, 2))));
  EXPECT_FALSE(p.touchesBorder());
  VoxelGrid inner({4, 4, 4}, {0, 0, 0}, 1.0);
  inner.set(1, 2, 2, 1);
  EXPECT_FALSE(inner.touchesBorder());
  inner.set(1, 2, 3, 1);
  EXPECT_TRUE(inner.touchesBorder());
}

TEST(VoxelGrid, PointCloudRoundTripOnTheLattice) {
  VoxelGrid g({6, 5, 4}, {-1.0, 0.5, 2.0}, 0.25);
  g.set(1, 1, 1, 1);
  g.set(4, 3, 2, 1);
  g.set(5, 4, 3, 1);
  const auto cloud = topopose::toPointCloud(g);
  ASSERT_EQ(cloud.size(), 3u);
  const VoxelGrid back = topopose::fromPointCloud(cloud, 0.25, g.origin());
  // Tight around the points: dims 5x4x3 starting at voxel (1,1,1).
  EXPECT_EQ(back.dims(), Eigen::Vector3i(5, 4, 3));
  EXPECT_EQ(back.count(), 3u);
  for (const auto& p : cloud) {
    const Eigen::Vector3i v = back.toVoxel(p.getVector3fMap().cast<double>());
    ASSERT_TRUE(back.contains(v));
    EXPECT_TRUE(back.at(v));
  }
  const VoxelGrid padded = topopose::fromPointCloud(cloud, 0.25, std::nullopt, 2);
  EXPECT_EQ(padded.dims(), Eigen::Vector3i(9, 8, 7));
  EXPECT_FALSE(padded.touchesBorder());
}

TEST(VoxelGrid, PointCloudWithoutFinitePointsIsRefused) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.push_back(pcl::PointXYZ(nan, nan, nan));
  EXPECT_THROW(topopose::fromPointCloud(cloud, 0.1), topopose::InputError);
  EXPECT_THROW(topopose::fromPointCloud(cloud, -1.0), topopose::InputError);
}
