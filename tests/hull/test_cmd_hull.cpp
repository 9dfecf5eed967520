// topopose hull, end to end: the three inputs, and bad input giving exit 1
// with one line naming what is wrong.
#include "hull_test_util.h"
#include "test_support.h"

#include "topopose/io/depth_rig_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/volume_io.h"

#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace topopose;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A 4-camera capture of a sphere, frame 0.
std::string writeSphereCapture(const std::string& dir) {
  Rig rig = test::ringRig(4, 3.0, 1.0, Eigen::Vector3d(-0.8, -0.8, 0.2),
                          Eigen::Vector3d(0.8, 0.8, 1.8), 320, 240, 250);
  for (const Camera& c : rig.cameras) {
    std::filesystem::create_directories(dir + "/" + c.name);
    cv::imwrite(dir + "/" + c.name + "/000000.png",
                test::sphereSilhouette(c, Eigen::Vector3d(0, 0, 1), 0.4));
  }
  io::writeRig(rig, dir + "/rig.yaml");
  return dir + "/rig.yaml";
}

}  // namespace

TEST(CmdHull, RigGivesTheSphere) {
  const std::string dir = test::scratchDir("rig");
  const std::string rig = writeSphereCapture(dir);
  ASSERT_EQ(test::runTopopose("hull --rig \"" + rig + "\" --grid 40 --out \"" + dir +
                                  "/hull.pcd\"",
                              dir),
            0)
      << readAll(dir + "/stderr.txt");
  const double s = 1.6 / 40;
  const VoxelGrid g = io::readVolume(dir + "/hull.pcd", s);
  const double vol = static_cast<double>(g.count()) * s * s * s;
  const double sphere = 4.0 / 3.0 * M_PI * 0.064;
  EXPECT_GT(vol, sphere);
  EXPECT_LT(vol, 1.35 * sphere);  // 4 views: a loose hull
  EXPECT_NE(readAll(dir + "/stdout.txt").find("voxel size 0.04"), std::string::npos)
      << readAll(dir + "/stdout.txt");
}

// Without --grid, the grid is auto: a ball has no end limb to fit it to, so
// it keeps the first grid, 100, and the message says so.
TEST(CmdHull, TheDefaultGridIsAutoAndSaysWhatItDid) {
  const std::string dir = test::scratchDir("rig-auto");
  const std::string rig = writeSphereCapture(dir);
  ASSERT_EQ(test::runTopopose("hull --rig \"" + rig + "\" --out \"" + dir + "/hull.pcd\"", dir), 0)
      << readAll(dir + "/stderr.txt");
  const std::string out = readAll(dir + "/stdout.txt");
  EXPECT_NE(out.find("grid 100x100x100 (auto: no end limb to measure, grid 100 kept), voxel size 0.016"),
            std::string::npos)
      << out;
}

TEST(CmdHull, DepthRigAndCloudInputs) {
  const std::string dir = test::scratchDir("depth");
  // A flat-fronted slab seen by one depth camera 1 m away.
  DepthRig rig;
  DepthCamera d;
  d.camera.name = "d0";
  d.camera.width = 160;
  d.camera.height = 120;
  d.camera.K << 200, 0, 79.5, 0, 200, 59.5, 0, 0, 1;
  d.depth_scale = 0.001;
  d.depth = "%d.png";
  rig.cameras.push_back(d);
  rig.volume_min = Eigen::Vector3d(-0.3, -0.3, 0.8);
  rig.volume_max = Eigen::Vector3d(0.3, 0.3, 1.4);
  io::writeDepthRig(rig, dir + "/depth_rig.yaml");
  cv::Mat img(120, 160, CV_16U, cv::Scalar(0));
  img(cv::Rect(60, 40, 40, 40)).setTo(1000);
  cv::imwrite(dir + "/5.png", img);
  ASSERT_EQ(test::runTopopose("hull --depth-rig \"" + dir + "/depth_rig.yaml\" --grid 30 "
                              "--thickness 0.1 --out \"" + dir + "/d.pcd\"",
                              dir),
            0)
      << readAll(dir + "/stderr.txt");
  EXPECT_NE(readAll(dir + "/stdout.txt").find("frame 5"), std::string::npos);
  const VoxelGrid g = io::readVolume(dir + "/d.pcd", 0.02);
  // 40 px at 1 m with f = 200: 0.2 m square, 0.1 m deep (+ half a voxel in front).
  EXPECT_NEAR(static_cast<double>(g.count()), 10.0 * 10 * 5.5, 60.0);
  // Without --thickness, the model's default, as in run: 0.04 for the hand
  // (3 voxels deep), 0.3 for a body; each pixel's own thickness is capped
  // by it, and a 0.2 m square is at most about 0.2 m deep.
  auto depthVoxels = [&](const std::string& extra) {
    EXPECT_EQ(test::runTopopose("hull --depth-rig \"" + dir + "/depth_rig.yaml\" --grid 30 " + extra +
                                    " --out \"" + dir + "/m.pcd\"",
                                dir),
              0)
        << readAll(dir + "/stderr.txt");
    return static_cast<double>(io::readVolume(dir + "/m.pcd", 0.02).count());
  };
  EXPECT_EQ(depthVoxels("--model hand"), depthVoxels("--thickness 0.04"));
  EXPECT_EQ(depthVoxels("--model human"), depthVoxels("--thickness 0.3"));
  EXPECT_GT(depthVoxels("--model human"), 2.5 * depthVoxels("--model hand"));
  EXPECT_LT(depthVoxels("--model human"), 10.0 * 10 * 11.5);
  EXPECT_EQ(depthVoxels(""), depthVoxels("--model human"));

  // Clouds: two files of one frame, merged.
  pcl::PointCloud<pcl::PointXYZ> a, b;
  for (int i = 0; i < 600; ++i) {
    const double z = 1 - 2 * (i + 0.5) / 600, r = std::sqrt(1 - z * z), phi = i * 2.39996;
    auto& c = (i % 2 ? a : b);
    c.push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(phi)),
                              static_cast<float>(r * std::sin(phi)), static_cast<float>(z)));
  }
  pcl::io::savePCDFileBinaryCompressed(dir + "/a.pcd", a);
  pcl::io::savePCDFileASCII(dir + "/b.pcd", b);
  ASSERT_EQ(test::runTopopose("hull --cloud \"" + dir + "/a.pcd," + dir + "/b.pcd\" --grid 20 "
                              "--out \"" + dir + "/c.pcd\"",
                              dir),
            0)
      << readAll(dir + "/stderr.txt");
  const VoxelGrid c = io::readVolume(dir + "/c.pcd");  // its own lattice (about 0.1)
  EXPECT_NEAR(c.voxelSize(), 0.1, 0.002);
  EXPECT_NEAR(static_cast<double>(c.count()) * 1e-3 / (4.0 / 3.0 * M_PI), 1.0, 0.3);
  // A crop box: only the upper half.
  ASSERT_EQ(test::runTopopose("hull --cloud \"" + dir + "/a.pcd\" --cloud \"" + dir +
                              "/b.pcd\" --grid 20 --box -1.5,-1.5,0,1.5,1.5,1.5 --out \"" +
                              dir + "/top.pcd\"",
                              dir),
            0)
      << readAll(dir + "/stderr.txt");
  pcl::PointCloud<pcl::PointXYZ> top;
  ASSERT_EQ(pcl::io::loadPCDFile(dir + "/top.pcd", top), 0);
  ASSERT_GT(top.size(), 10u);
  for (const auto& p : top) EXPECT_GE(p.z, 0.0f);
}

TEST(CmdHull, BadInputIsExitOneWithOneLine) {
  const std::string dir = test::scratchDir("bad");
  const std::string rig = writeSphereCapture(dir);
  {
    std::ofstream(dir + "/corrupt.pcd") << "# .PCD v.7\nVERSION .7\nFIELDS x y z\nSIZE 4 4 4\n"
                                           "TYPE F F F\nCOUNT 1 1 1\nWIDTH 9\nHEIGHT 1\n"
                                           "POINTS 9\nDATA binary\nxx";
  }
  std::filesystem::remove(dir + "/cam02/000000.png");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"hull --rig \"" + rig + "\" --frame 0 --out x.pcd", "cam02/000000.png"},
      {"hull --cloud \"" + dir + "/corrupt.pcd\" --out x.pcd", "corrupt.pcd"},
      {"hull --cloud \"" + dir + "/none.ply\" --out x.pcd", "none.ply"},
      {"hull --rig \"" + rig + "\" --cloud a.pcd --out x.pcd", "exactly one input"},
      {"hull --cloud \"" + dir + "/corrupt.pcd\" --box 1,2,3 --out x.pcd", "--box"},
      {"hull --depth-rig \"" + dir + "/nothere.yaml\" --out x.pcd", "nothere.yaml"},
      {"hull --depth-rig \"" + dir + "/nothere.yaml\" --model dragon --out x.pcd", "dragon"},
  };
  for (const auto& [args, needle] : cases) {
    EXPECT_EQ(test::runTopopose(args, dir), 1) << args;
    const std::string err = readAll(dir + "/stderr.txt");
    EXPECT_NE(err.find(needle), std::string::npos) << args << "\n" << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}
