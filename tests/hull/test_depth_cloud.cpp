#include "hull_test_util.h"
#include "test_support.h"

#include "topopose/common/error.h"
#include "topopose/hull/cloud_voxelizer.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/postprocess.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/frame_io.h"

#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace topopose;

namespace {

constexpr double kScale = 0.0001;  // 0.1 mm per raw unit
// Far enough that the perspective flare of the carved region behind the
// box's front face (thickness * 0.1 / 2.5) stays under one voxel.
const Eigen::Vector3d kBoxMin(-0.1, -0.08, 2.5), kBoxMax(0.1, 0.08, 2.6);

DepthCamera frontCamera() {
  DepthCamera d;
  d.camera.name = "front";
  d.camera.width = 320;
  d.camera.height = 240;
  d.camera.K << 1000, 0, 159.5, 0, 1000, 119.5, 0, 0, 1;
  d.depth_scale = kScale;
  d.depth = "front/%d.png";
  return d;
}

// First hit of the pixel-centre ray with an axis-aligned box (slab method).
std::optional<double> hitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                             const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double t0 = 0, t1 = 1e30;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < lo[a] || o[a] > hi[a]) return std::nullopt;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return std::nullopt;
  return t0;
}

cv::Mat boxDepth(const Camera& cam) {
  cv::Mat img(cam.height, cam.width, CV_16U, cv::Scalar(0));
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      Eigen::Vector3d o, d;
      test::pixelRay(cam, u, v, o, d);
      const auto t = hitBox(o, d, kBoxMin, kBoxMax);
      if (!t) continue;
      const double z = (cam.R * (o + *t * d) + cam.t).z();
      img.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(z / kScale));
    }
  return img;
}

// Every voxel whose centre is inside the box shrunk by `in` is occupied, and
// every occupied voxel lies in the box grown by `out`.
void expectBox(const VoxelGrid& g, double in, double out) {
  std::size_t missing = 0, extra = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = g.toWorld(i);
    const bool inner = (p.array() > kBoxMin.array() + in).all() &&
                       (p.array() < kBoxMax.array() - in).all();
    const bool outer = (p.array() >= kBoxMin.array() - out).all() &&
                       (p.array() <= kBoxMax.array() + out).all();
    if (inner && !g[i]) ++missing;
    if (!outer && g[i] && extra++ < 3) ADD_FAILURE() << "extra voxel at " << p.transpose();
    if (inner && !g[i] && missing < 3) ADD_FAILURE() << "missing voxel at " << p.transpose();
  }
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(extra, 0u);
}

DepthRig boxRig() {
  DepthRig rig;
  rig.up = Eigen::Vector3d(0, -1, 0);
  rig.volume_min = Eigen::Vector3d(-0.15, -0.15, 2.45);
  rig.volume_max = Eigen::Vector3d(0.15, 0.15, 2.68);
  rig.cameras.push_back(frontCamera());
  rig.cameras[0].thickness = 0.1;
  return rig;
}

}  // namespace

TEST(DepthHull, BoxFromOneDepthImageToAVoxel) {
  const DepthRig rig = boxRig();
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(60);
  EXPECT_TRUE(src.getShapedThickness());
  src.setShapedThickness(false);  // the rig's thickness everywhere
  src.setDepthImages({boxDepth(rig.cameras[0].camera)});
  VoxelGrid g;
  src.compute(g);
  const double s = g.voxelSize();
  expectBox(g, 0.0, s);
  EXPECT_FALSE(g.touchesBorder());
}

TEST(DepthHull, TwoOpposedCamerasCarveTheBoxWithALargeThickness) {
  DepthRig rig = boxRig();
  rig.cameras[0].thickness = 1.0;
  DepthCamera back = frontCamera();
  back.camera.name = "back";
  back.thickness = 1.0;
  back.camera = test::lookAt("back", Eigen::Vector3d(0, 0, 5.1), Eigen::Vector3d(0, 0, 2.55),
                             Eigen::Vector3d(0, -1, 0), 320, 240, 1000);
  rig.cameras.push_back(back);
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(60);
  src.setThreads(2);
  src.setShapedThickness(false);
  src.setDepthImages({boxDepth(rig.cameras[0].camera), boxDepth(rig.cameras[1].camera)});
  VoxelGrid g;
  src.compute(g);
  expectBox(g, 0.0, g.voxelSize());
}

// The carving rule of depth_hull.h, voxel by voxel, against compute() (which
// tests only the voxels of a row within the depths the images hold): two
// oblique cameras, so that every lattice axis changes a voxel's depth, each
// pixel its own thickness. A voxel the rule puts clearly inside (or outside:
// by more than a micrometre of depth and a thousandth of a pixel) must be so
// in the hull.
TEST(DepthHull, EveryVoxelFollowsTheCarvingRule) {
  DepthRig rig = boxRig();
  rig.cameras.clear();
  const Eigen::Vector3d centre = 0.5 * (kBoxMin + kBoxMax), up(0, -1, 0);
  const Eigen::Vector3d at[2] = {{1.2, -0.5, 0.4}, {-1.0, 0.7, 0.6}};
  for (int k = 0; k < 2; ++k) {
    DepthCamera dc = frontCamera();
    dc.camera = test::lookAt("oblique" + std::to_string(k), at[k], centre, up, 320, 240, 900);
    dc.thickness = 0.06;
    rig.cameras.push_back(dc);
  }
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(70);
  std::vector<cv::Mat> raw, depth, thick;
  for (const DepthCamera& dc : rig.cameras) {
    raw.push_back(boxDepth(dc.camera));
    cv::Mat f;
    raw.back().convertTo(f, CV_32F, kScale);
    depth.push_back(hull::filterDepth(f));
    thick.push_back(hull::shapedThickness(depth.back(), dc.camera, *dc.thickness));
  }
  src.setDepthImages(raw);
  VoxelGrid g;
  src.compute(g);
  const double half = 0.5 * g.voxelSize(), eps = 1e-6, px = 1e-3;
  std::size_t in = 0, out = 0, wrong = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = g.toWorld(i);
    bool surely_in = true, surely_out = false;
    for (std::size_t k = 0; k < rig.cameras.size() && !surely_out; ++k) {
      const Camera& c = rig.cameras[k].camera;
      const Eigen::Vector3d xc = c.R * p + c.t;
      const Eigen::Vector3d h = c.K * xc;
      const double u = h.x() / h.z(), v = h.y() / h.z();
      const double iu = std::floor(u + 0.5), iv = std::floor(v + 0.5);
      const bool clear = std::abs(u + 0.5 - std::round(u + 0.5)) > px &&
                         std::abs(v + 0.5 - std::round(v + 0.5)) > px;
      if (!clear) {
        surely_in = false;
        continue;
      }
      if (iu < 0 || iv < 0 || iu >= c.width || iv >= c.height) {
        surely_out = true;
        break;
      }
      const double d = depth[k].at<float>(static_cast<int>(iv), static_cast<int>(iu));
      const double t = thick[k].at<float>(static_cast<int>(iv), static_cast<int>(iu));
      if (!(d > 0) || xc.z() < d - half - eps || xc.z() > d + t + eps)
        surely_out = true;
      else if (xc.z() < d - half + eps || xc.z() > d + t - eps)
        surely_in = false;
    }
    if (surely_out) {
      ++out;
      if (g[i] && wrong++ < 3) ADD_FAILURE() << "occupied, yet outside: " << p.transpose();
    } else if (surely_in) {
      ++in;
      if (!g[i] && wrong++ < 3) ADD_FAILURE() << "empty, yet inside: " << p.transpose();
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(in, 2000u);  // the cameras' slabs meet in the box
  EXPECT_GT(out, g.size() / 2);
}

namespace {

// A cylinder of radius 5 cm along y (|y| <= 8 cm), axis 2.55 m in front of
// the camera: seen side on, 20 pixels of radius.
constexpr double kCylR = 0.05, kCylHalf = 0.08, kCylZ = 2.55;

cv::Mat cylinderDepth(const Camera& cam) {
  cv::Mat img(cam.height, cam.width, CV_16U, cv::Scalar(0));
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      Eigen::Vector3d o, d;
      test::pixelRay(cam, u, v, o, d);
      // |(o + t d) - axis|^2 = r^2 in x and z.
      const double ox = o.x(), oz = o.z() - kCylZ;
      const double a = d.x() * d.x() + d.z() * d.z(), b = 2 * (ox * d.x() + oz * d.z()),
                   c = ox * ox + oz * oz - kCylR * kCylR;
      const double disc = b * b - 4 * a * c;
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const Eigen::Vector3d p = o + t * d;
      if (std::abs(p.y()) > kCylHalf) continue;
      img.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(p.z() / kScale));
    }
  return img;
}

double volumeOf(const VoxelGrid& g) {
  return static_cast<double>(g.count()) * std::pow(g.voxelSize(), 3);
}

}  // namespace

// One depth image of a cylinder seen side on: each pixel's own thickness
// (the chord of the round limb through it) gives the cylinder's volume, a
// fixed thickness a slab.
TEST(DepthHull, ShapedThicknessGivesACylinderItsVolume) {
  DepthRig rig = boxRig();
  rig.cameras[0].thickness = 0.15;  // the cap: more than the cylinder's 0.1
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(100);  // 2.3 mm voxels
  src.setDepthImages({cylinderDepth(rig.cameras[0].camera)});
  VoxelGrid g;
  src.compute(g);
  const double truth = M_PI * kCylR * kCylR * 2 * kCylHalf;
  EXPECT_NEAR(volumeOf(g) / truth, 1.0, 0.08) << volumeOf(g) << " vs " << truth;
  // Inside is inside (but for a radius from the ends, where the silhouette's
  // edge is near and the chord shorter), and nothing lies a voxel and a half
  // off the cylinder.
  std::size_t missing = 0, extra = 0;
  const double s = g.voxelSize();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = g.toWorld(i);
    const double r = std::hypot(p.x(), p.z() - kCylZ);
    if (r < kCylR - 1.5 * s && std::abs(p.y()) < kCylHalf - kCylR && !g[i]) ++missing;
    if ((r > kCylR + 1.5 * s || std::abs(p.y()) > kCylHalf + 1.5 * s) && g[i]) ++extra;
  }
  EXPECT_LT(missing, g.count() / 200) << "of " << g.count();
  EXPECT_LT(extra, g.count() / 50) << "of " << g.count();

  src.setShapedThickness(false);
  VoxelGrid slab;
  src.compute(slab);
  EXPECT_GT(volumeOf(slab) / truth, 1.5);
}

// A box seen face on, 0.1 m deep (the cap): its middle is carved to the
// cap, its rim (where the round-limb chord is under 0.1 m) thinner; nothing
// outside it.
TEST(DepthHull, ShapedThicknessKeepsABoxInsideItsVolume) {
  const DepthRig rig = boxRig();  // thickness 0.1: the box's depth
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(60);
  src.setDepthImages({boxDepth(rig.cameras[0].camera)});
  VoxelGrid g;
  src.compute(g);
  const double s = g.voxelSize();
  // The chord reaches 0.1 m 1.8 cm from the sides (2 sqrt(2 R e - e^2), R =
  // 8 cm): inside that, the box is whole.
  const double rim = 0.018 + s;
  std::size_t missing = 0, extra = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = g.toWorld(i);
    const bool core = p.x() > kBoxMin.x() + rim && p.x() < kBoxMax.x() - rim &&
                      p.y() > kBoxMin.y() + rim && p.y() < kBoxMax.y() - rim &&
                      p.z() > kBoxMin.z() && p.z() < kBoxMax.z();
    const bool outer = (p.array() >= kBoxMin.array() - s).all() && (p.array() <= kBoxMax.array() + s).all();
    if (core && !g[i]) ++missing;
    if (!outer && g[i]) ++extra;
  }
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(extra, 0u);
  const double truth = (kBoxMax - kBoxMin).prod();
  EXPECT_GT(volumeOf(g) / truth, 0.8);
  EXPECT_LT(volumeOf(g) / truth, 1.05);
}

// filterDepth: a hole in a surface is filled, a pixel flying between two
// surfaces and a lone pixel are dropped, a spike is smoothed away, and the
// edge between the surfaces stays where it is.
TEST(DepthHull, FilterFillsHolesAndDropsFlyingPixels) {
  cv::Mat d(20, 20, CV_32F, cv::Scalar(0));
  d(cv::Rect(0, 0, 10, 16)).setTo(1.0f);   // a near surface
  d(cv::Rect(10, 0, 10, 16)).setTo(1.5f);  // a far one beside it
  d.at<float>(5, 4) = 0;                   // a hole
  d.at<float>(8, 3) = 1.03f;               // a spike on the near surface
  d.at<float>(12, 10) = 1.25f;             // flying between the two
  d.at<float>(19, 19) = 2.0f;              // alone
  const cv::Mat f = hull::filterDepth(d);
  EXPECT_FLOAT_EQ(f.at<float>(5, 4), 1.0f);
  EXPECT_FLOAT_EQ(f.at<float>(8, 3), 1.0f);
  EXPECT_EQ(f.at<float>(12, 10), 0.0f);
  EXPECT_EQ(f.at<float>(19, 19), 0.0f);
  for (int v = 1; v < 15; ++v) {
    EXPECT_FLOAT_EQ(f.at<float>(v, 9), 1.0f) << v;
    EXPECT_FLOAT_EQ(f.at<float>(v, 11), 1.5f) << v;
  }
  EXPECT_EQ(f.at<float>(17, 5), 0.0f);  // no return stays so
}

TEST(DepthHull, DepthRangeAndSizeChecks) {
  DepthRig rig = boxRig();
  rig.cameras[0].depth_range = std::make_pair(0.2, 2.45);  // the box is beyond
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(30);
  src.setDepthImages({boxDepth(rig.cameras[0].camera)});
  VoxelGrid g;
  src.compute(g);
  EXPECT_EQ(g.count(), 0u);
  EXPECT_THROW(src.setDepthImages({cv::Mat(10, 10, CV_16U, cv::Scalar(0))}), InputError);
  EXPECT_THROW(src.setDepthImages({cv::Mat(240, 320, CV_8U, cv::Scalar(0))}), InputError);
}

TEST(DepthHull, AutoVolumeCentresOnTheNearestBlob) {
  DepthRig rig = boxRig();
  rig.auto_volume = true;
  rig.auto_size = 0.3;
  const Camera& cam = rig.cameras[0].camera;
  cv::Mat img = boxDepth(cam);
  img.setTo(cv::Scalar(40000), img == 0);  // a wall at 4 m behind the box
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(40);
  src.setDepthImages({img});
  const auto [lo, hi] = src.volume();
  EXPECT_NEAR((hi - lo).x(), 0.3, 1e-9);
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  EXPECT_NEAR(c.x(), 0.0, 0.02);
  EXPECT_NEAR(c.y(), 0.0, 0.02);
  EXPECT_NEAR(c.z(), 2.5, 0.03);  // the front face the sensor sees
  VoxelGrid g;
  src.compute(g);
  EXPECT_GT(g.count(), 100u);
  src.setDepthImages({cv::Mat(240, 320, CV_16U, cv::Scalar(0))});
  EXPECT_THROW(src.volume(), InputError);
}

TEST(DepthRigIo, RoundTripAndErrors) {
  const std::string dir = test::scratchDir("depthrig");
  DepthRig rig = boxRig();
  rig.cameras[0].depth_range = std::make_pair(0.2, 2.9);
  io::writeDepthRig(rig, dir + "/depth_rig.yaml");
  const DepthRig back = io::readDepthRig(dir + "/depth_rig.yaml");
  ASSERT_EQ(back.cameras.size(), 1u);
  EXPECT_TRUE(back.cameras[0].camera.K.isApprox(rig.cameras[0].camera.K));
  EXPECT_DOUBLE_EQ(back.cameras[0].depth_scale, kScale);
  EXPECT_DOUBLE_EQ(*back.cameras[0].thickness, 0.1);
  EXPECT_DOUBLE_EQ(back.cameras[0].depth_range->second, 2.9);
  EXPECT_TRUE(back.up.isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_EQ(io::depthFramePath(back, back.cameras[0], 7), dir + "/front/7.png");
  DepthRig a = rig;
  a.auto_volume = true;
  a.auto_size = 0.32;
  io::writeDepthRig(a, dir + "/auto.yaml");
  EXPECT_TRUE(io::readDepthRig(dir + "/auto.yaml").auto_volume);
  EXPECT_DOUBLE_EQ(io::readDepthRig(dir + "/auto.yaml").auto_size, 0.32);
  {
    std::ofstream(dir + "/bad.yaml") << "%YAML:1.0\n---\nvolume: {auto: farthest, size: 1}\n"
                                        "depth_cameras: []\n";
  }
  try {
    io::readDepthRig(dir + "/bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("auto"), std::string::npos) << e.what();
  }
  {
    std::ofstream(dir + "/bad2.yaml")
        << "%YAML:1.0\n---\nvolume: {auto: nearest, size: 1}\ndepth_cameras:\n"
           "  - name: d0\n    image_size: [64, 48]\n"
           "    K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [50., 0., 32., 0., 50., 24., 0., 0., 1.]}\n"
           "    depth: \"%d.png\"\n";
  }
  try {
    io::readDepthRig(dir + "/bad2.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("depth_scale"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("d0"), std::string::npos) << e.what();
  }
  // Frames through io: a missing file is an InputError naming it.
  hull::DepthHullSource src;
  src.setDepthRig(back);
  try {
    src.setDepthImages(io::readDepthFrame(back, 3));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("front/3.png"), std::string::npos) << e.what();
  }
  std::filesystem::create_directories(dir + "/front");
  cv::imwrite(dir + "/front/3.png", boxDepth(back.cameras[0].camera));
  src.setGridSize(40);
  src.setDepthImages(io::readDepthFrame(back, 3));
  VoxelGrid g;
  src.compute(g);
  EXPECT_GT(g.count(), 1000u);
  EXPECT_EQ(io::depthRigFrames(back), std::vector<int>{3});
}

TEST(CloudVoxelizer, OrganizedCloudIsCarvedLikeItsDepthImage) {
  const DepthRig rig = boxRig();
  const Camera& cam = rig.cameras[0].camera;
  const cv::Mat depth = boxDepth(cam);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(cam.width, cam.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      auto& p = cloud->at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
      const double z = depth.at<std::uint16_t>(v, u) * kScale;
      if (z <= 0) {
        p.x = p.y = p.z = nan;
        continue;
      }
      p.x = static_cast<float>((u - cam.K(0, 2)) * z / cam.K(0, 0));
      p.y = static_cast<float>((v - cam.K(1, 2)) * z / cam.K(1, 1));
      p.z = static_cast<float>(z);
    }
  cloud->is_dense = false;
  DepthCamera fitted;
  cv::Mat fdepth;
  ASSERT_TRUE(hull::depthFromOrganizedCloud(*cloud, fitted, fdepth));
  EXPECT_NEAR(fitted.camera.K(0, 0), 1000, 0.5);
  EXPECT_NEAR(fitted.camera.K(1, 2), 119.5, 0.5);
  hull::CloudVoxelizer vox;
  vox.setInputCloud(cloud);
  vox.setGridSize(50);
  vox.setThickness(0.1);
  vox.setShapedThickness(false);
  vox.setCropBox(Eigen::Vector3d(-0.15, -0.15, 2.45), Eigen::Vector3d(0.15, 0.15, 2.68));
  VoxelGrid g;
  vox.compute(g);
  EXPECT_TRUE(vox.usedDepthCarving());
  expectBox(g, 0.0, g.voxelSize());
}

TEST(CloudVoxelizer, SparseSurfaceSamplesBecomeOneSolid) {
  // Fibonacci samples on a sphere of radius 1, about 2 voxels apart at N = 40.
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const int n = 1200;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    const double phi = i * M_PI * (3 - std::sqrt(5.0));
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(phi)),
                                   static_cast<float>(r * std::sin(phi)),
                                   static_cast<float>(z)));
  }
  cloud->push_back(pcl::PointXYZ(std::nanf(""), 0, 0));
  hull::CloudVoxelizer vox;
  vox.setInputCloud(cloud);
  vox.setGridSize(40);
  VoxelGrid g;
  vox.compute(g);
  EXPECT_GE(vox.usedClosing(), 1);
  EXPECT_FALSE(g.touchesBorder());
  std::vector<int> labels;
  std::vector<std::size_t> sizes;
  EXPECT_EQ(hull::label26(g, labels, sizes), 1);
  EXPECT_EQ(hull::fillCavities(g).first, 0u);
  const double vol = static_cast<double>(g.count()) * std::pow(g.voxelSize(), 3);
  EXPECT_NEAR(vol / (4.0 / 3.0 * M_PI), 1.0, 0.2);
  EXPECT_TRUE(g.at(g.toVoxel(Eigen::Vector3d(0, 0, 0))));  // solid, not a shell
}

// Overlapping sensors repeat points: a cloud merged with itself has the
// hull of the cloud alone (the repeats once made the spacing 0, the closing
// radius 1 instead of 2, and the hull a seventh of its size).
TEST(CloudVoxelizer, ACloudMergedWithItselfHasTheSameHull) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const int n = 600;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    const double phi = i * M_PI * (3 - std::sqrt(5.0));
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(phi)),
                                   static_cast<float>(r * std::sin(phi)), static_cast<float>(z)));
  }
  auto twice = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(*cloud);
  *twice += *cloud;
  EXPECT_DOUBLE_EQ(hull::medianSpacing(*twice), hull::medianSpacing(*cloud));
  hull::CloudVoxelizer vox;
  vox.setGridSize(40);
  VoxelGrid one, two;
  vox.setInputCloud(cloud);
  vox.compute(one);
  const int closing = vox.usedClosing();
  EXPECT_GE(closing, 2);
  vox.setInputCloud(twice);
  vox.compute(two);
  EXPECT_EQ(vox.usedClosing(), closing);
  EXPECT_EQ(two.dims(), one.dims());
  EXPECT_EQ(two.origin(), one.origin());
  EXPECT_EQ(two.data(), one.data());
}

TEST(CloudVoxelizer, CropBoxKeepsOnlyItsPoints) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      cloud->push_back(pcl::PointXYZ(0.1f * i, 0.1f * j, 0.0f));
      cloud->push_back(pcl::PointXYZ(5 + 0.1f * i, 0.1f * j, 0.0f));
    }
  hull::CloudVoxelizer vox;
  vox.setInputCloud(cloud);
  vox.setGridSize(20);
  vox.setCropBox(Eigen::Vector3d(-0.5, -0.5, -0.5), Eigen::Vector3d(1.5, 1.5, 0.5));
  VoxelGrid g;
  vox.compute(g);
  EXPECT_GT(g.count(), 50u);
  EXPECT_LT(g.maxCorner().x(), 1.6);
  vox.setCropBox(Eigen::Vector3d(10, 10, 10), Eigen::Vector3d(11, 11, 11));
  EXPECT_THROW(vox.compute(g), InputError);
}

namespace {

// Fibonacci samples on a sphere of radius r about c.
void addSphere(pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Vector3d& c, double r, int n) {
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, s = std::sqrt(1 - z * z);
    const double phi = i * M_PI * (3 - std::sqrt(5.0));
    const Eigen::Vector3d p = c + r * Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z);
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z())));
  }
}

// A room: a floor (z = 0) and a wall (y = 2), 4 m wide, sampled every 2 cm,
// and a ball of radius 0.5 at height `lift` above the floor.
pcl::PointCloud<pcl::PointXYZ>::Ptr ballInARoom(std::size_t* plane_points = nullptr,
                                                double lift = 0.0) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) {
      const float x = -2.0f + 0.02f * i, t = 0.02f * j;
      cloud->push_back(pcl::PointXYZ(x, -2.0f + t, 0.0f));  // floor
      cloud->push_back(pcl::PointXYZ(x, 2.0f, t));          // wall
    }
  if (plane_points) *plane_points = cloud->size();
  addSphere(*cloud, Eigen::Vector3d(0, 0, 0.5 + lift), 0.5, 4000);
  return cloud;
}

}  // namespace

// The planes of a room are found (deterministically) and only their points.
TEST(CloudVoxelizer, LargePlanesAreFoundAndOnlyTheirPoints) {
  std::size_t plane_points = 0;
  const auto cloud = ballInARoom(&plane_points);
  std::vector<char> on;
  EXPECT_EQ(hull::markLargePlanes(*cloud, 0.01, on), 2);
  ASSERT_EQ(on.size(), cloud->size());
  for (std::size_t i = 0; i < plane_points; ++i) ASSERT_TRUE(on[i]) << i;
  // The ball's points on a plane: those within 1 cm of the floor (its
  // bottom cap), none else.
  std::size_t ball_on = 0, cap = 0;
  for (std::size_t i = plane_points; i < cloud->size(); ++i) {
    ball_on += on[i] != 0;
    cap += (*cloud)[i].z <= 0.01f;
  }
  EXPECT_EQ(ball_on, cap);
  std::vector<char> again;
  hull::markLargePlanes(*cloud, 0.01, again);
  EXPECT_EQ(again, on);
  // A plane under a tenth of the points is not "large".
  EXPECT_EQ(hull::markLargePlanes(*cloud, 0.01, on, 0.6), 0);
  EXPECT_TRUE(std::none_of(on.begin(), on.end(), [](char c) { return c != 0; }));
}

// The floor and the wall join a ball 0.1 m above the floor into the hull
// (closed with the radius that bridges the samples); without them the ball
// is the hull, solid. (Points within the distance of a plane go with it: a
// subject standing on the floor loses its soles, and an unorganized cloud's
// shell is then open there.)
TEST(CloudVoxelizer, DroppingTheRoomsPlanesLeavesTheSubject) {
  hull::CloudVoxelizer vox;
  vox.setInputCloud(ballInARoom(nullptr, 0.1));
  vox.setGridSize(50);  // voxels of 4 m / 50 = 0.08 m, the planes' distance
  VoxelGrid room, ball;
  vox.compute(room);
  EXPECT_EQ(vox.droppedPlanes(), 0);
  EXPECT_GT((room.maxCorner() - room.minCorner()).minCoeff(), 2.0);
  vox.setDropPlanes(true);
  EXPECT_TRUE(vox.getDropPlanes());
  vox.compute(ball);
  EXPECT_EQ(vox.droppedPlanes(), 2);
  EXPECT_EQ(vox.droppedPlanePoints(), 80000u);
  const Eigen::Vector3d extent = ball.maxCorner() - ball.minCorner();
  EXPECT_LT(extent.maxCoeff(), 1.3);  // the ball (1 m across) and a margin
  EXPECT_TRUE(ball.at(ball.toVoxel(Eigen::Vector3d(0, 0, 0.6))));
  const double vol = static_cast<double>(ball.count()) * std::pow(ball.voxelSize(), 3);
  EXPECT_NEAR(vol / (4.0 / 3.0 * M_PI * 0.125), 1.0, 0.25);
}

TEST(CloudIo, EveryEncodingReadsTheSamePoints) {
  const std::string dir = test::scratchDir("clouds");
  pcl::PointCloud<pcl::PointXYZ> c(4, 3);
  for (std::size_t i = 0; i < c.size(); ++i)
    c[i] = pcl::PointXYZ(0.5f * i, 1.0f - i, 2.0f + 0.25f * i);
  c[5].x = c[5].y = c[5].z = std::numeric_limits<float>::quiet_NaN();
  c.is_dense = false;
  c.sensor_origin_ = Eigen::Vector4f(1, 2, 3, 0);
  pcl::io::savePCDFileASCII(dir + "/a.pcd", c);
  pcl::io::savePCDFileBinary(dir + "/b.pcd", c);
  pcl::io::savePCDFileBinaryCompressed(dir + "/c.pcd", c);
  pcl::io::savePLYFileASCII(dir + "/d.ply", c);
  pcl::io::savePLYFileBinary(dir + "/e.ply", c);
  for (const char* f : {"a.pcd", "b.pcd", "c.pcd", "d.ply", "e.ply"}) {
    const auto r = io::readCloud(dir + "/" + f);
    ASSERT_EQ(r.size(), c.size()) << f;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (i == 5) {
        EXPECT_FALSE(std::isfinite(r[i].x)) << f;
        continue;
      }
      EXPECT_FLOAT_EQ(r[i].x, c[i].x) << f;
      EXPECT_FLOAT_EQ(r[i].z, c[i].z) << f;
    }
    if (std::string(f).find(".pcd") != std::string::npos) {
      EXPECT_EQ(r.width, 4u) << f;
      EXPECT_EQ(r.height, 3u) << f;
      EXPECT_FLOAT_EQ(r.sensor_origin_.y(), 2.0f) << f;
    }
  }
  const auto merged = io::readClouds({dir + "/a.pcd", dir + "/b.pcd"});
  EXPECT_EQ(merged.size(), 22u);  // NaNs dropped
  EXPECT_EQ(merged.height, 1u);
}

TEST(CloudIo, CorruptOrMissingFilesAreInputErrorsNamingThem) {
  const std::string dir = test::scratchDir("corrupt");
  {
    std::ofstream f(dir + "/short.pcd", std::ios::binary);
    f << "# .PCD v.7\nVERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\n0123456789";
  }
  {
    std::ofstream f(dir + "/garbage.pcd");
    f << "this is not a point cloud\n\x01\x02\x03";
  }
  {
    std::ofstream f(dir + "/nofields.pcd");
    f << "# .PCD v.7\nVERSION .7\nFIELDS intensity\nSIZE 4\nTYPE F\nCOUNT 1\n"
         "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1\n2\n";
  }
  {
    std::ofstream f(dir + "/bad.ply");
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\n"
         "property float y\nproperty float z\nend_header\nabc";
  }
  {
    std::ofstream f(dir + "/cloud.xyz");
    f << "1 2 3\n";
  }
  for (const char* name : {"short.pcd", "garbage.pcd", "nofields.pcd", "bad.ply", "cloud.xyz",
                           "missing.pcd"}) {
    try {
      io::readCloud(dir + "/" + name);
      ADD_FAILURE() << name << ": expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

TEST(CloudIo, AsciiWithBadNumbersIsAnInputError) {
  const std::string dir = test::scratchDir("ascii");
  {
    std::ofstream f(dir + "/words.pcd");
    f << "# .PCD v.7\nVERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3\nfoo bar baz\n";
  }
  try {
    const auto c = io::readCloud(dir + "/words.pcd");
    // Accepting is fine only if what was read is the finite first point.
    ASSERT_GE(c.size(), 1u);
    EXPECT_FLOAT_EQ(c[0].x, 1.0f);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("words.pcd"), std::string::npos) << e.what();
  }
}

// Every parameter a setter takes is what its getter returns, for both
// depth-driven stages.
TEST(DepthHullParameters, GettersReturnWhatTheSettersTook) {
  hull::DepthHullSource src;
  EXPECT_EQ(src.getGridSize(), 100);
  EXPECT_EQ(src.getThickness(), 0.3);
  EXPECT_EQ(src.getThreads(), 1);
  src.setGridSize(64);
  src.setThickness(0.04);
  src.setThreads(2);
  src.setShapedThickness(false);
  src.setFilterDepth(false);
  EXPECT_EQ(src.getGridSize(), 64);
  EXPECT_EQ(src.getThickness(), 0.04);
  EXPECT_EQ(src.getThreads(), 2);
  EXPECT_FALSE(src.getShapedThickness());
  EXPECT_FALSE(src.getFilterDepth());
  EXPECT_THROW(src.setThickness(-1.0), InputError);
  EXPECT_EQ(src.getThickness(), 0.04);
}

TEST(CloudVoxelizerParameters, GettersReturnWhatTheSettersTook) {
  hull::CloudVoxelizer vox;
  EXPECT_FALSE(vox.getInputCloud());
  EXPECT_EQ(vox.getGridSize(), 100);
  EXPECT_FALSE(vox.getCropBox());
  EXPECT_EQ(vox.getClosing(), -1);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  vox.setInputCloud(cloud);
  vox.setGridSize(80);
  vox.setCropBox(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 2));
  vox.setClosing(2);
  vox.setFillInside(false);
  vox.setOrganizedAsDepth(false);
  vox.setThickness(0.05);
  vox.setDropPlanes(true);
  vox.setFocusOnSubject(true);
  EXPECT_EQ(vox.getInputCloud(), cloud);
  EXPECT_EQ(vox.getGridSize(), 80);
  ASSERT_TRUE(vox.getCropBox());
  EXPECT_EQ(vox.getCropBox()->first, Eigen::Vector3d(-1, -1, 0));
  EXPECT_EQ(vox.getCropBox()->second, Eigen::Vector3d(1, 1, 2));
  EXPECT_EQ(vox.getClosing(), 2);
  EXPECT_FALSE(vox.getFillInside());
  EXPECT_FALSE(vox.getOrganizedAsDepth());
  EXPECT_EQ(vox.getThickness(), 0.05);
  EXPECT_TRUE(vox.getDropPlanes());
  EXPECT_TRUE(vox.getFocusOnSubject());
  EXPECT_THROW(vox.setCropBox(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1)), InputError);
  EXPECT_EQ(vox.getCropBox()->first, Eigen::Vector3d(-1, -1, 0));
}
