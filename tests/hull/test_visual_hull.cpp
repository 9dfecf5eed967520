#include "hull_test_util.h"
#include "test_support.h"

#include "topopose/common/error.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/io/frame_io.h"
#include "topopose/io/rig_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <random>

using namespace topopose;
using topopose::hull::VisualHullSource;

namespace {

const Eigen::Vector3d kSphere(0.05, -0.03, 1.0);
constexpr double kRadius = 0.5;

Rig sphereRig(int cameras) {
  return test::ringRig(cameras, 3.0, 1.0, Eigen::Vector3d(-0.8, -0.8, 0.2),
                       Eigen::Vector3d(0.8, 0.8, 1.8));
}

std::vector<cv::Mat> sphereSilhouettes(const Rig& rig) {
  std::vector<cv::Mat> s;
  for (const Camera& c : rig.cameras) s.push_back(test::sphereSilhouette(c, kSphere, kRadius));
  return s;
}

// Length of the part of the line p + t e (t in [t0, t1]) inside the cone of
// apex a, axis d (unit), half angle th: solves the quadratic of the cone.
void clipToCone(const Eigen::Vector3d& p, const Eigen::Vector3d& e, const Eigen::Vector3d& apex,
                const Eigen::Vector3d& axis, double cos2, double& t0, double& t1) {
  const Eigen::Vector3d q0 = p - apex;
  const double al = axis.dot(e), be = axis.dot(q0);
  const double A = al * al - cos2, B = 2 * (al * be - cos2 * q0.dot(e)),
               C = be * be - cos2 * q0.squaredNorm();
  const double disc = B * B - 4 * A * C;
  if (std::abs(A) < 1e-14 || disc < 0) {
    if (!(A > 0 && disc < 0)) {  // no crossing: inside nowhere on this line (or degenerate)
      t1 = t0 - 1;
    }
    return;
  }
  const double r1 = (-B - std::sqrt(disc)) / (2 * A), r2 = (-B + std::sqrt(disc)) / (2 * A);
  const double lo = std::min(r1, r2), hi = std::max(r1, r2);
  if (A < 0) {
    if (be + al * 0.5 * (lo + hi) < 0) { t1 = t0 - 1; return; }
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  } else if (al > 0) {
    t0 = std::max(t0, hi);
  } else {
    t1 = std::min(t1, lo);
  }
}

// Volume of the exact visual hull of the sphere (the intersection of the
// cones tangent to it from each camera centre) inside the rig's box, by
// exact integration along x over a fine grid of (y, z) lines.
double analyticHullVolume(const Rig& rig, int lines) {
  const Eigen::Vector3d lo = rig.volume_min, hi = rig.volume_max;
  const double dy = (hi.y() - lo.y()) / lines, dz = (hi.z() - lo.z()) / lines;
  double vol = 0;
  for (int j = 0; j < lines; ++j)
    for (int k = 0; k < lines; ++k) {
      const Eigen::Vector3d p(0, lo.y() + (j + 0.5) * dy, lo.z() + (k + 0.5) * dz);
      double t0 = lo.x(), t1 = hi.x();
      for (const Camera& c : rig.cameras) {
        const Eigen::Vector3d apex = c.center();
        const double dist = (kSphere - apex).norm();
        const double sin_t = kRadius / dist;
        clipToCone(p, Eigen::Vector3d::UnitX(), apex, (kSphere - apex) / dist,
                   1 - sin_t * sin_t, t0, t1);
        if (t1 <= t0) break;
      }
      if (t1 > t0) vol += (t1 - t0) * dy * dz;
    }
  return vol;
}

// The definition, voxel by voxel, through Camera::pixel.
VoxelGrid referenceHull(const Rig& rig, const std::vector<cv::Mat>& sil, int n) {
  VoxelGrid g = VoxelGrid::fromBox(rig.volume_min, rig.volume_max, n);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d X = g.toWorld(i);
    bool in = true;
    for (std::size_t c = 0; c < rig.cameras.size() && in; ++c) {
      const auto px = rig.cameras[c].pixel(X);
      in = px && sil[c].at<std::uint8_t>(px->y(), px->x()) > rig.silhouette_threshold;
    }
    g[i] = in ? 1 : 0;
  }
  return g;
}

}  // namespace

TEST(VisualHull, SphereFromEightViewsMatchesTheAnalyticHull) {
  const Rig rig = sphereRig(8);
  const auto sil = sphereSilhouettes(rig);
  const double exact = analyticHullVolume(rig, 400);
  const double sphere = 4.0 / 3.0 * M_PI * kRadius * kRadius * kRadius;
  EXPECT_GT(exact, sphere);         // a visual hull contains the object...
  EXPECT_LT(exact, 1.15 * sphere);  // ... and 8 views get close to it
  for (int n : {40, 64, 100}) {
    VisualHullSource src;
    src.setRig(rig);
    src.setGridSize(n);
    src.setSilhouettes(sil);
    VoxelGrid g;
    src.compute(g);
    const double vol = static_cast<double>(g.count()) * std::pow(g.voxelSize(), 3);
    EXPECT_NEAR(vol / exact, 1.0, 0.03) << "grid " << n << ": " << vol << " vs " << exact;
  }
}

TEST(VisualHull, EqualsTheVoxelByVoxelDefinition) {
  const Rig rig = sphereRig(5);
  const auto sil = sphereSilhouettes(rig);
  for (int n : {23, 50}) {
    VisualHullSource fast, slow;
    fast.setRig(rig);
    slow.setRig(rig);
    fast.setGridSize(n);
    slow.setGridSize(n);
    fast.setSilhouettes(sil);
    slow.setSilhouettes(sil);
    slow.setAccelerated(false);
    VoxelGrid a, b;
    fast.compute(a);
    slow.compute(b);
    EXPECT_EQ(a, b) << "grid " << n;  // the block tests never change a voxel
    // Camera::pixel rounds differently only for centres exactly on a pixel edge.
    const VoxelGrid ref = referenceHull(rig, sil, n);
    std::size_t diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) diff += (a[i] != 0) != (ref[i] != 0);
    EXPECT_LE(diff, a.count() / 1000) << "grid " << n;
    EXPECT_GT(a.count(), 0u);
  }
}

TEST(VisualHull, ThreadCountDoesNotChangeTheGrid) {
  const Rig rig = sphereRig(8);
  auto sil = sphereSilhouettes(rig);
  // Ragged silhouettes (noise and notches) exercise every block case.
  std::mt19937 rng(7);
  for (auto& s : sil)
    for (int k = 0; k < 400; ++k)
      cv::circle(s, cv::Point(rng() % s.cols, rng() % s.rows), 1 + rng() % 6,
                 cv::Scalar(rng() % 2 ? 255 : 0), -1);
  VoxelGrid ref;
  for (int threads : {1, 2, 3, 8}) {
    VisualHullSource src;
    src.setRig(rig);
    src.setGridSize(77);
    src.setThreads(threads);
    src.setSilhouettes(sil);
    VoxelGrid g;
    src.compute(g);
    if (threads == 1) {
      ref = g;
      EXPECT_GT(ref.count(), 1000u);
    } else {
      EXPECT_EQ(g, ref) << threads << " threads";
    }
  }
}

TEST(VisualHull, ReusesTablesAcrossFramesAndPointCloudOutput) {
  const Rig rig = sphereRig(4);
  VisualHullSource src;
  src.setRig(rig);
  src.setGridSize(30);
  src.setSilhouettes(sphereSilhouettes(rig));
  VoxelGrid a;
  src.compute(a);
  std::vector<cv::Mat> empty;
  for (const Camera& c : rig.cameras) empty.emplace_back(c.height, c.width, CV_8U, cv::Scalar(0));
  src.setSilhouettes(empty);
  VoxelGrid b;
  src.compute(b);
  EXPECT_EQ(b.count(), 0u);
  src.setSilhouettes(sphereSilhouettes(rig));
  pcl::PointCloud<pcl::PointXYZ> cloud;
  src.compute(cloud);
  EXPECT_EQ(cloud.size(), a.count());
  // Full silhouettes: every voxel the cameras all see.
  std::vector<cv::Mat> full;
  for (const Camera& c : rig.cameras) full.emplace_back(c.height, c.width, CV_8U, cv::Scalar(255));
  src.setSilhouettes(full);
  src.compute(b);
  EXPECT_EQ(b.count(), b.size());
}

TEST(VisualHull, PMatricesGiveTheSameHullAsKRt) {
  Rig rig = sphereRig(6);
  const auto sil = sphereSilhouettes(rig);
  Rig prig = rig;
  for (Camera& c : prig.cameras) {
    c.P = -2.5 * c.projectionMatrix();  // arbitrary scale and sign
    c.has_P = true;
  }
  VisualHullSource a, b;
  a.setRig(rig);
  b.setRig(prig);
  a.setGridSize(40);
  b.setGridSize(40);
  a.setSilhouettes(sil);
  b.setSilhouettes(sil);
  VoxelGrid ga, gb;
  a.compute(ga);
  b.compute(gb);
  std::size_t diff = 0;
  for (std::size_t i = 0; i < ga.size(); ++i) diff += (ga[i] != 0) != (gb[i] != 0);
  EXPECT_LE(diff, 2u);
  EXPECT_GT(ga.count(), 1000u);
}

TEST(VisualHull, DistortedCamerasUseTheExactProjection) {
  Rig rig = sphereRig(4);
  rig.cameras[1].has_dist = true;
  rig.cameras[1].dist << -0.1, 0.01, 0, 0, 0;
  auto sil = sphereSilhouettes(rig);  // silhouettes are irrelevant to the check
  VisualHullSource fast, slow;
  fast.setRig(rig);
  slow.setRig(rig);
  fast.setGridSize(36);
  slow.setGridSize(36);
  fast.setSilhouettes(sil);
  slow.setSilhouettes(sil);
  slow.setAccelerated(false);
  VoxelGrid a, b;
  fast.compute(a);
  slow.compute(b);
  EXPECT_EQ(a, b);
  const VoxelGrid ref = referenceHull(rig, sil, 36);
  std::size_t diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff += (a[i] != 0) != (ref[i] != 0);
  EXPECT_LE(diff, a.count() / 1000);
  EXPECT_GT(a.count(), 500u);
}

TEST(VisualHullInput, WrongCountOrSizeIsAnInputError) {
  const Rig rig = sphereRig(3);
  VisualHullSource src;
  src.setRig(rig);
  auto sil = sphereSilhouettes(rig);
  sil.pop_back();
  EXPECT_THROW(src.setSilhouettes(sil), InputError);
  sil = sphereSilhouettes(rig);
  cv::resize(sil[1], sil[1], cv::Size(320, 240));
  try {
    src.setSilhouettes(sil);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam01"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
}

TEST(VisualHullInput, ACameraThatSeesNothingOfTheVolumeIsAnInputError) {
  Rig rig = sphereRig(3);
  // cam02 looks away from the volume.
  rig.cameras[2] = test::lookAt("cam02", Eigen::Vector3d(0, 3, 1), Eigen::Vector3d(0, 10, 1),
                                Eigen::Vector3d::UnitZ(), 640, 480, 500);
  VisualHullSource src;
  src.setRig(rig);
  src.setGridSize(20);
  std::vector<cv::Mat> sil(3, cv::Mat(480, 640, CV_8U, cv::Scalar(255)));
  src.setSilhouettes(sil);
  VoxelGrid g;
  try {
    src.compute(g);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam02 sees nothing"), std::string::npos) << e.what();
  }
}

TEST(VisualHullInput, MissingOrUnreadableSilhouetteNamesTheFile) {
  const std::string dir = test::scratchDir("rig");
  Rig rig = sphereRig(2);
  io::writeRig(rig, dir + "/rig.yaml");
  rig = io::readRig(dir + "/rig.yaml");
  const auto sil = sphereSilhouettes(rig);
  std::filesystem::create_directories(dir + "/cam00");
  std::filesystem::create_directories(dir + "/cam01");
  cv::imwrite(dir + "/cam00/000000.png", sil[0]);
  VisualHullSource src;
  src.setRig(rig);
  src.setGridSize(20);
  try {
    src.setFrameImages(io::readFrameImages(rig, 0));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam01/000000.png"), std::string::npos) << e.what();
  }
  { std::ofstream(dir + "/cam01/000000.png") << "not a png"; }
  try {
    src.setFrameImages(io::readFrameImages(rig, 0));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam01/000000.png"), std::string::npos) << e.what();
  }
  cv::Mat small;
  cv::resize(sil[1], small, cv::Size(100, 80));
  cv::imwrite(dir + "/cam01/000000.png", small);
  EXPECT_THROW(src.setFrameImages(io::readFrameImages(rig, 0)), InputError);
  cv::imwrite(dir + "/cam01/000000.png", sil[1]);
  src.setFrameImages(io::readFrameImages(rig, 0));
  VoxelGrid g;
  src.compute(g);
  EXPECT_GT(g.count(), 100u);
}

TEST(VisualHull, RawFootageIsSegmentedAgainstTheBackground) {
  const std::string dir = test::scratchDir("raw");
  Rig rig = sphereRig(4);
  const auto sil = sphereSilhouettes(rig);
  std::mt19937 rng(3);
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    Camera& c = rig.cameras[i];
    c.silhouettes.clear();
    c.images = c.name + "/img%04d.jpg";
    c.background = c.name + "/empty.png";
    std::filesystem::create_directories(dir + "/" + c.name);
    // A textured background; the subject is a flat colour with a shadow beside it.
    cv::Mat bg(c.height, c.width, CV_8UC3);
    cv::randu(bg, cv::Scalar(40, 60, 80), cv::Scalar(160, 170, 180));
    cv::GaussianBlur(bg, bg, cv::Size(9, 9), 3);
    cv::imwrite(dir + "/" + c.name + "/empty.png", bg);
    cv::Mat img = bg.clone();
    cv::Mat shadow = bg * 0.7;
    cv::Mat smask(c.height, c.width, CV_8U, cv::Scalar(0));
    cv::rectangle(smask, cv::Rect(20, 400, 600, 60), cv::Scalar(255), -1);
    shadow.copyTo(img, smask);
    img.setTo(cv::Scalar(30, 200, 230), sil[i]);
    cv::Mat noise(img.size(), CV_8UC3);
    cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(3));
    img += noise;
    cv::imwrite(dir + "/" + c.name + "/img0000.jpg", img, {cv::IMWRITE_JPEG_QUALITY, 92});
  }
  io::writeRig(rig, dir + "/rig.yaml");
  VisualHullSource raw, ref;
  const Rig read = io::readRig(dir + "/rig.yaml");
  raw.setRig(read);
  ref.setRig(sphereRig(4));
  raw.setGridSize(40);
  ref.setGridSize(40);
  // The images alone: raw footage needs the backgrounds first.
  const std::vector<cv::Mat> images = io::readFrameImages(read, 0);
  try {
    raw.setFrameImages(images);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera cam00: raw footage (images:) is segmented against "
                                         "its background: setBackgrounds() first"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(raw.setFrameImages({images[0]}), InputError);  // one image for four cameras
  raw.setBackgrounds(io::readBackgrounds(read));
  raw.setFrameImages(images);
  ref.setSilhouettes(sil);
  for (std::size_t i = 0; i < sil.size(); ++i) {
    const cv::Mat& m = raw.getSilhouettes()[i];
    const double inter = cv::countNonZero(m & sil[i]), uni = cv::countNonZero(m | sil[i]);
    EXPECT_GT(inter / uni, 0.97) << "camera " << i;
  }
  VoxelGrid a, b;
  raw.compute(a);
  ref.compute(b);
  std::size_t diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff += (a[i] != 0) != (b[i] != 0);
  EXPECT_LT(static_cast<double>(diff), 0.05 * static_cast<double>(b.count()));
}

// Every parameter a setter takes is what its getter returns.
TEST(VisualHullParameters, GettersReturnWhatTheSettersTook) {
  VisualHullSource src;
  EXPECT_EQ(src.getGridSize(), 100);
  EXPECT_EQ(src.getThreads(), 1);
  EXPECT_EQ(src.getThreshold(), -1);
  EXPECT_TRUE(src.getAccelerated());
  src.setRig(sphereRig(2));
  src.setGridSize(40);
  src.setThreads(3);
  src.setThreshold(90);
  src.setAccelerated(false);
  hull::SegmentationOptions seg;
  seg.shadow_min = 0.25;
  src.setSegmentationOptions(seg);
  EXPECT_EQ(src.getRig().cameras.size(), 2u);
  EXPECT_EQ(src.getGridSize(), 40);
  EXPECT_EQ(src.getThreads(), 3);
  EXPECT_EQ(src.getThreshold(), 90);
  EXPECT_FALSE(src.getAccelerated());
  EXPECT_EQ(src.getSegmentationOptions().shadow_min, 0.25);
  EXPECT_THROW(src.setGridSize(2), InputError);
  EXPECT_EQ(src.getGridSize(), 40);  // a refused value leaves the parameter
}
