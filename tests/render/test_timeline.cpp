// The take's timeline: the status strip holds each frame's colour, each
// part's line is at its height, and `topopose plot` draws a run's folder.
#include "topopose/common/error.h"
#include "topopose/io/result_io.h"
#include "topopose/render/snapshot.h"
#include "topopose/render/timeline.h"

#include "test_support.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

namespace render = topopose::render;
using topopose::FrameResult;

namespace {

// Frames 0..19: the head at 1.7, a hand rising from 0.5 to 1.5; every fifth
// frame aborted (no parts), frame 7 partial (no hand).
std::vector<FrameResult> take() {
  std::vector<FrameResult> out;
  for (int f = 0; f < 20; ++f) {
    FrameResult r;
    r.frame = f;
    if (f % 5 == 4) {
      r.abort(topopose::AbortReason::Ambiguous, "ambiguous");
    } else {
      r.matched = f != 7;
      r.partial = f == 7;
      r.parts.push_back({"head", Eigen::Vector3d(0, 0, 1.7), Eigen::Vector3d(0, 0, 1.7), 0, {}});
      if (f != 7)
        r.parts.push_back({"hand_l", Eigen::Vector3d(0.3, 0, 0.5 + f / 19.0), Eigen::Vector3d::Zero(), 1, {}});
    }
    out.push_back(r);
  }
  return out;
}

cv::Vec3b at(const cv::Mat& img, int x, int y) { return img.at<cv::Vec3b>(y, x); }

bool near(const cv::Vec3b& a, const cv::Scalar& b, int tol = 40) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) <= tol;
}

}  // namespace

TEST(Timeline, TheStripHoldsEachFramesStatusAndThePartsTheirHeights) {
  const std::string dir = topopose::test::scratchDir("timeline");
  const auto results = take();
  render::TimelineOptions opt;
  opt.changed_frames = {3};
  render::renderTimeline(results, Eigen::Vector3d::UnitZ(), opt, dir + "/t.png");
  const cv::Mat img = cv::imread(dir + "/t.png", cv::IMREAD_COLOR);
  ASSERT_EQ(img.cols, 1400);
  ASSERT_EQ(img.rows, 700);
  const render::TimelineLayout l = render::timelineLayout(results, opt);
  const int strip = (l.strip_top + l.strip_bottom) / 2;
  for (const FrameResult& r : results) {
    const Eigen::Vector3i c = render::statusColourBgr(r);
    EXPECT_TRUE(near(at(img, l.xOf(r.frame), strip), cv::Scalar(c.x(), c.y(), c.z()), 3))
        << "frame " << r.frame << " (" << r.status() << ")";
  }
  // Matched, partial and aborted differ.
  EXPECT_NE(render::statusColourBgr(results[0]), render::statusColourBgr(results[4]));
  EXPECT_NE(render::statusColourBgr(results[0]), render::statusColourBgr(results[7]));
  // The hand's line at frame 10 at its height: 0.5 + 10/19 within the
  // heights drawn (0.5 .. 1.7, 5% padding each side).
  const double lo = 0.5 - 0.06, hi = 1.7 + 0.06, h = 0.5 + 10 / 19.0;
  const int y = l.chart_bottom - static_cast<int>(std::lround((h - lo) / (hi - lo) * (l.chart_bottom - l.chart_top)));
  const Eigen::Vector3d rgb = render::partColour("hand_l");
  const cv::Scalar hand(255 * rgb.z(), 255 * rgb.y(), 255 * rgb.x());
  bool found = false;
  for (int dy = -2; dy <= 2; ++dy) found = found || near(at(img, l.xOf(10), y + dy), hand);
  EXPECT_TRUE(found);
  // No hand where it is missing (frame 7) nor on an aborted frame (frame 4).
  for (int f : {4, 7})
    for (int yy = l.chart_top + 1; yy < l.chart_bottom; ++yy)
      EXPECT_FALSE(near(at(img, l.xOf(f), yy), hand, 20)) << "frame " << f << " row " << yy;
  // The relabelled frame's triangle, under the strip.
  EXPECT_TRUE(near(at(img, l.xOf(3), l.strip_bottom + 8), cv::Scalar(40, 35, 30), 30));
  EXPECT_FALSE(near(at(img, l.xOf(2), l.strip_bottom + 8), cv::Scalar(40, 35, 30), 30));
}

TEST(Timeline, RefusesNothingToDrawAndTinyPictures) {
  const std::string dir = topopose::test::scratchDir("timeline_bad");
  EXPECT_THROW(render::renderTimeline({}, Eigen::Vector3d::UnitZ(), {}, dir + "/a.png"), topopose::InputError);
  render::TimelineOptions tiny;
  tiny.width = 100;
  EXPECT_THROW(render::renderTimeline(take(), Eigen::Vector3d::UnitZ(), tiny, dir + "/b.png"),
               topopose::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/b.png"));
}

TEST(PlotCli, DrawsARunsFolderAndRefusesBadOptions) {
  const std::string dir = topopose::test::scratchDir("plot");
  for (const FrameResult& r : take())
    topopose::io::writeResult(r, dir + "/out/frames/" + std::to_string(r.frame) + ".json");
  std::ofstream(dir + "/out/track.json")
      << R"({"model": "human", "per_frame": [{"frame": 3, "changed": true}, {"frame": 5, "changed": false}]})";
  ASSERT_EQ(topopose::test::runTopopose("plot " + dir + "/out", dir), 0);
  const cv::Mat img = cv::imread(dir + "/out/timeline.png", cv::IMREAD_COLOR);
  EXPECT_EQ(img.cols, 1400);
  ASSERT_EQ(topopose::test::runTopopose("plot " + dir + "/out --parts hand_l --size 800x400 --out " + dir + "/h.png", dir), 0);
  EXPECT_EQ(cv::imread(dir + "/h.png", cv::IMREAD_COLOR).rows, 400);
  EXPECT_EQ(topopose::test::runTopopose("plot " + dir + "/out --parts elbow", dir), 1);
  EXPECT_EQ(topopose::test::runTopopose("plot " + dir + "/out --size 10x10", dir), 1);
  EXPECT_EQ(topopose::test::runTopopose("plot " + dir + "/nothere", dir), 1);
}
