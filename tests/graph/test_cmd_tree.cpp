// `topopose tree` on small volumes: the written tree is the library's, the
// hull gives tips, --on-cycle abort keeps the cycle, bad input exits 1.
#include "test_support.h"
#include "topopose/graph/skeleton_graph.h"
#include "topopose/io/files.h"
#include "topopose/io/tree_io.h"
#include "topopose/io/volume_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

using topopose::SkeletonTree;
using topopose::VoxelGrid;
using V3i = Eigen::Vector3i;
using V3d = Eigen::Vector3d;

constexpr double kS = 0.025;

void drawLine(VoxelGrid& g, const V3i& a, const V3i& b) {
  const int n = (b - a).cwiseAbs().maxCoeff();
  for (int i = 0; i <= n; ++i) {
    const V3d p = a.cast<double>() + (n ? double(i) / n : 0.0) * (b - a).cast<double>();
    g.set(V3i(int(std::lround(p.x())), int(std::lround(p.y())), int(std::lround(p.z()))), 1);
  }
}

// A Y-shaped skeleton and a hull of radius 3 around it.
struct Volumes {
  VoxelGrid skel{V3i(40, 40, 40), V3d(-0.5, -0.5, 0.0), kS};
  VoxelGrid hull{V3i(40, 40, 40), V3d(-0.5, -0.5, 0.0), kS};
  Volumes() {
    drawLine(skel, V3i(20, 20, 5), V3i(20, 20, 20));
    drawLine(skel, V3i(20, 20, 20), V3i(30, 20, 32));
    drawLine(skel, V3i(20, 20, 20), V3i(10, 20, 32));
    for (std::size_t j = 0; j < skel.size(); ++j) {
      if (!skel[j]) continue;
      const V3i c = skel.coords(j);
      for (int dz = -3; dz <= 3; ++dz)
        for (int dy = -3; dy <= 3; ++dy)
          for (int dx = -3; dx <= 3; ++dx) {
            const V3i p = c + V3i(dx, dy, dz);
            if (hull.contains(p) && dx * dx + dy * dy + dz * dz <= 9) hull.set(p, 1);
          }
    }
  }
};

std::string q(const std::string& s) { return "\"" + s + "\""; }

std::string readAll(const std::string& path) { return topopose::io::readTextFile(path); }

TEST(CmdTree, WritesTheTreeOfTheSkeletonWithTipsFromTheHull) {
  const std::string dir = topopose::test::scratchDir("tree");
  Volumes v;
  topopose::io::writeVolume(v.skel, dir + "/skeleton.pcd");
  topopose::io::writeVolume(v.hull, dir + "/hull.pcd");
  ASSERT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size 0.025 --hull " + q(dir + "/hull.pcd") +
                                            " --out " + q(dir + "/tree.json"),
                                        dir),
            0)
      << readAll(dir + "/stderr.txt");
  const SkeletonTree t = topopose::io::readTree(dir + "/tree.json");
  topopose::graph::TreeOptions o;
  o.hull = &v.hull;
  const SkeletonTree ref = topopose::graph::buildTree(v.skel, o);
  ASSERT_EQ(t.vertices.size(), ref.vertices.size());
  ASSERT_EQ(t.edges.size(), ref.edges.size());
  EXPECT_TRUE(t.isTree());
  // Same vertices (positions, kinds, tips) up to order; same weights.
  for (const auto& r : ref.vertices) {
    const auto it = std::find_if(t.vertices.begin(), t.vertices.end(), [&](const auto& x) {
      return (x.position - r.position).norm() < 1e-4;
    });
    ASSERT_NE(it, t.vertices.end());
    EXPECT_EQ(it->kind, r.kind);
    ASSERT_EQ(it->tip.has_value(), r.tip.has_value());
    if (r.tip) {
      EXPECT_LT((*it->tip - *r.tip).norm(), 1e-4);
      EXPECT_GT((*it->tip - it->position).norm(), 2.0 * kS);  // beyond the skeleton end
    }
  }
  double wt = 0, wr = 0;
  for (const auto& e : t.edges) wt += e.weight;
  for (const auto& e : ref.edges) wr += e.weight;
  EXPECT_NEAR(wt, wr, 1e-5);
  EXPECT_NE(readAll(dir + "/stdout.txt").find("3 ends"), std::string::npos)
      << readAll(dir + "/stdout.txt");
}

TEST(CmdTree, AbortKeepsTheCycleAndBreakCutsIt) {
  const std::string dir = topopose::test::scratchDir("ring");
  VoxelGrid ring(V3i(30, 30, 10), V3d::Zero(), kS);
  drawLine(ring, V3i(5, 4, 5), V3i(20, 4, 5));
  drawLine(ring, V3i(21, 5, 5), V3i(21, 20, 5));
  drawLine(ring, V3i(20, 21, 5), V3i(5, 21, 5));
  drawLine(ring, V3i(4, 20, 5), V3i(4, 5, 5));
  topopose::io::writeVolume(ring, dir + "/ring.pcd");
  ASSERT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/ring.pcd") +
                                            " --voxel-size 0.025 --on-cycle abort --out " +
                                            q(dir + "/abort.json"),
                                        dir),
            0);
  EXPECT_NE(readAll(dir + "/stdout.txt").find("skeleton_has_cycle"), std::string::npos);
  EXPECT_TRUE(topopose::io::readTree(dir + "/abort.json").has_cycle);
  ASSERT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/ring.pcd") +
                                            " --voxel-size 0.025 --out " + q(dir + "/break.json"),
                                        dir),
            0);
  const SkeletonTree t = topopose::io::readTree(dir + "/break.json");
  EXPECT_FALSE(t.has_cycle);
  EXPECT_TRUE(t.isTree());
  EXPECT_EQ(t.cycles_broken, 1);
  EXPECT_EQ(t.cycle_cuts.size(), 1u);
}

TEST(CmdTree, BorderAnchorsNeedTheHullAndMakeInfiniteEdges) {
  const std::string dir = topopose::test::scratchDir("anchors");
  Volumes v;
  // Cut the hull flat at the bottom of the trunk: the limb leaves the box.
  for (std::size_t i = 0; i < v.hull.size(); ++i)
    if (v.hull.coords(i).z() < 5) v.hull[i] = 0;
  topopose::io::writeVolume(v.skel, dir + "/skeleton.pcd");
  topopose::io::writeVolume(v.hull, dir + "/hull.pcd");
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size 0.025 --anchors border --out " +
                                            q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_NE(readAll(dir + "/stderr.txt").find("--hull"), std::string::npos);
  ASSERT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size 0.025 --anchors border --hull " +
                                            q(dir + "/hull.pcd") + " --out " + q(dir + "/t.json"),
                                        dir),
            0)
      << readAll(dir + "/stderr.txt");
  const SkeletonTree t = topopose::io::readTree(dir + "/t.json");
  int anchors = 0, infinite = 0;
  for (const auto& x : t.vertices) anchors += x.anchor ? 1 : 0;
  for (const auto& e : t.edges) infinite += e.infinite ? 1 : 0;
  EXPECT_EQ(anchors, 1);
  EXPECT_EQ(infinite, 1);
}

TEST(CmdTree, BadInputExitsOneWithAMessage) {
  const std::string dir = topopose::test::scratchDir("bad");
  Volumes v;
  topopose::io::writeVolume(v.skel, dir + "/skeleton.pcd");
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size -1 --out " + q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_NE(readAll(dir + "/stderr.txt").find("--voxel-size"), std::string::npos);
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/missing.pcd") +
                                            " --voxel-size 0.025 --out " + q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size 0.025 --on-cycle maybe --out " +
                                            q(dir + "/t.json"),
                                        dir),
            1);
  // A hull on another lattice (shifted by a third of a voxel).
  VoxelGrid shifted(v.hull.dims(), v.hull.origin() + V3d::Constant(kS / 3), kS);
  shifted.data() = v.hull.data();
  topopose::io::writeVolume(shifted, dir + "/hull.pcd");
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size 0.025 --origin -0.5,-0.5,0 --hull " +
                                            q(dir + "/hull.pcd") + " --out " + q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_NE(readAll(dir + "/stderr.txt").find("hull.pcd: its lattice (from its header) goes through"),
            std::string::npos)
      << readAll(dir + "/stderr.txt");
  // Without --origin: each file has its own lattice, and they differ.
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") + " --hull " +
                                            q(dir + "/hull.pcd") + " --out " + q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_NE(readAll(dir + "/stderr.txt").find("skeleton.pcd: its lattice (from its header) goes through"),
            std::string::npos)
      << readAll(dir + "/stderr.txt");
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size 0.025 --origin 1,2 --out " +
                                            q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_NE(readAll(dir + "/stderr.txt").find("--origin"), std::string::npos);
  // --model aligns the trees of the hull's skeleton: it needs the hull, and
  // run removes the stumps of its cuts.
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") +
                                            " --voxel-size 0.025 --model human --out " +
                                            q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_NE(readAll(dir + "/stderr.txt").find("--model needs --hull"), std::string::npos)
      << readAll(dir + "/stderr.txt");
  topopose::io::writeVolume(v.hull, dir + "/hull0.pcd");
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") + " --hull " +
                                            q(dir + "/hull0.pcd") +
                                            " --model human --keep-stumps --out " + q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_NE(readAll(dir + "/stderr.txt").find("--keep-stumps: not with --model"), std::string::npos)
      << readAll(dir + "/stderr.txt");
  EXPECT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") + " --hull " +
                                            q(dir + "/hull0.pcd") + " --model no_such_model --out " +
                                            q(dir + "/t.json"),
                                        dir),
            1);
  EXPECT_EQ(topopose::test::runTopopose("tree --help", dir), 0);
  EXPECT_NE(readAll(dir + "/stdout.txt").find("Example"), std::string::npos);
}

// With a model, the tree of a skeleton without loops is its only tree, and
// the summary says how the model took it.
TEST(CmdTree, AModelSaysHowItTookTheTree) {
  const std::string dir = topopose::test::scratchDir("tree-model");
  Volumes v;
  topopose::io::writeVolume(v.skel, dir + "/skeleton.pcd");
  topopose::io::writeVolume(v.hull, dir + "/hull.pcd");
  ASSERT_EQ(topopose::test::runTopopose("tree --in " + q(dir + "/skeleton.pcd") + " --hull " +
                                            q(dir + "/hull.pcd") + " --model human --out " +
                                            q(dir + "/t.json"),
                                        dir),
            0)
      << readAll(dir + "/stderr.txt");
  const std::string said = readAll(dir + "/stdout.txt");
  // A Y has three ends: some of the human's extremities, not all of them.
  EXPECT_NE(said.find("; partial by model \"human\""), std::string::npos) << said;
  const SkeletonTree t = topopose::io::readTree(dir + "/t.json");
  EXPECT_EQ(t.vertices.size(), 4u);
}

}  // namespace
