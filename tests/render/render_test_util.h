// A small synthetic scene with a known layout, and checks that a picture
// really shows it.
#pragma once

#include "topopose/common/result.h"
#include "topopose/common/tree.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/render/snapshot.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <string>

namespace topopose::test {

/** \brief A vertical capsule (axis x = y = 0, z from 0.3 to 1.1, radius
 * 0.15) in a 40 x 40 x 60 grid of 2.5 cm voxels, its axis as skeleton, a
 * 3-vertex tree along it and two labelled parts (head on top, foot_l at the
 * bottom). */
struct CapsuleScene {
  VoxelGrid hull{Eigen::Vector3i(40, 40, 60), Eigen::Vector3d(-0.4875, -0.4875, 0.0125), 0.025};
  VoxelGrid skeleton{Eigen::Vector3i(40, 40, 60), Eigen::Vector3d(-0.4875, -0.4875, 0.0125), 0.025};
  SkeletonTree tree;
  std::vector<LabelledPart> parts;

  CapsuleScene() {
    const Eigen::Vector3d a(0, 0, 0.3), b(0, 0, 1.1);
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector3d p = hull.toWorld(i);
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      if ((p - (a + t * (b - a))).norm() <= 0.15) hull[i] = 1;
    }
    for (std::size_t i = 0; i < skeleton.size(); ++i) {
      const Eigen::Vector3d p = skeleton.toWorld(i);
      if (hull[i] && std::abs(p.x()) < 0.02 && std::abs(p.y()) < 0.02) skeleton[i] = 1;
    }
    tree.vertices = {{0, a, VertexKind::Ending, false, Eigen::Vector3d(0, 0, 0.15)},
                     {1, Eigen::Vector3d(0, 0, 0.7), VertexKind::Junction, false, std::nullopt},
                     {2, b, VertexKind::Ending, false, Eigen::Vector3d(0, 0, 1.25)}};
    tree.edges = {{0, 1, 0.4, false}, {1, 2, 0.4, false}};
    LabelledPart head;
    head.name = "head";
    head.position = Eigen::Vector3d(0, 0, 1.25);
    head.skeleton_position = b;
    head.vertex = 2;
    LabelledPart foot;
    foot.name = "foot_l";
    foot.position = Eigen::Vector3d(0, 0, 0.15);
    foot.skeleton_position = a;
    foot.vertex = 0;
    parts = {head, foot};
  }

  render::Scene scene() const {
    render::Scene s;
    s.hull = &hull;
    s.skeleton = &skeleton;
    s.tree = &tree;
    s.parts = parts;
    s.title = "frame 7  |  matched  |  distance 0.12";
    return s;
  }
};

/** \brief Number of pixels of `img` (BGR) within `tol` (max channel
 * difference) of the RGB colour `rgb` (in [0, 1]). */
inline int countColour(const cv::Mat& img, const Eigen::Vector3d& rgb, int tol) {
  const int r = static_cast<int>(std::lround(rgb.x() * 255));
  const int g = static_cast<int>(std::lround(rgb.y() * 255));
  const int b = static_cast<int>(std::lround(rgb.z() * 255));
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - b) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - r) <= tol) ++n;
    }
  return n;
}

/** \brief Pixels differing from the background by more than 40 on some channel. */
inline int countForeground(const cv::Mat& img, const Eigen::Vector3d& bg) {
  const cv::Vec3i b(static_cast<int>(bg.z() * 255), static_cast<int>(bg.y() * 255),
                    static_cast<int>(bg.x() * 255));
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - b[0]) > 40 || std::abs(p[1] - b[1]) > 40 || std::abs(p[2] - b[2]) > 40)
        ++n;
    }
  return n;
}

/** \brief The picture at `path` shows the capsule scene: the asked size,
 * not uniform, the subject in the middle and only background in the
 * corners, the head's colour present. */
inline void expectShowsCapsule(const std::string& path, int width, int height,
                               const render::SnapshotOptions& opt = {}) {
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << path << " is not a readable picture";
  EXPECT_EQ(img.cols, width);
  EXPECT_EQ(img.rows, height);

  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 20.0) << "the picture is (nearly) uniform";

  // The middle third (horizontally) holds the subject...
  const cv::Mat middle = img(cv::Rect(width / 3, height / 4, width / 3, height / 2));
  EXPECT_GT(countForeground(middle, opt.background), middle.total() / 10)
      << "the subject is not in the middle of the picture";
  // ... and the corners show only background (the title is top-left).
  const int c = std::max(4, std::min(width, height) / 12);
  for (const cv::Rect r : {cv::Rect(width - c, 0, c, c), cv::Rect(0, height - c, c, c),
                           cv::Rect(width - c, height - c, c, c)})
    EXPECT_EQ(countForeground(img(r), opt.background), 0)
        << "corner at " << r.x << "," << r.y << " is not background";
  EXPECT_GT(countColour(img, render::partColour("head"), 40), 30) << "no head-coloured ball";
  EXPECT_GT(countColour(img, render::partColour("foot_l"), 40), 30) << "no foot-coloured ball";
}

}  // namespace topopose::test
