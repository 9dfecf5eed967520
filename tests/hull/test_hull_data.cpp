// The real captures of ../shared/data (present in CI only; skipped elsewhere).
#include "test_support.h"

#include "topopose/common/error.h"
#include "topopose/hull/cloud_voxelizer.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/postprocess.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/frame_io.h"
#include "topopose/io/rig_io.h"

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace topopose;

namespace {

// Three orthographic projections of a grid side by side, for a person to look at.
void writeProjections(const VoxelGrid& g, const std::string& path) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  cv::Mat xy(ny, nx, CV_8U, cv::Scalar(0)), zy(ny, nz, CV_8U, cv::Scalar(0)),
      xz(nz, nx, CV_8U, cv::Scalar(0));
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (g.at(x, y, z)) {
          xy.at<std::uint8_t>(ny - 1 - y, x) = 255;
          zy.at<std::uint8_t>(ny - 1 - y, z) = 255;
          xz.at<std::uint8_t>(nz - 1 - z, x) = 255;
        }
  const int h = std::max(ny, nz);
  cv::Mat out(h, nx + nz + nx + 4, CV_8U, cv::Scalar(60));
  xy.copyTo(out(cv::Rect(0, 0, nx, ny)));
  zy.copyTo(out(cv::Rect(nx + 2, 0, nz, ny)));
  xz.copyTo(out(cv::Rect(nx + nz + 4, 0, nx, nz)));
  cv::imwrite(path, out);
}

Eigen::Vector3i extent(const VoxelGrid& g) {
  Eigen::Vector3i lo = g.dims(), hi = Eigen::Vector3i::Constant(-1);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) {
      lo = lo.cwiseMin(g.coords(i));
      hi = hi.cwiseMax(g.coords(i));
    }
  return hi - lo + Eigen::Vector3i::Ones();
}

}  // namespace

TEST(RealData, MichaelSamplesBecomeOneSolidBody) {
  TOPOPOSE_REQUIRE_SHARED_DATA("pcl/ism_train_michael.pcd");
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(
      io::readCloud(test::sharedData("pcl/ism_train_michael.pcd")));
  ASSERT_EQ(cloud->size(), 3400u);
  for (int n : {64, 100}) {
    hull::CloudVoxelizer vox;
    vox.setInputCloud(cloud);
    vox.setGridSize(n);
    VoxelGrid g;
    vox.compute(g);
    std::vector<int> labels;
    std::vector<std::size_t> sizes;
    EXPECT_EQ(hull::label26(g, labels, sizes), 1) << "grid " << n;
    VoxelGrid copy = g;
    EXPECT_EQ(hull::fillCavities(copy).first, 0u);
    EXPECT_FALSE(g.touchesBorder());
    // A body ~170 units tall has a volume of roughly 6.5e4 units^3 (65 litres at 1.7 m).
    const double vol = static_cast<double>(g.count()) * std::pow(g.voxelSize(), 3);
    EXPECT_GT(vol, 3.0e4) << "grid " << n;
    EXPECT_LT(vol, 1.6e5) << "grid " << n;
    const hull::HullReport r = hull::postprocessHull(g);
    EXPECT_EQ(r.dropped_components, 0u);
    EXPECT_EQ(r.cavities_filled, 0u);
    EXPECT_FALSE(r.touches_border);
    if (n == 100) {
      writeProjections(g, test::scratchDir("pictures") + "/michael.png");
      // Standing along +z: the hull is as tall as the samples.
      double zmin = 1e30, zmax = -1e30;
      for (const auto& p : cloud->points) {
        zmin = std::min<double>(zmin, p.z);
        zmax = std::max<double>(zmax, p.z);
      }
      EXPECT_NEAR(extent(g).z() * g.voxelSize(), zmax - zmin, 3 * g.voxelSize());
    }
  }
}

TEST(RealData, HandDepthFramesGiveAHandWhoseForearmTouchesTheBorder) {
  const std::string folder = "hand_depth/20210326-230536";
  TOPOPOSE_REQUIRE_SHARED_DATA(folder + "/30.png");
  std::string rig_path = test::sharedData(folder + "/depth_rig.yaml");
  if (!std::filesystem::exists(rig_path)) {
    // The rig of FORMATS.md section 2 for this data, pointing at the shared PNGs.
    rig_path = test::scratchDir("handrig") + "/depth_rig.yaml";
    std::ofstream(rig_path)
        << "%YAML:1.0\n---\nup: [0., -1., 0.]\nvolume: { auto: nearest, size: 0.32 }\n"
           "depth_cameras:\n  - name: sr305\n    image_size: [640, 480]\n"
           "    K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [476.007, 0., 313.683, 0., "
           "476.007, 242.755, 0., 0., 1.]}\n    depth_scale: 0.000125\n"
           "    depth_range: [0.2, 1.5]\n    depth: \""
        << test::sharedData(folder) << "/%d.png\"\n";
  }
  const DepthRig rig = io::readDepthRig(rig_path);
  const std::vector<int> frames = io::depthRigFrames(rig);
  ASSERT_EQ(frames.size(), 8u);
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(64);
  src.setThickness(0.04);
  src.setThreads(2);
  const std::string pictures = test::scratchDir("pictures");
  int clean = 0;
  for (int f : frames) {
    src.setDepthImages(io::readDepthFrame(rig, f));
    VoxelGrid g;
    src.compute(g);
    const double s = g.voxelSize();
    EXPECT_NEAR(s, 0.32 / 64, 1e-12);
    hull::PostprocessOptions o;
    o.incomplete = true;
    const hull::HullReport r = hull::postprocessHull(g, o);
    EXPECT_FALSE(r.empty) << "frame " << f;
    EXPECT_LT(r.dropped_voxels, g.count() / 10) << "frame " << f;
    // An open hand and a piece of forearm: 0.2-2 litres, leaving the cube
    // through one or two border patches. Real frames are not all clean (in
    // one the forearm is lost behind the palm, in another the cube holds
    // part of the body too): most frames must be.
    const double vol = static_cast<double>(g.count()) * s * s * s;
    const bool good = r.touches_border && r.anchors.size() >= 1 && r.anchors.size() <= 2 &&
                      vol > 2e-4 && vol < 2e-3;
    clean += good ? 1 : 0;
    writeProjections(g, pictures + "/hand" + std::to_string(f) + ".png");
    std::printf("frame %d: %zu voxels (%.2f l), %zu anchors, dropped %zu%s\n", f, g.count(),
                vol * 1e3, r.anchors.size(), r.dropped_voxels, good ? "" : "  <- not clean");
  }
  EXPECT_GE(clean, 6);
}

TEST(RealData, DavidEighteenViewsGiveOneStatue) {
  TOPOPOSE_REQUIRE_SHARED_DATA("david/rig.yaml");
  const Rig rig = io::readRig(test::sharedData("david/rig.yaml"));
  ASSERT_EQ(rig.cameras.size(), 18u);
  hull::VisualHullSource src;
  src.setRig(rig);
  src.setGridSize(100);
  src.setThreads(2);
  src.setFrameImages(io::readFrameImages(rig, 0));
  VoxelGrid g;
  src.compute(g);
  const std::size_t raw = g.count();
  const hull::HullReport r = hull::postprocessHull(g);
  EXPECT_FALSE(r.empty);
  EXPECT_FALSE(r.touches_border);
  EXPECT_LT(r.dropped_voxels, raw / 50);  // one statue, a few specks at most
  writeProjections(g, test::scratchDir("pictures") + "/david.png");
  // Standing: much taller along up (+y here) than wide or deep.
  const Eigen::Vector3i e = extent(g);
  EXPECT_GT(e.y(), 2 * e.x());
  EXPECT_GT(e.y(), 2 * e.z());
}
