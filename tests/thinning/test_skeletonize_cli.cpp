// `topopose skeletonize`: the same skeleton as the library on the same
// lattice, border anchors, and one-line refusals with exit status 1.
#include "topopose/common/voxel_grid_pcl.h"
#include "topopose/io/volume_io.h"
#include "topopose/thinning/thinning.h"

#include "shapes.h"
#include "test_support.h"
#include "topology_check.h"

#include <pcl/io/pcd_io.h>

#include <fstream>
#include <iterator>
#include <set>
#include <tuple>

namespace {

using namespace topopose;
using namespace topopose::test;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::set<std::tuple<long, long, long>> keys(const VoxelGrid& g, const Eigen::Vector3d& origin,
                                            double s) {
  std::set<std::tuple<long, long, long>> k;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) {
      const Eigen::Vector3d q = (g.toWorld(i) - origin) / s;
      k.emplace(std::lround(q.x()), std::lround(q.y()), std::lround(q.z()));
    }
  return k;
}

TEST(SkeletonizeCommand, SameSkeletonAsTheLibrary) {
  const std::string dir = scratchDir("star");
  VoxelGrid star = starShape(5);
  VoxelGrid g(star.dims(), Eigen::Vector3d(-0.5, 0.25, 2.0), 0.02);
  g.data() = star.data();
  io::writeVolume(g, dir + "/hull.pcd");
  for (const std::string sel : {"raster", "distance"}) {
    const std::string out = dir + "/skel_" + sel + ".pcd";
    ASSERT_EQ(runTopopose("skeletonize --in " + dir + "/hull.pcd --voxel-size 0.02 --origin "
                              "-0.5,0.25,2 --threads 2 --selection " + sel + " --out " + out,
                          dir),
              0)
        << slurp(dir + "/stderr.txt");
    EXPECT_NE(slurp(dir + "/stdout.txt").find("skeleton: "), std::string::npos);
    const VoxelGrid s = io::readVolume(out, 0.02, g.origin(), 1);
    thinning::ThinningOptions o;
    o.selection = sel == "raster" ? thinning::SelectionRule::Raster
                                  : thinning::SelectionRule::MaxDistance;
    const VoxelGrid expected = thinning::skeletonize(g, o);
    EXPECT_EQ(keys(s, g.origin(), 0.02), keys(expected, g.origin(), 0.02)) << sel;
    EXPECT_EQ(curveCounts(s).ends, 5);
  }
}

TEST(SkeletonizeCommand, BorderAnchorsOnTheBorderOfTheHullsGrid) {
  const std::string dir = scratchDir("border");
  // A tapered limb cut flat at x = 0 (it leaves the acquisition space
  // there), widest at the cut, its rounded tip well inside the grid.
  VoxelGrid g = voxelise(Eigen::Vector3i(30, 20, 20), [](const Eigen::Vector3d& p) {
    const double r = 4.0 - 2.0 * std::clamp(p.x(), 0.0, 20.0) / 20.0;
    return (p.x() <= 20 && std::hypot(p.y() - 9.5, p.z() - 9.5) <= r) ||
           (p - Eigen::Vector3d(20, 9.5, 9.5)).norm() <= 2.0;
  });
  io::writeVolume(g, dir + "/hull.pcd");
  // The file carries its grid: one patch on its border, the cut disc.
  ASSERT_EQ(runTopopose("skeletonize --in " + dir + "/hull.pcd --anchors border --out " + dir + "/a.pcd",
                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  EXPECT_NE(slurp(dir + "/stdout.txt").find("1 anchors"), std::string::npos)
      << slurp(dir + "/stdout.txt");
  ASSERT_EQ(runTopopose("skeletonize --in " + dir + "/hull.pcd --out " + dir + "/b.pcd", dir), 0);
  const VoxelGrid a = io::readVolume(dir + "/a.pcd");
  const VoxelGrid b = io::readVolume(dir + "/b.pcd");
  EXPECT_EQ(a.dims(), g.dims());
  // With the anchor the skeleton reaches the cut face x = 0; without, not.
  EXPECT_TRUE(a.at(0, 9, 9) || a.at(0, 10, 10) || a.at(0, 9, 10) || a.at(0, 10, 9));
  for (int y = 0; y < b.ny(); ++y)
    for (int z = 0; z < b.nz(); ++z) EXPECT_FALSE(b.at(0, y, z));
  // The same voxels from another tool, without a lattice: the grid is the
  // bounding box of the points, which the tip touches too.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  topopose::toPointCloud(g, cloud);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/foreign.pcd", cloud), 0);
  ASSERT_EQ(runTopopose("skeletonize --in " + dir + "/foreign.pcd --voxel-size 1 --anchors border "
                        "--out " + dir + "/c.pcd",
                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  EXPECT_NE(slurp(dir + "/stdout.txt").find("2 anchors"), std::string::npos)
      << slurp(dir + "/stdout.txt");
  // A voxel size the file's lattice does not have is refused.
  EXPECT_EQ(runTopopose("skeletonize --in " + dir + "/hull.pcd --voxel-size 0.9 --out " + dir + "/d.pcd",
                        dir),
            1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("has voxel size 1, not 0.9 as asked"), std::string::npos)
      << slurp(dir + "/stderr.txt");
}

TEST(SkeletonizeCommand, RefusesBadInputWithExitStatus1) {
  const std::string dir = scratchDir("bad");
  EXPECT_EQ(runTopopose("skeletonize --in " + dir + "/missing.pcd --voxel-size 1 --out " + dir +
                            "/o.pcd",
                        dir),
            1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("missing.pcd"), std::string::npos);
  io::writeVolume(ballShape(3), dir + "/hull.pcd");
  EXPECT_EQ(runTopopose("skeletonize --in " + dir + "/hull.pcd --voxel-size 0 --out " + dir +
                            "/o.pcd",
                        dir),
            1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--voxel-size"), std::string::npos);
  EXPECT_EQ(runTopopose("skeletonize --in " + dir + "/hull.pcd --voxel-size 1 --origin 1,2 --out " +
                            dir + "/o.pcd",
                        dir),
            1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--origin"), std::string::npos);
  EXPECT_EQ(runTopopose("skeletonize --in " + dir + "/hull.pcd --voxel-size 1 --selection best "
                        "--out " + dir + "/o.pcd",
                        dir),
            1);
  EXPECT_EQ(runTopopose("skeletonize --help", dir), 0);
  EXPECT_NE(slurp(dir + "/stdout.txt").find("Example"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/o.pcd"));
}

}  // namespace
