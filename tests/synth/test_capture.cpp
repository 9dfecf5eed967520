// Whole captures on disk, checked by a carver that knows only FORMATS.md
// section 1 (carve.h): the hull contains every truth point, complete
// subjects stay off the volume border, and the limbs of the hull are apart.
#include "topopose/common/error.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/truth_io.h"
#include "topopose/synth/capture.h"

#include "carve.h"
#include "synth_fixture.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace topopose;
using namespace topopose::synth;

namespace {

#if defined(TOPOPOSE_SANITIZED)
constexpr int kPoses = 1;
#else
constexpr int kPoses = 3;
#endif

using test::inflated;
using test::writeTestCapture;

}  // namespace

TEST(Capture, WritesTheDocumentedFiles) {
  const std::string dir = writeTestCapture(SubjectKind::Human, "random", 2, "files");
  namespace fs = std::filesystem;
  EXPECT_TRUE(fs::exists(dir + "/rig.yaml"));
  for (int c = 0; c < 8; ++c)
    for (int f = 0; f < 2; ++f) {
      char p[64];
      std::snprintf(p, sizeof p, "/cam%02d/%06d.png", c, f);
      EXPECT_TRUE(fs::exists(dir + p)) << p;
    }
  EXPECT_TRUE(fs::exists(dir + "/truth/0.json"));
  EXPECT_TRUE(fs::exists(dir + "/truth/1.json"));
  EXPECT_FALSE(fs::exists(dir + "/truth/2.json"));
  // Our own readers agree with it.
  const Rig rig = io::readRig(dir + "/rig.yaml");
  EXPECT_EQ(rig.cameras.size(), 8u);
  EXPECT_EQ(io::rigFrames(rig), (std::vector<int>{0, 1}));
  EXPECT_EQ(rig.up, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(rig.volume_min, defaultVolume(SubjectKind::Human).min());
  const auto truth = io::readTruthDir(dir + "/truth");
  ASSERT_EQ(truth.size(), 2u);
  // The truth is that of the documented subject of each frame.
  const Subject s1 = makeSubject(SubjectKind::Human, PoseOptions{}, frameSeed(1, 1));
  for (const auto& [n, p] : s1.truth) EXPECT_NEAR((truth.at(1).parts.at(n) - p).norm(), 0, 1e-9) << n;
  const cv::Mat sil = cv::imread(dir + "/cam03/000001.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(sil.empty());
  EXPECT_EQ(sil.type(), CV_8U);
  EXPECT_EQ(sil.cols, 400);
  EXPECT_EQ(sil.rows, 300);
  // No temporary files left behind.
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Capture, IndependentReaderCarvesAHullContainingTheTruth) {
  for (SubjectKind k : {SubjectKind::Human, SubjectKind::Hand, SubjectKind::Quadruped}) {
    for (const std::string preset : {"random", "rest"}) {
      const std::string dir = writeTestCapture(k, preset, preset == "rest" ? 1 : kPoses,
                                               std::string(toString(k)) + preset);
      carve::Capture cap = carve::readCapture(dir);
      ASSERT_EQ(cap.cams.size(), 8u);
      const int frames = preset == "rest" ? 1 : kPoses;
      for (int f = 0; f < frames; ++f) {
        const carve::Hull h = carve::carveFrame(cap, f, 48);
        SCOPED_TRACE(std::string(toString(k)) + " " + preset + " frame " + std::to_string(f));
        ASSERT_GT(h.count(), 50u);
        for (const auto& [name, p] : carve::readTruth(dir + "/truth/" + std::to_string(f) + ".json"))
          EXPECT_TRUE(h.nearOccupied(p)) << name;
        // Complete subjects stay off the border; the hand's forearm leaves the volume.
        EXPECT_EQ(h.touchesBorder(), k == SubjectKind::Hand);
      }
    }
  }
}

TEST(Capture, EulerCharacteristicOfKnownShapes) {
  carve::Hull h;
  h.dims = {6, 6, 3};
  h.vs = 1;
  h.occ.assign(6 * 6 * 3, 0);
  auto set = [&](int x, int y, int z) { h.occ[static_cast<std::size_t>(x + 6 * (y + 6 * z))] = 1; };
  set(1, 1, 1);
  EXPECT_EQ(carve::euler(h), 1);  // a cube
  set(3, 3, 1);
  EXPECT_EQ(carve::euler(h), 2);  // two cubes
  h.occ.assign(h.occ.size(), 0);
  for (int x = 1; x <= 4; ++x)
    for (int y = 1; y <= 4; ++y)
      if (x == 1 || x == 4 || y == 1 || y == 4) set(x, y, 1);
  EXPECT_EQ(carve::euler(h), 0);  // a ring: one tunnel
  set(2, 2, 1);
  set(3, 3, 1);
  EXPECT_EQ(carve::euler(h), -1);  // the diagonal splits the hole in two tunnels
}

TEST(Capture, HandOnHipMakesATunnelTheRestPoseHasNone) {
  for (const std::string preset : {"hand_on_hip", "rest"}) {
    const std::string dir = writeTestCapture(SubjectKind::Human, preset, 1, preset);
    carve::Capture cap = carve::readCapture(dir);
    const carve::Hull h = carve::carveFrame(cap, 0, 64);
    for (const auto& [name, p] : carve::readTruth(dir + "/truth/0.json")) EXPECT_TRUE(h.nearOccupied(p)) << name;
    EXPECT_FALSE(h.touchesBorder());
    const carve::Components all = carve::components(h, [](const cv::Vec3d&) { return true; });
    ASSERT_EQ(all.sizes.size(), 1u) << preset;
    // One component, no cavity (a visual hull has none): tunnels = 1 - euler.
    const long tunnels = 1 - carve::euler(h);
    if (preset == "rest") {
      EXPECT_EQ(tunnels, 0);
    } else {
      EXPECT_GE(tunnels, 1);
    }
  }
}

TEST(Capture, LimbsOfTheVisualHullAreApart) {
  // Remove the core of the body from the 8-camera hull at grid 64: the
  // extremities of different limbs must then lie in different pieces (the
  // limbs do not merge in the hull, so its skeleton has a branch per limb).
  // (arms_raised: the hands above the head, an X-shaped tree.)
  struct Kind {
    SubjectKind kind;
    std::vector<std::string> core;
    double inflate;
    std::vector<std::string> tips;
    std::vector<std::string> presets;
  };
  const std::vector<Kind> kinds = {
      {SubjectKind::Human, {"torso", "pelvis", "neck", "shoulder_l", "shoulder_r"}, 0.10,
       {"head", "hand_l", "hand_r", "foot_l", "foot_r"}, {"rest", "random", "arms_raised"}},
      {SubjectKind::Hand, {"palm"}, 0.02, {"thumb", "index", "middle", "ring", "little", "forearm"},
       {"rest", "random"}},
      {SubjectKind::Quadruped, {"body"}, 0.07, {"head", "foot_fl", "foot_fr", "foot_hl", "foot_hr", "tail"},
       {"rest", "random"}}};
  for (const Kind& kd : kinds) {
    for (const std::string& preset : kd.presets) {
      const int poses = preset == "random" ? kPoses : 1;
      const std::string dir = writeTestCapture(kd.kind, preset, poses, std::string("limbs") + toString(kd.kind) + preset, 5);
      carve::Capture cap = carve::readCapture(dir);
      for (int f = 0; f < poses; ++f) {
        PoseOptions po;
        po.preset = preset;
        const Subject s = makeSubject(kd.kind, po, frameSeed(5, f));
        std::vector<Primitive> core;
        for (const Primitive& p : s.primitives)
          for (const std::string& c : kd.core)
            if (p.part == c) core.push_back(inflated(p, kd.inflate));
        const carve::Hull h = carve::carveFrame(cap, f, 64);
        const carve::Components comp = carve::components(h, [&](const cv::Vec3d& x) {
          const Eigen::Vector3d p(x[0], x[1], x[2]);
          for (const Primitive& c : core)
            if (c.contains(p)) return false;
          return true;
        });
        std::map<int, std::string> owner;
        for (const std::string& tip : kd.tips) {
          const Eigen::Vector3d t = s.truth.at(tip);
          const int l = comp.near(h, cv::Vec3d(t.x(), t.y(), t.z()));
          EXPECT_GE(l, 0) << toString(kd.kind) << " " << preset << " frame " << f << ": " << tip
                          << " not in the hull";
          if (l < 0) continue;
          EXPECT_EQ(owner.count(l), 0u) << toString(kd.kind) << " " << preset << " frame " << f
                                        << ": " << tip << " merged with " << owner[l];
          owner[l] = tip;
        }
      }
    }
  }
}

TEST(Capture, BadOptionsAreRefused) {
  CaptureOptions o;
  o.progress = false;
  o.cameras = 0;
  EXPECT_THROW(writeCapture(o, test::scratchDir("bad")), InputError);
  o.cameras = 4;
  o.width = 8;
  EXPECT_THROW(writeCapture(o, test::scratchDir("bad")), InputError);
  o.width = 64;
  o.poses = 0;
  EXPECT_THROW(writeCapture(o, test::scratchDir("bad")), InputError);
  o.poses = 1;
  o.bvh = "/nonexistent/x.bvh";
  try {
    writeCapture(o, test::scratchDir("bad"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.bvh"), std::string::npos);
  }
}

// volume_scale: the volume that many times as large about its centre (a
// hand's bottom face kept, so that the forearm still leaves through it), and
// the subject is still inside every silhouette; a scale below 1 or above 8
// is refused naming the option.
TEST(Capture, AScaledVolumeIsARoomAboutTheSameSubject) {
  namespace fs = std::filesystem;
  for (SubjectKind k : {SubjectKind::Human, SubjectKind::Hand}) {
    CaptureOptions o;
    o.kind = k;
    o.poses = 1;
    o.width = 200;
    o.height = 150;
    o.progress = false;
    o.volume_scale = 2.0;
    const std::string dir = test::scratchDir(k == SubjectKind::Human ? "room-human" : "room-hand");
    writeCapture(o, dir);
    const Rig rig = io::readRig(dir + "/rig.yaml");
    const Eigen::AlignedBox3d v = defaultVolume(k);
    Eigen::Vector3d lo = v.center() - v.sizes(), hi = v.center() + v.sizes();
    if (k == SubjectKind::Hand) lo.z() = v.min().z();
    EXPECT_TRUE(rig.volume_min.isApprox(lo, 1e-9)) << rig.volume_min.transpose();
    EXPECT_TRUE(rig.volume_max.isApprox(hi, 1e-9)) << rig.volume_max.transpose();
    const cv::Mat sil = cv::imread(dir + "/cam00/000000.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(sil.empty());
    EXPECT_GT(cv::countNonZero(sil), 0);
  }
  CaptureOptions bad;
  bad.progress = false;
  for (double scale : {0.5, 9.0}) {
    bad.volume_scale = scale;
    try {
      writeCapture(bad, test::scratchDir("room-bad"));
      ADD_FAILURE() << scale;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--volume-scale"), std::string::npos) << e.what();
    }
  }
}

TEST(CaptureRealData, BvhHumanCaptureContainsTheTruth) {
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/mixamo_fingers.bvh");
  const std::string dir = test::scratchDir("bvh");
  CaptureOptions o;
  o.kind = SubjectKind::Human;
  o.bvh = test::sharedData("bvh/mixamo_fingers.bvh");
  o.max_frames = 2;
  o.width = 400;
  o.height = 300;
  o.progress = false;
  writeCapture(o, dir);
  carve::Capture cap = carve::readCapture(dir);
  for (int f = 0; f < 2; ++f) {
    const carve::Hull h = carve::carveFrame(cap, f, 48);
    for (const auto& [name, p] : carve::readTruth(dir + "/truth/" + std::to_string(f) + ".json"))
      EXPECT_TRUE(h.nearOccupied(p)) << name << " frame " << f;
    EXPECT_FALSE(h.touchesBorder());
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/truth/2.json"));
}
