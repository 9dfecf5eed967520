#include "topopose/common/error.h"
#include "topopose/hull/background.h"
#include "topopose/io/image_io.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include <gtest/gtest.h>

using topopose::hull::BackgroundSegmenter;

namespace {
double iou(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
}
}  // namespace

TEST(Background, ObjectKeptShadowSpeckleAndSmallBlobsDropped) {
  cv::Mat bg(240, 320, CV_8UC3);
  cv::randu(bg, cv::Scalar(50, 50, 50), cv::Scalar(200, 200, 200));
  cv::GaussianBlur(bg, bg, cv::Size(7, 7), 2);
  // A video of the empty scene: a few noisy frames.
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 5; ++i) {
    cv::Mat n(bg.size(), CV_8UC3), f;
    cv::randn(n, cv::Scalar::all(0), cv::Scalar::all(2));
    cv::add(bg, n, f);
    frames.push_back(f);
  }
  BackgroundSegmenter seg;
  seg.setBackground(frames);

  cv::Mat truth(bg.size(), CV_8U, cv::Scalar(0));
  cv::ellipse(truth, cv::Point(150, 120), cv::Size(40, 80), 0, 0, 360, cv::Scalar(255), -1);
  cv::Mat img = bg.clone();
  // Shadow: the background darkened to 60%, same chromaticity.
  cv::Mat sh(bg.size(), CV_8U, cv::Scalar(0));
  cv::rectangle(sh, cv::Rect(200, 150, 100, 60), cv::Scalar(255), -1);
  cv::Mat dark = bg * 0.6;
  dark.copyTo(img, sh);
  img.setTo(cv::Scalar(20, 180, 40), truth);
  // A small hole in the object that shows the background (filled back), a
  // distant small blob (dropped) and salt noise (opened away).
  cv::circle(img, cv::Point(150, 120), 3, cv::Scalar(0), -1);
  bg(cv::Rect(147, 117, 7, 7)).copyTo(img(cv::Rect(147, 117, 7, 7)));
  cv::circle(img, cv::Point(30, 30), 6, cv::Scalar(255, 0, 255), -1);
  for (int k = 0; k < 200; ++k) img.at<cv::Vec3b>(k % 240, (k * 37) % 320) = cv::Vec3b(255, 255, 0);

  const cv::Mat m = seg.segment(img);
  EXPECT_GT(iou(m, truth), 0.97);
  EXPECT_EQ(m.at<std::uint8_t>(120, 150), 255);  // hole filled
  EXPECT_EQ(m.at<std::uint8_t>(30, 30), 0);      // small blob dropped
  EXPECT_EQ(m.at<std::uint8_t>(180, 250), 0);    // shadow is background

  // The empty scene itself gives nothing.
  EXPECT_EQ(cv::countNonZero(seg.segment(frames[2])), 0);
}

TEST(Background, AVideoOfTheEmptySceneIsABackground) {
  const std::string dir = ::testing::TempDir() + "/topopose_bg_video";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/empty.avi";
  cv::Mat bg(120, 160, CV_8UC3);
  cv::randu(bg, cv::Scalar(40, 40, 40), cv::Scalar(200, 200, 200));
  cv::GaussianBlur(bg, bg, cv::Size(9, 9), 3);
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, bg.size());
    if (!w.isOpened()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
    for (int i = 0; i < 8; ++i) w.write(bg);
  }
  const auto frames = topopose::io::readBackgroundFrames(path, 160, 120, "camera test", 5);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_THROW(topopose::io::readBackgroundFrames(path, 320, 240, "camera test"),
               topopose::InputError);
  BackgroundSegmenter seg;
  seg.setBackground(frames);
  cv::Mat img = bg.clone();
  cv::rectangle(img, cv::Rect(50, 30, 40, 60), cv::Scalar(250, 20, 20), -1);
  const cv::Mat m = seg.segment(img);
  cv::Mat truth(bg.size(), CV_8U, cv::Scalar(0));
  cv::rectangle(truth, cv::Rect(50, 30, 40, 60), cv::Scalar(255), -1);
  EXPECT_GT(iou(m, truth), 0.95);
}
