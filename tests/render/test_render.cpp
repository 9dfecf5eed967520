// Pictures of a synthetic scene: size, content, views, options and refusals.
#include "render_test_util.h"
#include "test_support.h"

#include "topopose/common/error.h"
#include "topopose/render/snapshot.h"

#include <set>

namespace topopose {
namespace {

using test::CapsuleScene;

// Bounding box of the pixels that differ from the background, ignoring the
// bottom rows (where the view's name is written).
cv::Rect foregroundBox(const cv::Mat& img, const Eigen::Vector3d& bg, int ignore_bottom) {
  const cv::Vec3i b(static_cast<int>(bg.z() * 255), static_cast<int>(bg.y() * 255),
                    static_cast<int>(bg.x() * 255));
  int x0 = img.cols, y0 = img.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < img.rows - ignore_bottom; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - b[0]) > 20 || std::abs(p[1] - b[1]) > 20 || std::abs(p[2] - b[2]) > 20) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  if (x1 < 0) return {};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

TEST(RenderSnapshot, WritesAPictureThatShowsTheSubject) {
  const std::string dir = test::scratchDir("png");
  const CapsuleScene capsule;
  render::SnapshotOptions opt;
  opt.width = 320;
  opt.height = 240;
  const std::string png = dir + "/front.png";
  render::renderSnapshot(capsule.scene(), opt, png);
  test::expectShowsCapsule(png, 320, 240, opt);
  // Written atomically: no temporary left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(RenderSnapshot, MosaicShowsTheSubjectInEveryView) {
  const std::string dir = test::scratchDir("png");
  const CapsuleScene capsule;
  render::SnapshotOptions opt;
  opt.width = 400;
  opt.height = 400;
  opt.views = {"all"};
  const std::string png = dir + "/all.png";
  render::renderSnapshot(capsule.scene(), opt, png);
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 400);
  EXPECT_EQ(img.rows, 400);
  // Each quadrant's middle holds part of the subject.
  for (int q = 0; q < 4; ++q) {
    const cv::Rect middle((q % 2) * 200 + 70, (q / 2) * 200 + 60, 60, 80);
    EXPECT_GT(test::countForeground(img(middle), opt.background), 200) << "view " << q;
  }
}

TEST(RenderSnapshot, CameraFollowsTheUpDirection) {
  const std::string dir = test::scratchDir("png");
  const CapsuleScene capsule;
  render::Scene scene = capsule.scene();
  scene.title.clear();
  render::SnapshotOptions opt;
  opt.width = 300;
  opt.height = 300;
  opt.labels = false;
  const int bottom = 30;  // the view's name

  auto box = [&](const render::Scene& s, const std::string& view) {
    opt.views = {view};
    const std::string png = dir + "/" + view + ".png";
    render::renderSnapshot(s, opt, png);
    const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
    EXPECT_FALSE(img.empty());
    return img.empty() ? cv::Rect() : foregroundBox(img, opt.background, bottom);
  };
  // The capsule stands along z: tall in the front view, a disc from the top.
  const cv::Rect front = box(scene, "front");
  ASSERT_GT(front.area(), 0);
  EXPECT_GT(front.height, 2.5 * front.width) << front;
  EXPECT_GT(front.height, 200) << "the subject should fill the picture's height";
  const cv::Rect top = box(scene, "top");
  ASSERT_GT(top.area(), 0);
  EXPECT_NEAR(static_cast<double>(top.width) / top.height, 1.0, 0.25) << top;
  // With y up, the same capsule lies along the picture seen from the side
  // (the front view looks along -z then, down its axis).
  scene.up = Eigen::Vector3d::UnitY();
  const cv::Rect lying = box(scene, "side");
  ASSERT_GT(lying.area(), 0);
  EXPECT_GT(lying.width, 2.5 * lying.height) << lying;
}

TEST(RenderSnapshot, HullOpacityZeroHidesTheHull) {
  const std::string dir = test::scratchDir("png");
  const CapsuleScene capsule;
  render::SnapshotOptions opt;
  opt.width = 200;
  opt.height = 200;
  opt.labels = false;
  std::vector<int> counts;
  for (const auto& [opacity, voxels] : std::vector<std::pair<double, bool>>{
           {0.0, false}, {0.25, false}, {0.25, true}}) {
    opt.hull_opacity = opacity;
    opt.hull_as_voxels = voxels;
    const std::string png = dir + "/o.png";
    render::renderSnapshot(capsule.scene(), opt, png);
    const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    cv::Mat diff;
    cv::absdiff(img, cv::Scalar(opt.background.z() * 255, opt.background.y() * 255,
                                opt.background.x() * 255),
                diff);
    cv::Mat gray;
    cv::transform(diff, gray, cv::Matx13f(1, 1, 1));
    counts.push_back(cv::countNonZero(gray > 15));
  }
  // Without the hull only the thin skeleton, tree and balls differ from the
  // background; the translucent hull (surface or voxels) covers far more.
  EXPECT_GT(counts[1], 2 * counts[0]);
  EXPECT_GT(counts[2], 2 * counts[0]);
}

TEST(RenderSnapshot, EmptySceneStillGivesAPicture) {
  const std::string dir = test::scratchDir("png");
  render::Scene scene;
  scene.title = "frame 3  |  aborted: empty_hull";
  render::SnapshotOptions opt;
  opt.width = 120;
  opt.height = 90;
  render::renderSnapshot(scene, opt, dir + "/empty.png");
  const cv::Mat img = cv::imread(dir + "/empty.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 120);
  EXPECT_EQ(img.rows, 90);
  EXPECT_GT(test::countForeground(img, opt.background), 20) << "the title should be written";
}

TEST(RenderSnapshot, RefusesBadSizesViewsAndPaths) {
  const CapsuleScene capsule;
  const std::string dir = test::scratchDir("png");
  render::SnapshotOptions opt;
  opt.width = 0;
  EXPECT_THROW(render::renderSnapshot(capsule.scene(), opt, dir + "/a.png"), InputError);
  opt = {};
  opt.views = {"sideways"};
  try {
    render::renderSnapshot(capsule.scene(), opt, dir + "/a.png");
    ADD_FAILURE() << "an unknown view was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sideways"), std::string::npos) << e.what();
  }
  opt = {};
  opt.width = opt.height = 64;
  EXPECT_THROW(render::renderSnapshot(capsule.scene(), opt, "/dev/null/cannot/a.png"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.png"));
}

TEST(ParseViews, NamesListsAndAll) {
  EXPECT_EQ(render::parseViews("front"), std::vector<std::string>{"front"});
  EXPECT_EQ(render::parseViews("side, top"), (std::vector<std::string>{"side", "top"}));
  EXPECT_EQ(render::parseViews("all"),
            (std::vector<std::string>{"front", "side", "top", "back"}));
  EXPECT_THROW(render::parseViews("left"), InputError);
  EXPECT_THROW(render::parseViews(""), InputError);
  EXPECT_THROW(render::parseViews("all,front"), InputError);  // 5 views
}

TEST(PartColour, BuiltinModelsNeverShareAColourAndColoursAreStable) {
  const std::vector<std::vector<std::string>> models = {
      {"head", "neck", "pelvis", "hand_l", "hand_r", "foot_l", "foot_r"},
      {"palm", "thumb", "index", "middle", "ring", "little", "forearm"},
      {"head", "shoulders", "hips", "foot_fl", "foot_fr", "foot_hl", "foot_hr", "tail"}};
  for (const auto& parts : models) {
    std::set<std::vector<double>> colours;
    for (const auto& p : parts) {
      const Eigen::Vector3d c = render::partColour(p);
      colours.insert({c.x(), c.y(), c.z()});
    }
    EXPECT_EQ(colours.size(), parts.size()) << parts.front() << "...";
  }
  EXPECT_EQ(render::partColour("some_other_part"), render::partColour("some_other_part"));
}

}  // namespace
}  // namespace topopose

namespace topopose {
namespace {

TEST(FrameTitle, SaysFrameModelStatusAndDistance) {
  FrameResult r;
  r.frame = 12;
  r.model = "human";
  r.matched = true;
  r.distance = 0.183;
  r.threshold = 2.0;
  EXPECT_EQ(render::frameTitle(r), "frame 12  |  human  |  matched  |  distance 0.183 (threshold 2)");
  r.abort(AbortReason::HullTouchesBorder, "the hull touches the volume's border");
  r.distance.reset();
  EXPECT_EQ(render::frameTitle(r),
            "frame 12  |  human  |  aborted: hull_touches_border\nthe hull touches the volume's border");
  const render::Scene s = render::sceneOf(r, Eigen::Vector3d::UnitY());
  EXPECT_TRUE(s.parts.empty());
  EXPECT_EQ(s.tree, nullptr);
  EXPECT_EQ(s.up, Eigen::Vector3d::UnitY());
}

TEST(FrameTitle, NamesTheMissingPartsOfAPartialFrame) {
  FrameResult r;
  r.frame = 3;
  r.model = "human";
  r.partial = true;
  r.missing = {"hand_l", "hand_r"};
  r.confidence = 0.4;
  r.message = "partial: hand_l, hand_r not found";
  EXPECT_EQ(render::frameTitle(r),
            "frame 3  |  human  |  partial, not found: hand_l hand_r  |  confidence 0.40\n"
            "partial: hand_l, hand_r not found");
}

// A long message is broken at spaces into lines of the width; short lines,
// line breaks of its own and words longer than the width are kept apart.
TEST(FrameTitle, LongLinesAreBrokenAtSpaces) {
  EXPECT_EQ(render::wrapLines("", 10), "");
  EXPECT_EQ(render::wrapLines("short", 10), "short");
  EXPECT_EQ(render::wrapLines("one two three four", 9), "one two\nthree\nfour");
  EXPECT_EQ(render::wrapLines("first line\nsecond one here", 10), "first line\nsecond one\nhere");
  EXPECT_EQ(render::wrapLines("abcdefghijkl mn", 5), "abcde\nfghij\nkl mn");
  EXPECT_EQ(render::wrapLines("ends in spaces   ", 6), "ends\nin\nspaces");
  EXPECT_EQ(render::wrapLines("a\n\nb", 3), "a\n\nb");
  // Every line of a long message fits, and no word is lost.
  const std::string msg =
      "partial: thumb not found: the branch labelled so is shorter than 0.65 of the model's limb "
      "(a stub: the limb may lie along the body); distance 0.7177; index, middle, ring, little: "
      "not named";
  const std::string w = render::wrapLines(msg, 40);
  std::stringstream lines(w);
  std::string joined;
  for (std::string line; std::getline(lines, line);) {
    EXPECT_LE(line.size(), 40u) << line;
    joined += (joined.empty() ? "" : " ") + line;
  }
  EXPECT_EQ(joined, msg);
}

}  // namespace
}  // namespace topopose
