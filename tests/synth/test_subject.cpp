// The built-in subjects: truth names and where the truth lies (tips on the
// surface, junctions inside), determinism, and that they fit their volume.
#include "topopose/common/error.h"
#include "topopose/synth/capture.h"
#include "topopose/synth/subject.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

using namespace topopose::synth;

namespace {

const std::set<std::string> kJunctions = {"neck", "pelvis", "palm", "shoulders", "hips"};

// True when a small sphere of radius r around p has points inside and
// outside the subject: p is on its surface (to within r).
bool onSurface(const Subject& s, const Eigen::Vector3d& p, double r) {
  bool in = false, out = false;
  for (int i = 0; i < 26; ++i) {
    const Eigen::Vector3d d((i % 3) - 1.0, ((i / 3) % 3) - 1.0, (i / 9) - 1.0);
    if (d.isZero()) continue;
    const bool c = s.contains(p + r * d.normalized());
    in |= c;
    out |= !c;
  }
  return in && out;
}

struct Case {
  SubjectKind kind;
  std::string preset, side;
};

std::vector<Case> allCases() {
  return {{SubjectKind::Human, "rest", "right"},      {SubjectKind::Human, "random", "right"},
          {SubjectKind::Human, "hand_on_hip", "right"}, {SubjectKind::Hand, "rest", "right"},
          {SubjectKind::Hand, "random", "right"},     {SubjectKind::Hand, "random", "left"},
          {SubjectKind::Quadruped, "rest", "right"},  {SubjectKind::Quadruped, "random", "right"}};
}

}  // namespace

TEST(Subject, KindNames) {
  EXPECT_EQ(subjectKindFromString("human"), SubjectKind::Human);
  EXPECT_EQ(subjectKindFromString("hand"), SubjectKind::Hand);
  EXPECT_EQ(subjectKindFromString("quadruped"), SubjectKind::Quadruped);
  EXPECT_FALSE(subjectKindFromString("Human").has_value());
  EXPECT_FALSE(subjectKindFromString("dog").has_value());
  EXPECT_STREQ(toString(SubjectKind::Quadruped), "quadruped");
}

TEST(Subject, TruthHasTheModelPartsTipsOnTheSurfaceJunctionsInside) {
  for (const Case& c : allCases()) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      PoseOptions po;
      po.preset = c.preset;
      po.side = c.side;
      const Subject s = makeSubject(c.kind, po, seed);
      SCOPED_TRACE(std::string(toString(c.kind)) + " " + c.preset + " " + c.side + " seed " +
                   std::to_string(seed));
      std::set<std::string> names;
      for (const auto& [n, p] : s.truth) names.insert(n);
      const auto want = truthPartNames(c.kind);
      EXPECT_EQ(names, std::set<std::string>(want.begin(), want.end()));
      for (const auto& [n, p] : s.truth) {
        if (n == "forearm") continue;  // on the volume boundary, checked below
        if (kJunctions.count(n)) {
          EXPECT_TRUE(s.contains(p)) << n << " should be inside";
        } else {
          EXPECT_TRUE(onSurface(s, p, 1e-3)) << n << " should be on the surface";
        }
      }
    }
  }
}

TEST(Subject, SubjectsFitTheirVolumeAndTheHandForearmLeavesIt) {
  for (const Case& c : allCases()) {
    for (unsigned seed = 1; seed <= 10; ++seed) {
      PoseOptions po;
      po.preset = c.preset;
      po.side = c.side;
      const Subject s = makeSubject(c.kind, po, seed);
      const Eigen::AlignedBox3d vol = defaultVolume(c.kind);
      const double margin = 0.02 * (vol.max() - vol.min()).maxCoeff();
      for (const Primitive& p : s.primitives) {
        const Eigen::AlignedBox3d b = p.bounds();
        if (p.part == "forearm") {
          EXPECT_LT(b.min().z(), vol.min().z() - 0.1);  // leaves through the bottom
          EXPECT_GT(b.max().z(), vol.min().z());
          continue;
        }
        EXPECT_TRUE(((b.min() - vol.min()).array() > margin).all())
            << toString(c.kind) << " " << c.preset << " " << p.part;
        EXPECT_TRUE(((vol.max() - b.max()).array() > margin).all())
            << toString(c.kind) << " " << c.preset << " " << p.part;
      }
      if (c.kind == SubjectKind::Hand) {
        EXPECT_NEAR(s.truth.at("forearm").z(), vol.min().z(), 1e-12);
        EXPECT_TRUE(s.contains(s.truth.at("forearm") + Eigen::Vector3d(0, 0, 1e-3)));
      }
    }
  }
}

TEST(Subject, HumanIsAboutOneSeventyFiveTallAndFacesMinusY) {
  PoseOptions po;
  po.preset = "rest";
  const Subject s = makeSubject(SubjectKind::Human, po, 1);
  const double height = s.truth.at("head").z() - s.bounds().min().z();
  EXPECT_NEAR(height, 1.75, 0.04);
  EXPECT_GT(s.truth.at("hand_l").x(), 0.3);  // the subject's left is +x
  EXPECT_LT(s.truth.at("hand_r").x(), -0.3);
  EXPECT_LT(s.truth.at("foot_l").y(), -0.1);  // toes forward (-y)
  EXPECT_GT(s.truth.at("head").z(), s.truth.at("neck").z());
  EXPECT_GT(s.truth.at("neck").z(), s.truth.at("pelvis").z());
}

TEST(Subject, HandChiralityThumbSideAndPalmSide) {
  PoseOptions po;
  po.preset = "rest";
  const Subject r = makeSubject(SubjectKind::Hand, po, 1);
  po.side = "left";
  const Subject l = makeSubject(SubjectKind::Hand, po, 1);
  EXPECT_GT(r.truth.at("thumb").x(), r.truth.at("little").x());
  EXPECT_LT(l.truth.at("thumb").x(), l.truth.at("little").x());
  EXPECT_NEAR(l.truth.at("index").x(), -r.truth.at("index").x(), 1e-12);
  // Flexed fingers curl towards the palm side (-y).
  po.side = "right";
  po.preset = "random";
  po.flexion_min = po.flexion_max = 0.6;
  po.random_turn = false;
  const Subject f = makeSubject(SubjectKind::Hand, po, 3);
  for (const char* n : {"index", "middle", "ring", "little"}) EXPECT_LT(f.truth.at(n).y(), -0.02) << n;
}

TEST(Subject, SameSeedSameSubjectOtherSeedOtherPose) {
  for (SubjectKind k : {SubjectKind::Human, SubjectKind::Hand, SubjectKind::Quadruped}) {
    const Subject a = makeSubject(k, PoseOptions{}, 11), b = makeSubject(k, PoseOptions{}, 11),
                  c = makeSubject(k, PoseOptions{}, 12);
    ASSERT_EQ(a.primitives.size(), b.primitives.size());
    for (const auto& [n, p] : a.truth) {
      EXPECT_EQ(p, b.truth.at(n));
    }
    double diff = 0;
    for (const auto& [n, p] : a.truth) diff = std::max(diff, (p - c.truth.at(n)).norm());
    EXPECT_GT(diff, 0.01) << toString(k);
  }
}

TEST(Subject, HandOnHipTouchesTheHip) {
  PoseOptions po;
  po.preset = "hand_on_hip";
  po.random_turn = false;
  const Subject s = makeSubject(SubjectKind::Human, po, 1);
  // The left hand's capsule overlaps the pelvis or torso.
  const Primitive* hand = nullptr;
  for (const Primitive& p : s.primitives)
    if (p.part == "hand_l") hand = &p;
  ASSERT_NE(hand, nullptr);
  bool touches = false;
  for (int i = 0; i <= 20 && !touches; ++i) {
    const Eigen::Vector3d x = hand->a + (hand->b - hand->a) * (i / 20.0);
    for (const Primitive& p : s.primitives)
      if ((p.part == "pelvis" || p.part == "torso") && p.contains(x + Eigen::Vector3d(-0.034, 0, 0)))
        touches = true;
  }
  EXPECT_TRUE(touches);
}

TEST(Subject, BadPresetsAreRefused) {
  PoseOptions po;
  po.preset = "dance";
  EXPECT_THROW(makeSubject(SubjectKind::Human, po, 1), topopose::InputError);
  po.preset = "hand_on_hip";
  EXPECT_THROW(makeSubject(SubjectKind::Hand, po, 1), topopose::InputError);
  po.preset = "rest";
  po.side = "middle";
  EXPECT_THROW(makeSubject(SubjectKind::Hand, po, 1), topopose::InputError);
}

namespace {
const Primitive& primitive(const Subject& s, const std::string& part) {
  for (const Primitive& p : s.primitives)
    if (p.part == part) return p;
  throw std::out_of_range(part);
}
}  // namespace

// --spread 0: the fingers side by side, their proximal phalanges touching;
// --tilt: the same hand turned about the wrist, the forearm within the cone.
TEST(Subject, HandFingersCloseTogetherAndTheHandTilts) {
  PoseOptions po;
  po.random_turn = false;
  const Subject open = makeSubject(SubjectKind::Hand, po, 5);
  po.spread_min = po.spread_max = 0;
  const Subject closed = makeSubject(SubjectKind::Hand, po, 5);
  const char* fingers[4] = {"index", "middle", "ring", "little"};
  for (int f = 0; f + 1 < 4; ++f) {
    const Primitive& a = primitive(closed, std::string(fingers[f]) + "_1");
    const Primitive& b = primitive(closed, std::string(fingers[f + 1]) + "_1");
    EXPECT_LE((a.a - b.a).norm(), a.radius + b.radius + 1e-4) << fingers[f] << " touches its neighbour";
    const Primitive& c = primitive(open, std::string(fingers[f]) + "_1");
    const Primitive& d = primitive(open, std::string(fingers[f + 1]) + "_1");
    EXPECT_GT((c.a - d.a).norm(), c.radius + d.radius) << "open fingers stand apart";
  }
  EXPECT_LT((closed.truth.at("index") - closed.truth.at("little")).norm(),
            0.75 * (open.truth.at("index") - open.truth.at("little")).norm());

  po.spread_min = po.spread_max = 1;
  po.tilt_max = 80;
  double largest = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    po.tilt_max = 0;
    const Subject upright = makeSubject(SubjectKind::Hand, po, seed);
    po.tilt_max = 80;
    const Subject tilted = makeSubject(SubjectKind::Hand, po, seed);
    // A rigid turn: the distances between the hand's points are kept.
    for (const char* a : fingers)
      for (const char* b : {"thumb", "palm"})
        EXPECT_NEAR((tilted.truth.at(a) - tilted.truth.at(b)).norm(),
                    (upright.truth.at(a) - upright.truth.at(b)).norm(), 1e-9);
    const Primitive& arm = primitive(tilted, "forearm");
    const double angle = std::acos((arm.a - arm.b).normalized().dot(-Eigen::Vector3d::UnitZ())) * 180 / M_PI;
    EXPECT_LE(angle, 80 + 1e-6);
    largest = std::max(largest, angle);
  }
  EXPECT_GT(largest, 40) << "twelve draws in 0..80 degrees reach beyond 40";

  // A capture refuses what it cannot make: a tilt past the horizontal (the
  // forearm must leave through the volume's bottom or sides), a range out of
  // order, hand options on another subject.
  CaptureOptions c;
  c.kind = SubjectKind::Hand;
  c.progress = false;
  c.tilt_max = 100;
  EXPECT_THROW(writeCapture(c, "unused"), topopose::InputError);
  c.tilt_max = 0;
  c.spread_min = 0.8;
  c.spread_max = 0.2;
  EXPECT_THROW(writeCapture(c, "unused"), topopose::InputError);
  c.spread_min = 0;
  c.kind = SubjectKind::Human;
  EXPECT_THROW(writeCapture(c, "unused"), topopose::InputError);
}
