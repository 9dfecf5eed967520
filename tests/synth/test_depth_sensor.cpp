// Depth captures and the sensor model: exact depth through a depth rig the
// io reads back, and each effect of the model measured on known images.
#include "topopose/common/error.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/image_io.h"
#include "topopose/io/truth_io.h"
#include "topopose/synth/capture.h"
#include "topopose/synth/depth_sensor.h"
#include "topopose/synth/render.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

using namespace topopose;
using namespace topopose::synth;

namespace {
cv::Mat flat(double metres, int w = 200, int h = 150) {
  return cv::Mat(h, w, CV_16U, cv::Scalar(std::lround(metres / kSynthDepthScale)));
}
}  // namespace

TEST(DepthSensor, ExactIsTheImage) {
  const cv::Mat a = flat(1.0);
  EXPECT_EQ(cv::norm(applyDepthSensor(a, kSynthDepthScale, DepthSensorModel{}, 1), a, cv::NORM_INF), 0);
}

TEST(DepthSensor, NoiseGrowsWithTheSquareOfTheDepth) {
  DepthSensorModel m;
  m.noise = 0.002;
  for (double z : {1.0, 2.0}) {
    const cv::Mat out = applyDepthSensor(flat(z), kSynthDepthScale, m, 3);
    cv::Mat metres;
    out.convertTo(metres, CV_64F, kSynthDepthScale);
    cv::Scalar mean, sd;
    cv::meanStdDev(metres, mean, sd);
    EXPECT_NEAR(mean[0], z, 0.001) << z;
    EXPECT_NEAR(sd[0], m.noise * z * z, 0.1 * m.noise * z * z) << z;
  }
  // Seeded: the same seed, the same image; another seed, another.
  EXPECT_EQ(cv::norm(applyDepthSensor(flat(1), kSynthDepthScale, m, 3),
                     applyDepthSensor(flat(1), kSynthDepthScale, m, 3), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(applyDepthSensor(flat(1), kSynthDepthScale, m, 3),
                     applyDepthSensor(flat(1), kSynthDepthScale, m, 4), cv::NORM_INF), 0);
}

TEST(DepthSensor, StepsEdgesAndHoles) {
  DepthSensorModel q;
  q.step = 0.003;  // 12 mm at 2 m
  cv::Mat ramp(1, 400, CV_16U);
  for (int u = 0; u < 400; ++u) ramp.at<unsigned short>(0, u) = static_cast<unsigned short>(20000 + u);
  const cv::Mat stepped = applyDepthSensor(ramp, kSynthDepthScale, q, 1);
  // 2.00 to 2.04 m in 0.1 mm: a few levels about 12 mm apart, each value
  // within half a step of the true one.
  std::set<unsigned short> levels;
  for (int u = 0; u < 400; ++u) {
    const double z = stepped.at<unsigned short>(0, u) * kSynthDepthScale;
    const double truth = ramp.at<unsigned short>(0, u) * kSynthDepthScale;
    EXPECT_LE(std::abs(z - truth), 0.5 * q.step * truth * truth + 1e-4) << u;
    levels.insert(stepped.at<unsigned short>(0, u));
  }
  EXPECT_GE(levels.size(), 3u);
  EXPECT_LE(levels.size(), 5u);

  // A square in front of a wall: no return on both sides of its outline.
  cv::Mat scene = flat(2.0);
  scene(cv::Rect(50, 40, 60, 50)).setTo(std::lround(1.0 / kSynthDepthScale));
  DepthSensorModel e;
  e.drop_edges = true;
  const cv::Mat edged = applyDepthSensor(scene, kSynthDepthScale, e, 1);
  EXPECT_EQ(edged.at<unsigned short>(40, 70), 0);   // the square's top row
  EXPECT_EQ(edged.at<unsigned short>(39, 70), 0);   // the wall just above
  EXPECT_GT(edged.at<unsigned short>(41, 70), 0);   // inside
  EXPECT_GT(edged.at<unsigned short>(10, 10), 0);   // the wall
  EXPECT_EQ(edged.at<unsigned short>(0, 0), scene.at<unsigned short>(0, 0));

  DepthSensorModel h;
  h.holes = 0.05;
  const cv::Mat holed = applyDepthSensor(scene, kSynthDepthScale, h, 1);
  const double lost = 1.0 - cv::countNonZero(holed) / static_cast<double>(holed.total());
  EXPECT_GE(lost, 0.05);
  EXPECT_LT(lost, 0.06);
}

TEST(DepthCapture, WritesADepthRigTheIoReadsWithTheExactDepth) {
  const std::string dir = test::scratchDir("depth");
  CaptureOptions o;
  o.kind = SubjectKind::Hand;
  o.poses = 2;
  o.depth_cameras = 2;
  o.width = 160;
  o.height = 120;
  o.progress = false;
  writeCapture(o, dir);
  namespace fs = std::filesystem;
  EXPECT_FALSE(fs::exists(dir + "/rig.yaml"));
  const DepthRig rig = io::readDepthRig(dir + "/depth_rig.yaml");
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(rig.cameras[1].camera.name, "d01");
  EXPECT_EQ(io::depthRigFrames(rig), (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(rig.cameras[0].depth_scale, kSynthDepthScale);
  EXPECT_TRUE(fs::exists(io::truthPath(dir + "/truth", 1)));
  // No sensor model: the written image is the rendered one.
  PoseOptions pose;
  const Subject s = makeSubject(SubjectKind::Hand, pose, frameSeed(o.seed, 1));
  const cv::Mat want = renderDepth(s, rig.cameras[0].camera, kSynthDepthScale);
  const cv::Mat got = io::readDepthImage(io::depthFramePath(rig, rig.cameras[0], 1), 160, 120, "d00");
  EXPECT_GT(cv::countNonZero(want), 100);
  EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0);

  o.sensor.holes = 0.01;
  o.depth_cameras = 0;
  EXPECT_THROW(writeCapture(o, dir + "/x"), InputError);  // a sensor model without depth cameras
  o.depth_cameras = 1;
  o.flexion_min = 0.8;
  o.flexion_max = 0.2;
  EXPECT_THROW(writeCapture(o, dir + "/y"), InputError);
}
