#include "topopose/hull/postprocess.h"

#include <gtest/gtest.h>

using topopose::VoxelGrid;
using namespace topopose::hull;

namespace {
VoxelGrid grid(int n) { return VoxelGrid(Eigen::Vector3i(n, n, n), Eigen::Vector3d(0, 0, 0), 1.0); }
void box(VoxelGrid& g, Eigen::Vector3i lo, Eigen::Vector3i hi, std::uint8_t v = 1) {
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) g.set(x, y, z, v);
}
bool contains(const VoxelGrid& big, const VoxelGrid& small) {
  for (std::size_t i = 0; i < small.size(); ++i)
    if (small[i] && !big[i]) return false;
  return true;
}
}  // namespace

TEST(Morphology, ClosingBridgesGapsUpToTwiceTheRadius) {
  for (int gap = 1; gap <= 4; ++gap) {
    VoxelGrid g = grid(20);
    box(g, {2, 8, 8}, {7, 10, 10});
    box(g, {8 + gap, 8, 8}, {14 + gap, 10, 10});
    const VoxelGrid before = g;
    closeHull(g, 1);
    EXPECT_TRUE(contains(g, before));
    EXPECT_EQ(g.at(8, 9, 9) != 0, gap <= 2) << "gap " << gap;
    VoxelGrid g2 = before;
    closeHull(g2, 2);
    EXPECT_EQ(g2.at(8, 9, 9) != 0, gap <= 4) << "gap " << gap;
  }
}

TEST(Morphology, ClosingKeepsBoxesAndBorderObjects) {
  VoxelGrid g = grid(12);
  box(g, {0, 0, 0}, {5, 11, 4});  // touches several faces of the grid
  const VoxelGrid before = g;
  EXPECT_EQ(closeHull(g, 1), 0u);
  EXPECT_EQ(g, before);
  EXPECT_EQ(closeHull(g, 3), 0u);
  EXPECT_EQ(g, before);
}

TEST(Morphology, ClosingFillsASmallHandle) {
  // A square ring (a handle) with a 1x1 hole, 3 voxels thick: closing fills the hole.
  VoxelGrid g = grid(12);
  box(g, {3, 3, 4}, {7, 7, 6});
  box(g, {5, 5, 4}, {5, 5, 6}, 0);
  closeHull(g, 1);
  EXPECT_TRUE(g.at(5, 5, 5));
  // A big hole (5x5) stays open.
  VoxelGrid h = grid(16);
  box(h, {2, 2, 4}, {10, 10, 6});
  box(h, {4, 4, 4}, {8, 8, 6}, 0);
  closeHull(h, 1);
  EXPECT_FALSE(h.at(6, 6, 5));
}

TEST(Morphology, DilateErodeAreCubes) {
  VoxelGrid g = grid(9);
  g.set(4, 4, 4, 1);
  dilate(g, 2);
  EXPECT_EQ(g.count(), 125u);
  EXPECT_TRUE(g.at(2, 6, 2));
  EXPECT_FALSE(g.at(1, 4, 4));
  erode(g, 2);
  EXPECT_EQ(g.count(), 1u);
  EXPECT_TRUE(g.at(4, 4, 4));
}

TEST(Components, LargestKeptWith26Connectivity) {
  VoxelGrid g = grid(12);
  box(g, {1, 1, 1}, {3, 3, 3});   // 27
  g.set(4, 4, 4, 1);              // corner-adjacent: same component
  box(g, {7, 7, 7}, {8, 8, 8});   // 8, separate
  g.set(10, 1, 1, 1);             // 1, separate
  std::vector<int> labels;
  std::vector<std::size_t> sizes;
  EXPECT_EQ(label26(g, labels, sizes), 3);
  const auto [c, v] = keepLargestComponent(g);
  EXPECT_EQ(c, 2u);
  EXPECT_EQ(v, 9u);
  EXPECT_EQ(g.count(), 28u);
  EXPECT_TRUE(g.at(4, 4, 4));
}

TEST(Cavities, HollowBoxIsFilledAndOpenCupIsNot) {
  VoxelGrid g = grid(10);
  box(g, {1, 1, 1}, {7, 7, 7});
  box(g, {2, 2, 2}, {6, 6, 6}, 0);
  const auto [p, v] = fillCavities(g);
  EXPECT_EQ(p, 1u);
  EXPECT_EQ(v, 125u);
  EXPECT_EQ(g.count(), 343u);
  // Two separate pockets.
  VoxelGrid two = grid(12);
  box(two, {1, 1, 1}, {10, 5, 5});
  two.set(3, 3, 3, 0);
  two.set(8, 3, 3, 0);
  EXPECT_EQ(fillCavities(two).first, 2u);
  // A pocket that touches the outside only diagonally is still a cavity
  // (background is 6-connected)... and one with a face opening is not.
  VoxelGrid cup = grid(10);
  box(cup, {1, 1, 1}, {7, 7, 7});
  box(cup, {2, 2, 2}, {6, 6, 7}, 0);  // open at the top
  EXPECT_EQ(fillCavities(cup).first, 0u);
}

TEST(Anchors, OneAnchorPerBorderComponentAtItsCentre) {
  VoxelGrid g = grid(11);
  box(g, {4, 4, 0}, {6, 6, 10});  // a 3x3 bar through the bottom and the top
  box(g, {0, 0, 4}, {0, 1, 5});   // touches the x = 0 face, 2x2 patch
  const auto a = borderAnchors(g);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], Eigen::Vector3i(5, 5, 0));
  EXPECT_EQ(a[2], Eigen::Vector3i(5, 5, 10));
  // The 2x2 patch has its centroid between voxels: the tie goes to the lowest index.
  EXPECT_EQ(a[1], Eigen::Vector3i(0, 0, 4));
}

TEST(Postprocess, IncompleteModelGetsPaddedAnchorsAndTheReport) {
  VoxelGrid g = grid(11);
  box(g, {4, 4, 0}, {6, 6, 8});   // a bar leaving through the bottom
  box(g, {3, 3, 5}, {7, 7, 7});   // a "palm"
  box(g, {4, 4, 6}, {6, 6, 6}, 0);  // with a cavity inside... (the 3x3x1 inside of 5x5x3)
  g.set(9, 9, 9, 1);              // a speck
  PostprocessOptions o;
  o.incomplete = true;
  o.closing = 0;
  const VoxelGrid before = g;
  const HullReport r = postprocessHull(g, o);
  EXPECT_EQ(r.dropped_components, 1u);
  EXPECT_EQ(r.dropped_voxels, 1u);
  EXPECT_EQ(r.cavities_filled, 1u);
  EXPECT_EQ(r.cavity_voxels, 9u);
  EXPECT_TRUE(r.touches_border);
  EXPECT_FALSE(r.empty);
  ASSERT_EQ(r.anchors.size(), 1u);
  EXPECT_EQ(r.anchors[0], Eigen::Vector3i(7, 7, 2));  // (5, 5, 0) + pad 2
  EXPECT_EQ(g.dims(), Eigen::Vector3i(15, 15, 15));
  EXPECT_TRUE(g.at(r.anchors[0]));
  // Padding does not move voxels in the world.
  EXPECT_TRUE(g.toWorld(Eigen::Vector3i(7, 7, 2)).isApprox(before.toWorld(Eigen::Vector3i(5, 5, 0))));
  EXPECT_FALSE(g.touchesBorder());
}

TEST(Postprocess, CompleteModelFlagsBorderAndEmpty) {
  VoxelGrid g = grid(8);
  box(g, {0, 2, 2}, {3, 4, 4});
  HullReport r = postprocessHull(g);
  EXPECT_TRUE(r.touches_border);
  EXPECT_TRUE(r.anchors.empty());  // complete model: no anchors
  VoxelGrid e = grid(8);
  r = postprocessHull(e);
  EXPECT_TRUE(r.empty);
  EXPECT_FALSE(r.touches_border);
  EXPECT_EQ(e.dims(), Eigen::Vector3i(12, 12, 12));
  VoxelGrid inner = grid(8);
  box(inner, {2, 2, 2}, {5, 5, 5});
  r = postprocessHull(inner);
  EXPECT_FALSE(r.touches_border);
  EXPECT_EQ(inner.count(), 64u);
}
