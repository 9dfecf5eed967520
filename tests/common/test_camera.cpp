#include "topopose/common/camera.h"
#include "topopose/common/error.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <Eigen/Geometry>
#include <random>

using topopose::Camera;

namespace {
Camera simpleCamera() {
  Camera c;
  c.name = "c";
  c.width = 640;
  c.height = 480;
  c.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  c.R = Eigen::Matrix3d::Identity();
  c.t = Eigen::Vector3d(0, 0, 2);
  return c;
}
}  // namespace

TEST(Camera, ProjectsKnownPointsWithKRt) {
  const Camera c = simpleCamera();
  Eigen::Vector2d uv;
  ASSERT_TRUE(c.project({0, 0, 0}, uv));
  EXPECT_TRUE(uv.isApprox(Eigen::Vector2d(320, 240)));
  ASSERT_TRUE(c.project({0.4, -0.2, 0}, uv));  // x_c = (0.4, -0.2, 2)
  EXPECT_NEAR(uv.x(), 320 + 500 * 0.2, 1e-12);
  EXPECT_NEAR(uv.y(), 240 - 500 * 0.1, 1e-12);
  EXPECT_FALSE(c.project({0, 0, -2}, uv));  // on the camera plane
  EXPECT_FALSE(c.project({0, 0, -3}, uv));  // behind
  EXPECT_EQ(*c.pixel({0, 0, 0}), Eigen::Vector2i(320, 240));
  // (0,0) is the centre of the top-left pixel: u = -0.4 is still pixel 0, -0.6 is outside.
  EXPECT_TRUE(c.pixel({-320.4 / 250.0, -240.0 / 250.0, 0}).has_value());
  EXPECT_EQ(*c.pixel({-320.4 / 250.0, -240.0 / 250.0, 0}), Eigen::Vector2i(0, 0));
  EXPECT_FALSE(c.pixel({-320.6 / 250.0, 0, 0}).has_value());
  EXPECT_FALSE(c.pixel({320.0 / 250.0, 0, 0}).has_value());  // u = 640: outside
  EXPECT_TRUE(c.center().isApprox(Eigen::Vector3d(0, 0, -2)));
}

TEST(Camera, KRtAndPConventionsAgree) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Camera a = simpleCamera();
    a.R = topopose::rodrigues(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    a.t = Eigen::Vector3d(u(rng), u(rng), 4 + u(rng));
    Camera b = a;
    b.has_P = true;
    // Any non-zero scale of P, even negative, is the same camera.
    b.P = (trial % 2 ? -3.0 : 0.5) * a.projectionMatrix();
    EXPECT_TRUE(b.center().isApprox(a.center(), 1e-9));
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector3d X(2 * u(rng), 2 * u(rng), 2 * u(rng));
      Eigen::Vector2d ua, ub;
      const bool fa = a.project(X, ua), fb = b.project(X, ub);
      ASSERT_EQ(fa, fb);
      if (fa) {
        EXPECT_NEAR((ua - ub).norm(), 0.0, 1e-8);
        EXPECT_EQ(a.pixel(X), b.pixel(X));
      }
    }
  }
}

TEST(Camera, RodriguesMatchesOpenCV) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d r(u(rng), u(rng), u(rng));
    cv::Mat rv = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z()), Rm;
    cv::Rodrigues(rv, Rm);
    const Eigen::Matrix3d R = topopose::rodrigues(r);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(R(a, b), Rm.at<double>(a, b), 1e-12);
  }
  EXPECT_TRUE(topopose::rodrigues(Eigen::Vector3d::Zero()).isIdentity());
}

TEST(Camera, DistortionMatchesCvProjectPoints) {
  Camera c = simpleCamera();
  c.R = topopose::rodrigues(Eigen::Vector3d(0.1, -0.2, 0.05));
  c.t = Eigen::Vector3d(0.1, -0.05, 3);
  c.has_dist = true;
  c.dist << -0.21, 0.08, 0.0012, -0.0007, -0.015;
  std::vector<cv::Point3d> pts;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  cv::Mat K(3, 3, CV_64F), dist(1, 5, CV_64F), rvec(3, 1, CV_64F), tvec(3, 1, CV_64F);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) K.at<double>(a, b) = c.K(a, b);
  for (int i = 0; i < 5; ++i) dist.at<double>(0, i) = c.dist[i];
  cv::Mat Rm(3, 3, CV_64F);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Rm.at<double>(a, b) = c.R(a, b);
  cv::Rodrigues(Rm, rvec);
  for (int i = 0; i < 3; ++i) tvec.at<double>(i) = c.t[i];
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, rvec, tvec, K, dist, ref);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(c.project({pts[i].x, pts[i].y, pts[i].z}, uv));
    EXPECT_NEAR(uv.x(), ref[i].x, 1e-6);
    EXPECT_NEAR(uv.y(), ref[i].y, 1e-6);
  }
  EXPECT_FALSE(c.isLinear());
}

TEST(FramePattern, FormatsOneIntegerConversion) {
  EXPECT_EQ(topopose::formatFramePattern("cam00/%06d.png", 12), "cam00/000012.png");
  EXPECT_EQ(topopose::formatFramePattern("%d.png", 7), "7.png");
  EXPECT_EQ(topopose::formatFramePattern("a%%b/%03i.png", 5), "a%b/005.png");
  EXPECT_THROW(topopose::formatFramePattern("cam.png", 1), topopose::InputError);
  EXPECT_THROW(topopose::formatFramePattern("%s.png", 1), topopose::InputError);
  EXPECT_THROW(topopose::formatFramePattern("%d_%d.png", 1), topopose::InputError);
}
