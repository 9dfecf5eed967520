// Volume files carry their lattice: a grid written is the grid read back,
// an explicit voxel size or origin must agree with the file's, and points
// off the lattice are an error, not voxels moved.
#include "topopose/common/error.h"
#include "topopose/io/volume_io.h"

#include "test_support.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <fstream>

namespace io = topopose::io;
using topopose::InputError;
using topopose::VoxelGrid;

namespace {

VoxelGrid sampleGrid() {
  VoxelGrid g({10, 8, 6}, {0.5, -0.25, 1.0}, 0.05);
  g.set(1, 2, 3, 1);
  g.set(9, 7, 5, 1);
  g.set(4, 4, 4, 1);
  g.set(0, 0, 0, 1);
  return g;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(VolumeLattice, AGridWrittenIsTheGridReadBackBinaryAndAscii) {
  const std::string dir = topopose::test::scratchDir("lattice");
  const VoxelGrid g = sampleGrid();
  for (const bool ascii : {false, true}) {
    const std::string path = dir + (ascii ? "/a.pcd" : "/b.pcd");
    io::writeVolume(g, path, ascii);
    const auto lattice = io::readVolumeLattice(path);
    ASSERT_TRUE(lattice.has_value());
    EXPECT_EQ(lattice->voxel_size, g.voxelSize());
    EXPECT_EQ(lattice->origin, g.origin());
    EXPECT_EQ(lattice->dims, g.dims());
    const VoxelGrid back = io::readVolume(path);
    EXPECT_EQ(back.dims(), g.dims());
    EXPECT_EQ(back.origin(), g.origin());
    EXPECT_EQ(back.voxelSize(), g.voxelSize());
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) EXPECT_EQ(back.at(x, y, z), g.at(x, y, z));
    // PCL reads the file as any PCD: the lattice is a comment to it.
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
    EXPECT_EQ(cloud.size(), 4u);
  }
}

TEST(VolumeLattice, AVoxelSizeOrOriginThatDisagreesWithTheFileIsAnError) {
  const std::string dir = topopose::test::scratchDir("disagree");
  const VoxelGrid g = sampleGrid();
  const std::string path = dir + "/hull.pcd";
  io::writeVolume(g, path);
  EXPECT_EQ(io::readVolume(path, 0.05).dims(), g.dims());
  EXPECT_EQ(io::readVolume(path, 0.0500001).dims(), g.dims());  // as printed with 6 digits
  EXPECT_EQ(errorOf([&] { io::readVolume(path, 0.045); }),
            path + ": its lattice (from its header) has voxel size 0.05, not 0.045 as asked");
  // Another voxel centre of the same lattice is the same lattice.
  const Eigen::Vector3d o = g.origin() + Eigen::Vector3d(3, -2, 7) * 0.05;
  EXPECT_EQ(io::readVolume(path, std::nullopt, o).origin(), g.origin());
  EXPECT_EQ(errorOf([&] { io::readVolume(path, std::nullopt, Eigen::Vector3d(0.01, 0, 0)); }),
            path + ": its lattice (from its header) goes through (0.5, -0.25, 1), not through "
                   "(0.01, 0, 0) as asked");
}

TEST(VolumeLattice, AFileWithoutALatticeNeedsAVoxelSizeThatFitsItsPoints) {
  const std::string dir = topopose::test::scratchDir("foreign");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int i = 0; i < 5; ++i) cloud.push_back(pcl::PointXYZ(0.1f + 0.024f * i, 0.2f, 0.3f));
  const std::string path = dir + "/foreign.pcd";
  ASSERT_EQ(pcl::io::savePCDFileASCII(path, cloud), 0);
  EXPECT_FALSE(io::readVolumeLattice(path).has_value());
  EXPECT_NE(errorOf([&] { io::readVolume(path); }).find("does not declare its lattice"),
            std::string::npos);
  const VoxelGrid g = io::readVolume(path, 0.024, std::nullopt, 1);
  EXPECT_EQ(g.count(), 5u);
  EXPECT_EQ(g.dims(), Eigen::Vector3i(7, 3, 3));
  // 0.022 where the points are 0.024 apart: the second point is 0.09 of a
  // voxel off, the third 0.18 (the skeletonize example).
  EXPECT_NE(errorOf([&] { io::readVolume(path, 0.022); })
                .find(path + ": point 2 (0.148, 0.2, 0.3) is 0.181818"),
            std::string::npos)
      << errorOf([&] { io::readVolume(path, 0.022); });
  EXPECT_NE(errorOf([&] { io::readVolume(path, 0.022); }).find("voxel off the lattice of voxel size 0.022"),
            std::string::npos);
}

TEST(VolumeLattice, AMalformedLatticeOrAPointOutsideItsGridIsAnError) {
  const std::string dir = topopose::test::scratchDir("malformed");
  const VoxelGrid g = sampleGrid();
  const std::string path = dir + "/hull.pcd";
  io::writeVolume(g, path, true);
  const std::string text = readAll(path);
  const std::string tag = "dims 10 8 6";
  ASSERT_NE(text.find(tag), std::string::npos) << text;
  std::string bad = text;
  bad.replace(bad.find(tag), tag.size(), "dims 10 8");
  std::ofstream(dir + "/bad.pcd") << bad;
  EXPECT_NE(errorOf([&] { io::readVolume(dir + "/bad.pcd"); }).find("malformed lattice in its header"),
            std::string::npos);
  std::string small = text;
  small.replace(small.find(tag), tag.size(), "dims 5 8 6");
  std::ofstream(dir + "/small.pcd") << small;
  EXPECT_NE(errorOf([&] { io::readVolume(dir + "/small.pcd"); }).find("is outside the grid its header declares"),
            std::string::npos);
}
