// Silhouettes and depth images against per-pixel brute force and closed
// forms; truth and surface points project onto the silhouettes; ring rigs
// see their whole volume.
#include "topopose/synth/render.h"
#include "topopose/synth/virtual_rig.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <set>

using namespace topopose;
using namespace topopose::synth;

namespace {

const std::set<std::string> kJunctions = {"neck", "pelvis", "palm", "shoulders", "hips", "forearm"};

Rig rigFor(SubjectKind k, int cams, int w, int h, bool overhead = false) {
  const Eigen::AlignedBox3d v = defaultVolume(k);
  return makeRingRig(cams, w, h, v.min(), v.max(), overhead);
}

bool silAt(const cv::Mat& sil, int u, int v) {
  return u >= 0 && v >= 0 && u < sil.cols && v < sil.rows && sil.at<unsigned char>(v, u) == 255;
}
// The pixel of uv or one of its 8 neighbours is in the silhouette.
bool silNear(const cv::Mat& sil, const Eigen::Vector2d& uv) {
  const int u = static_cast<int>(std::floor(uv.x() + 0.5)), v = static_cast<int>(std::floor(uv.y() + 0.5));
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du)
      if (silAt(sil, u + du, v + dv)) return true;
  return false;
}

}  // namespace

TEST(Render, SilhouetteEqualsPerPixelBruteForce) {
  for (SubjectKind k : {SubjectKind::Human, SubjectKind::Hand, SubjectKind::Quadruped}) {
    const Subject s = makeSubject(k, PoseOptions{}, 4);
    const Rig rig = rigFor(k, 4, 96, 72, true);
    for (const Camera& cam : rig.cameras) {
      const cv::Mat sil = renderSilhouette(s, cam);
      ASSERT_EQ(sil.type(), CV_8U);
      ASSERT_EQ(sil.cols, 96);
      ASSERT_EQ(sil.rows, 72);
      int fg = 0;
      for (int v = 0; v < sil.rows; ++v)
        for (int u = 0; u < sil.cols; ++u) {
          Eigen::Vector3d o, d;
          pixelRay(cam, u, v, o, d);
          const bool hit = s.intersect(o, d).has_value();
          ASSERT_EQ(sil.at<unsigned char>(v, u), hit ? 255 : 0) << toString(k) << " " << cam.name << " " << u << "," << v;
          fg += hit;
        }
      EXPECT_GT(fg, 20) << toString(k) << " " << cam.name;
    }
  }
}

TEST(Render, TruthPartsProjectInsideTheSilhouettes) {
  for (SubjectKind k : {SubjectKind::Human, SubjectKind::Hand, SubjectKind::Quadruped}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Subject s = makeSubject(k, PoseOptions{}, seed);
      const Rig rig = rigFor(k, 8, 640, 480, true);
      for (const Camera& cam : rig.cameras) {
        const cv::Mat sil = renderSilhouette(s, cam);
        for (const auto& [name, p] : s.truth) {
          const auto px = cam.pixel(p);
          ASSERT_TRUE(px.has_value()) << name << " out of view of " << cam.name;
          if (kJunctions.count(name)) {
            // Inside the body (or, for the forearm, on its axis): exact.
            EXPECT_TRUE(silAt(sil, px->x(), px->y())) << toString(k) << " " << name << " " << cam.name;
          } else {
            Eigen::Vector2d uv;
            ASSERT_TRUE(cam.project(p, uv));
            EXPECT_TRUE(silNear(sil, uv)) << toString(k) << " " << name << " " << cam.name;
          }
        }
      }
    }
  }
}

TEST(Render, SurfacePointsProjectOntoSilhouettePixels) {
  std::mt19937 gen(9);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (SubjectKind k : {SubjectKind::Human, SubjectKind::Hand}) {
    const Subject s = makeSubject(k, PoseOptions{}, 2);
    const Rig rig = rigFor(k, 3, 640, 480);
    for (const Camera& cam : rig.cameras) {
      const cv::Mat sil = renderSilhouette(s, cam);
      for (const Primitive& p : s.primitives) {
        for (int i = 0; i < 40; ++i) {
          const Eigen::Vector3d n = Eigen::Vector3d(N(gen), N(gen), N(gen)).normalized();
          Eigen::Vector3d surf, inner;
          if (p.type == Primitive::Type::Capsule) {
            const Eigen::Vector3d c = p.a + U(gen) * (p.b - p.a);
            surf = c + p.radius * n;
            inner = c + 0.7 * p.radius * n;
          } else {
            surf = p.centre + p.rotation * p.radii.cwiseProduct(n);
            inner = p.centre + p.rotation * (0.7 * p.radii).cwiseProduct(n);
          }
          Eigen::Vector2d uv;
          if (!cam.project(surf, uv)) continue;
          if (uv.x() < 0 || uv.y() < 0 || uv.x() > cam.width - 1 || uv.y() > cam.height - 1) continue;
          EXPECT_TRUE(silNear(sil, uv)) << p.part << " " << cam.name;
          const auto px = cam.pixel(inner);
          if (px) {
            EXPECT_TRUE(silAt(sil, px->x(), px->y())) << p.part << " inner " << cam.name;
          }
        }
      }
    }
  }
}

TEST(Render, DepthOfABallIsItsDistanceMinusRadius) {
  Subject s;
  s.primitives.push_back(Primitive::capsule("ball", Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0), 0.1));
  const Camera cam = lookAtCamera("d", Eigen::Vector3d(0, -1.0, 0), Eigen::Vector3d(0, 0, 0),
                                  Eigen::Vector3d::UnitZ(), 101, 81, 200.0);
  const double scale = 0.0001;
  const cv::Mat depth = renderDepth(s, cam, scale);
  ASSERT_EQ(depth.type(), CV_16U);
  EXPECT_NEAR(depth.at<unsigned short>(40, 50) * scale, 0.9, 2 * scale);
  EXPECT_EQ(depth.at<unsigned short>(0, 0), 0);
  // Off-centre pixel: depth along the optical axis of the first hit.
  Eigen::Vector3d o, d;
  pixelRay(cam, 55, 40, o, d);
  const double t = *s.intersect(o, d);
  EXPECT_NEAR(depth.at<unsigned short>(40, 55) * scale, cam.depth(o + t * d), 2 * scale);
  // The silhouette is the set of non-zero depths.
  const cv::Mat sil = renderSilhouette(s, cam);
  for (int v = 0; v < sil.rows; ++v)
    for (int u = 0; u < sil.cols; ++u)
      ASSERT_EQ(sil.at<unsigned char>(v, u) != 0, depth.at<unsigned short>(v, u) != 0);
}

TEST(Render, PixelRayInvertsDistortedProjection) {
  Camera cam = lookAtCamera("x", Eigen::Vector3d(0.3, -2, 0.5), Eigen::Vector3d(0, 0, 0.2),
                            Eigen::Vector3d::UnitZ(), 320, 240, 300.0);
  cam.has_dist = true;
  cam.dist << -0.2, 0.05, 0.001, -0.002, 0.0;
  for (double u : {0.0, 40.5, 160.0, 319.0})
    for (double v : {0.0, 100.0, 239.0}) {
      Eigen::Vector3d o, d;
      pixelRay(cam, u, v, o, d);
      Eigen::Vector2d uv;
      ASSERT_TRUE(cam.project(o + 1.7 * d, uv));
      EXPECT_NEAR(uv.x(), u, 1e-6);
      EXPECT_NEAR(uv.y(), v, 1e-6);
    }
}

TEST(Rig, RingCamerasSeeTheWholeVolume) {
  for (SubjectKind k : {SubjectKind::Human, SubjectKind::Hand, SubjectKind::Quadruped})
    for (int n : {1, 2, 3, 8, 12})
      for (auto wh : {std::make_pair(640, 480), std::make_pair(200, 400)})
        for (bool overhead : {false, true}) {
          const Rig rig = rigFor(k, n, wh.first, wh.second, overhead);
          ASSERT_EQ(static_cast<int>(rig.cameras.size()), n + (overhead ? 1 : 0));
          const Eigen::AlignedBox3d vol(rig.volume_min, rig.volume_max);
          EXPECT_EQ(rig.up, Eigen::Vector3d::UnitZ());
          for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
            const Camera& c = rig.cameras[i];
            char name[16];
            std::snprintf(name, sizeof name, "cam%02d", static_cast<int>(i));
            EXPECT_EQ(c.name, name);
            EXPECT_EQ(c.silhouettes, std::string(name) + "/%06d.png");
            EXPECT_EQ(c.width, wh.first);
            EXPECT_EQ(c.height, wh.second);
            EXPECT_FALSE(vol.contains(c.center()));
            EXPECT_NEAR((c.R * c.R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
            EXPECT_NEAR(c.R.determinant(), 1.0, 1e-12);
            for (int corner = 0; corner < 8; ++corner) {
              const auto px = c.pixel(vol.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
              EXPECT_TRUE(px.has_value()) << c.name << " corner " << corner;
            }
            // The volume centre is at the image centre; the world up is image up.
            Eigen::Vector2d uv, uv_up;
            ASSERT_TRUE(c.project(vol.center(), uv));
            EXPECT_NEAR(uv.x(), (wh.first - 1) / 2.0, 1e-6);
            EXPECT_NEAR(uv.y(), (wh.second - 1) / 2.0, 1e-6);
            if (static_cast<int>(i) < n) {
              ASSERT_TRUE(c.project(vol.center() + 0.1 * Eigen::Vector3d::UnitZ(), uv_up));
              EXPECT_LT(uv_up.y(), uv.y());
            }
          }
        }
}

TEST(Rig, RingCamerasAreEvenlySpacedAroundTheCentre) {
  const Rig rig = rigFor(SubjectKind::Human, 8, 640, 480);
  const Eigen::Vector3d c = 0.5 * (rig.volume_min + rig.volume_max);
  const Eigen::Vector3d c0 = rig.cameras[0].center() - c;
  EXPECT_LT(c0.y(), 0);  // cam00 in front of the human, who faces -y
  for (std::size_t i = 1; i < rig.cameras.size(); ++i) {
    const Eigen::Vector3d ci = rig.cameras[i].center() - c;
    EXPECT_NEAR(ci.head<2>().norm(), c0.head<2>().norm(), 1e-9);
    // Alternating heights: no horizontal plane is seen edge-on by all cameras.
    EXPECT_NEAR(ci.z(), i % 2 == 0 ? c0.z() : 0.0, 1e-9);
    EXPECT_GT(c0.z(), 0.1);
    const Eigen::Vector3d cp = rig.cameras[i - 1].center() - c;
    EXPECT_NEAR(std::acos(cp.head<2>().normalized().dot(ci.head<2>().normalized())), M_PI / 4, 1e-9);
  }
}

TEST(Render, SilhouetteTimingIsReported) {
  const Subject s = makeSubject(SubjectKind::Human, PoseOptions{}, 1);
  const Rig rig = rigFor(SubjectKind::Human, 8, 640, 480);
  const auto t0 = std::chrono::steady_clock::now();
  int fg = 0;
  for (const Camera& c : rig.cameras) fg += cv::countNonZero(renderSilhouette(s, c));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ timing ] 8 human silhouettes 640x480: %.1f ms (%.1f ms each)\n", ms, ms / 8);
  EXPECT_GT(fg, 8 * 1000);  // not a timing assertion: the images have content
}
