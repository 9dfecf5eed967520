// The human pose presets arms_raised, arms_crossed, hands_on_hips and
// arms_along_body: their truth has the geometry the name says, the seed
// varies them a little, and their visual hulls have the expected shape.
#include "topopose/common/error.h"
#include "topopose/synth/capture.h"
#include "topopose/synth/subject.h"

#include "carve.h"
#include "synth_fixture.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace topopose;
using namespace topopose::synth;

namespace {

Subject preset(const std::string& name, unsigned seed, bool turn = false) {
  PoseOptions po;
  po.preset = name;
  po.random_turn = turn;
  return makeSubject(SubjectKind::Human, po, seed);
}

const Primitive& part(const Subject& s, const std::string& name) {
  for (const Primitive& p : s.primitives)
    if (p.part == name) return p;
  throw std::runtime_error("no primitive " + name);
}

// Whether capsule `c` reaches into one of the primitives named `others`.
bool touches(const Subject& s, const Primitive& c, const std::vector<std::string>& others) {
  for (int i = 0; i <= 40; ++i) {
    const Eigen::Vector3d x = c.a + (c.b - c.a) * (i / 40.0);
    for (const Primitive& p : s.primitives)
      for (const std::string& o : others)
        if (p.part == o) {
          // A point of c's surface towards p's centre.
          const Eigen::Vector3d towards =
              (p.type == Primitive::Type::Capsule ? 0.5 * (p.a + p.b) : p.centre) - x;
          if (towards.norm() > 1e-9 && p.contains(x + 0.98 * c.radius * towards.normalized()))
            return true;
        }
  }
  return false;
}

// Distance between segments a0-a1 and b0-b1 (sampled finely enough here).
double segmentDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                       const Eigen::Vector3d& b0, const Eigen::Vector3d& b1) {
  double best = 1e9;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j)
      best = std::min(best, ((a0 + (a1 - a0) * (i / 200.0)) - (b0 + (b1 - b0) * (j / 200.0))).norm());
  return best;
}

std::string capture(const std::string& preset_name, int poses, const std::string& name) {
  return test::writeTestCapture(SubjectKind::Human, preset_name, poses, name, 3, true);
}

}  // namespace

TEST(Presets, NamesAreListedAndHumanOnly) {
  const auto names = posePresetNames();
  for (const char* n : {"random", "rest", "hand_on_hip", "arms_raised", "arms_crossed",
                        "hands_on_hips", "arms_along_body"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  for (const char* n : {"arms_raised", "arms_crossed", "hands_on_hips", "arms_along_body"}) {
    PoseOptions po;
    po.preset = n;
    EXPECT_THROW(makeSubject(SubjectKind::Hand, po, 1), InputError) << n;
    EXPECT_THROW(makeSubject(SubjectKind::Quadruped, po, 1), InputError) << n;
  }
  PoseOptions po;
  po.preset = "arms_up";
  try {
    makeSubject(SubjectKind::Human, po, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("arms_raised"), std::string::npos) << e.what();
  }
}

TEST(Presets, SeedVariesThemByAFewDegrees) {
  for (const char* n : {"arms_raised", "arms_crossed", "hands_on_hips", "arms_along_body"}) {
    const Subject a = preset(n, 1), b = preset(n, 1), c = preset(n, 2);
    double same = 0, diff = 0;
    for (const auto& [k, p] : a.truth) {
      same = std::max(same, (p - b.truth.at(k)).norm());
      diff = std::max(diff, (p - c.truth.at(k)).norm());
    }
    EXPECT_EQ(same, 0.0) << n;
    EXPECT_GT(diff, 0.003) << n;  // a few degrees at the end of a limb: centimetres
    EXPECT_LT(diff, 0.10) << n;
    // With the turn, the heights stay and the horizontal positions turn.
    const Subject t = preset(n, 1, true);
    EXPECT_NEAR(t.truth.at("head").z(), a.truth.at("head").z(), 1e-9) << n;
  }
}

TEST(Presets, ArmsRaisedIsAnX) {
  for (unsigned seed : {1u, 2u, 3u}) {
    for (const bool turn : {false, true}) {
      const Subject s = preset("arms_raised", seed, turn);
      const auto& t = s.truth;
      // Both hands above the top of the head, on either side of it.
      EXPECT_GT(t.at("hand_l").z(), t.at("head").z() + 0.15);
      EXPECT_GT(t.at("hand_r").z(), t.at("head").z() + 0.15);
      const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
      auto horiz = [&](const Eigen::Vector3d& v) { return v - v.dot(up) * up; };
      EXPECT_GT(horiz(t.at("hand_l") - t.at("hand_r")).norm(), 0.6);
      EXPECT_GT(horiz(t.at("foot_l") - t.at("foot_r")).norm(), 0.5);  // legs apart
      if (!turn) {
        EXPECT_GT(t.at("hand_l").x(), 0.25);  // the left arm to the left (+x)
        EXPECT_LT(t.at("hand_r").x(), -0.25);
        EXPECT_GT(t.at("foot_l").x(), 0.2);
        EXPECT_LT(t.at("foot_r").x(), -0.2);
      }
      for (const auto& [k, p] : t) EXPECT_TRUE(s.contains(p - 0.01 * (p - t.at("pelvis")).normalized())) << k;
    }
  }
}

TEST(Presets, ArmsCrossedInFrontOfTheChest) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Subject s = preset("arms_crossed", seed);
    const auto& t = s.truth;
    // Each hand on the other side of the body (the left is +x), in front
    // of the chest (the subject faces -y, the chest's front is y = -0.11),
    // between the pelvis and the neck.
    EXPECT_LT(t.at("hand_l").x(), -0.1);
    EXPECT_GT(t.at("hand_r").x(), 0.1);
    for (const char* h : {"hand_l", "hand_r"}) {
      EXPECT_LT(t.at(h).y(), -0.12) << h;
      EXPECT_GT(t.at(h).z(), t.at("pelvis").z() + 0.15) << h;
      EXPECT_LT(t.at(h).z(), t.at("neck").z()) << h;
    }
    // The forearms cross: seen from the front, each runs from its own side
    // to the other, and they meet in front of the chest without running
    // through each other.
    const Primitive& fl = part(s, "forearm_l");
    const Primitive& fr = part(s, "forearm_r");
    EXPECT_GT(fl.a.x(), 0.05);
    EXPECT_LT(fl.b.x(), -0.05);
    EXPECT_LT(fr.a.x(), -0.05);
    EXPECT_GT(fr.b.x(), 0.05);
    const double d = segmentDistance(fl.a, fl.b, fr.a, fr.b);
    EXPECT_LT(d, fl.radius + fr.radius + 0.02);
    EXPECT_GT(d, 0.5 * (fl.radius + fr.radius));
    for (const Primitive* f : {&fl, &fr}) {
      const Eigen::Vector3d mid = 0.5 * (f->a + f->b);
      EXPECT_LT(mid.y(), -0.14) << f->part;
      EXPECT_FALSE(part(s, "torso").contains(mid)) << f->part;
    }
  }
}

TEST(Presets, HandsOnHipsTouchBothHips) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Subject s = preset("hands_on_hips", seed);
    const auto& t = s.truth;
    for (const char* side : {"l", "r"}) {
      const std::string h = std::string("hand_") + side;
      const double sx = side[0] == 'l' ? 1.0 : -1.0;
      EXPECT_NEAR(t.at(h).z(), t.at("pelvis").z(), 0.12) << h;
      EXPECT_GT(sx * t.at(h).x(), 0.12) << h;
      EXPECT_LT(sx * t.at(h).x(), 0.30) << h;
      EXPECT_TRUE(touches(s, part(s, h), {"pelvis", "torso"})) << h;
      // The elbow out to the side, away from the body: a loop through the arm.
      EXPECT_GT(sx * part(s, "forearm_" + std::string(side)).a.x(), 0.3) << h;
    }
  }
  // The hull: one piece with two tunnels (one per arm).
  const std::string dir = capture("hands_on_hips", 1, "hips");
  carve::Capture cap = carve::readCapture(dir);
  const carve::Hull h = carve::carveFrame(cap, 0, 64);
  EXPECT_FALSE(h.touchesBorder());
  ASSERT_EQ(carve::components(h, [](const cv::Vec3d&) { return true; }).sizes.size(), 1u);
  EXPECT_GE(1 - carve::euler(h), 2);
}

TEST(Presets, ArmsAlongBodyHangDownAgainstTheTorso) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Subject s = preset("arms_along_body", seed);
    const auto& t = s.truth;
    for (const char* side : {"l", "r"}) {
      const std::string h = std::string("hand_") + side;
      const double sx = side[0] == 'l' ? 1.0 : -1.0;
      // Below the pelvis, close beside the body, on its own side.
      EXPECT_LT(t.at(h).z(), t.at("pelvis").z() - 0.1) << h;
      EXPECT_GT(sx * t.at(h).x(), 0.12) << h;
      EXPECT_LT(sx * t.at(h).x(), 0.30) << h;
      EXPECT_NEAR(t.at(h).y(), 0.0, 0.08) << h;
      // Straight down: the hand under the shoulder.
      const Primitive& up = part(s, "upper_arm_" + std::string(side));
      const Eigen::Vector3d arm = t.at(h) - up.a;
      EXPECT_GT(-arm.z() / arm.norm(), std::cos(10.0 * 3.14159265358979 / 180.0)) << h;
      EXPECT_TRUE(touches(s, up, {"torso"})) << h;
    }
  }
}

TEST(Presets, CapturesContainTheTruth) {
  for (const char* n : {"arms_raised", "arms_crossed", "hands_on_hips", "arms_along_body"}) {
    SCOPED_TRACE(n);
    const std::string dir = capture(n, 2, n);
    carve::Capture cap = carve::readCapture(dir);
    for (int f = 0; f < 2; ++f) {
      const carve::Hull h = carve::carveFrame(cap, f, 64);
      EXPECT_FALSE(h.touchesBorder()) << "frame " << f;
      PoseOptions po;
      po.preset = n;
      const Subject s = makeSubject(SubjectKind::Human, po, frameSeed(3, f));
      for (const auto& [k, p] : s.truth)
        EXPECT_TRUE(h.nearOccupied(cv::Vec3d(p.x(), p.y(), p.z()))) << k << " frame " << f;
    }
  }
  // That arms_raised keeps its five limbs apart in the hull: Capture.LimbsOfTheVisualHullAreApart.
}
