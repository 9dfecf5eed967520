// BVH reading and forward kinematics: a two-joint file computed by hand,
// the errors of broken files, and the real Mixamo file when present.
#include "topopose/common/error.h"
#include "topopose/io/bvh_io.h"
#include "topopose/synth/bvh_pose.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace topopose;

namespace {

const char* kTwoJoints =
    "HIERARCHY\n"                                                           // 1
    "ROOT A\n"                                                              // 2
    "{\n"                                                                   // 3
    "  OFFSET 0 0 0\n"                                                      // 4
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "  JOINT B\n"                                                           // 6
    "  {\n"                                                                 // 7
    "    OFFSET 0 10 0\n"                                                   // 8
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"                        // 9
    "    End Site\n"                                                        // 10
    "    {\n"                                                               // 11
    "      OFFSET 5 0 0\n"                                                  // 12
    "    }\n"                                                               // 13
    "  }\n"                                                                 // 14
    "}\n"                                                                   // 15
    "MOTION\n"                                                              // 16
    "Frames: 3\n"                                                           // 17
    "Frame Time: 0.04\n"                                                    // 18
    "1 2 3 0 0 0 0 0 0\n"                                                   // 19
    "1 2 3 90 90 0 0 0 0\n"                                                 // 20
    "1 2 3 90 0 0 0 0 90\n";                                                // 21

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

std::string errorOf(const std::string& text) {
  try {
    io::parseBvh(text, "test.bvh");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-9) << a.transpose() << " vs " << b.transpose();
}

}  // namespace

TEST(Bvh, ParsesTheHierarchyAndMotion) {
  const io::Bvh b = io::parseBvh(kTwoJoints, "two.bvh");
  ASSERT_EQ(b.joints.size(), 3u);
  EXPECT_EQ(b.joints[0].name, "A");
  EXPECT_EQ(b.joints[1].name, "B");
  EXPECT_EQ(b.joints[2].name, "B_end");
  EXPECT_TRUE(b.joints[2].end_site);
  EXPECT_EQ(b.joints[0].parent, -1);
  EXPECT_EQ(b.joints[1].parent, 0);
  EXPECT_EQ(b.joints[2].parent, 1);
  EXPECT_EQ(b.joints[1].channel_offset, 6);
  EXPECT_EQ(b.joints[1].channels, (std::vector<std::string>{"Zrotation", "Xrotation", "Yrotation"}));
  EXPECT_EQ(b.frame_count, 3);
  EXPECT_DOUBLE_EQ(b.frame_time, 0.04);
  ASSERT_EQ(b.motion.rows(), 3);
  ASSERT_EQ(b.motion.cols(), 9);
  EXPECT_EQ(b.motion(1, 4), 90);
  EXPECT_EQ(b.find("B"), 1);
  EXPECT_EQ(b.find("C"), -1);
}

TEST(Bvh, ForwardKinematicsMatchesHandComputation) {
  const io::Bvh b = io::parseBvh(kTwoJoints, "two.bvh");
  // Rest pose: offsets only.
  auto p = synth::bvhJointPositions(b, -1);
  expectNear(p[1], {0, 10, 0});
  expectNear(p[2], {5, 10, 0});
  // Frame 0: translated root, no rotation.
  p = synth::bvhJointPositions(b, 0);
  expectNear(p[0], {1, 2, 3});
  expectNear(p[1], {1, 12, 3});
  expectNear(p[2], {6, 12, 3});
  // Frame 1: root R = Rz(90) Rx(90) (file order): Rx takes (0,10,0) to (0,0,10),
  // Rz keeps it; the end offset (5,0,0): Rx keeps it, Rz takes it to (0,5,0).
  p = synth::bvhJointPositions(b, 1);
  expectNear(p[1], {1, 2, 13});
  expectNear(p[2], {1, 7, 13});
  // Frame 2: root Rz(90): B = (1,2,3) + (-10,0,0); B's Ry(90) takes (5,0,0)
  // to (0,0,-5), which Rz(90) keeps.
  p = synth::bvhJointPositions(b, 2);
  expectNear(p[1], {-9, 2, 3});
  expectNear(p[2], {-9, 2, -2});
  EXPECT_THROW(synth::bvhJointPositions(b, 3), std::out_of_range);
}

TEST(Bvh, ErrorsNameTheFault) {
  const std::string missing = "/nonexistent/folder/walk.bvh";
  try {
    io::readBvh(missing);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string text = kTwoJoints;
  // Truncated hierarchy.
  std::string e = errorOf(text.substr(0, text.find("    End Site")));
  EXPECT_NE(e.find("test.bvh"), std::string::npos) << e;
  EXPECT_NE(e.find("end of file"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // Wrong channel count: 3 announced, 2 given.
  e = errorOf(replaced(text, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation"));
  EXPECT_NE(e.find("line 10"), std::string::npos) << e;
  EXPECT_NE(e.find("CHANNELS 3"), std::string::npos) << e;
  EXPECT_NE(e.find("\"B\""), std::string::npos) << e;
  // A motion line with too few values.
  e = errorOf(replaced(text, "1 2 3 90 90 0 0 0 0", "1 2 3 90 90 0 0 0"));
  EXPECT_NE(e.find("line 20"), std::string::npos) << e;
  EXPECT_NE(e.find("8 values, expected 9"), std::string::npos) << e;
  // Fewer motion lines than Frames.
  e = errorOf(replaced(text, "Frames: 3", "Frames: 5"));
  EXPECT_NE(e.find("found 3"), std::string::npos) << e;
  // More.
  e = errorOf(replaced(text, "Frames: 3", "Frames: 2"));
  EXPECT_NE(e.find("line 21"), std::string::npos) << e;
  // Not a number.
  e = errorOf(replaced(text, "OFFSET 0 10 0", "OFFSET 0 ten 0"));
  EXPECT_NE(e.find("line 8"), std::string::npos) << e;
  EXPECT_NE(e.find("\"ten\""), std::string::npos) << e;
  // Unknown channel, missing HIERARCHY.
  e = errorOf(replaced(text, "Xrotation Yrotation\n  JOINT", "Xrotation Wrotation\n  JOINT"));
  EXPECT_NE(e.find("line 5"), std::string::npos) << e;
  e = errorOf(replaced(text, "HIERARCHY", "HIERARCHX"));
  EXPECT_NE(e.find("HIERARCHY"), std::string::npos) << e;
}

TEST(Bvh, TwoJointSubjectNeedsNamedParts) {
  const io::Bvh b = io::parseBvh(kTwoJoints, "two.bvh");
  EXPECT_THROW(synth::subjectsFromBvh(synth::SubjectKind::Human, b, 0), InputError);
  EXPECT_THROW(synth::subjectsFromBvh(synth::SubjectKind::Quadruped, b, 0), InputError);
}

TEST(BvhRealData, MixamoFingersFile) {
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/mixamo_fingers.bvh");
  const io::Bvh b = io::readBvh(test::sharedData("bvh/mixamo_fingers.bvh"));
  EXPECT_EQ(b.frame_count, 69);
  EXPECT_EQ(b.motion.rows(), 69);
  EXPECT_GT(b.joints.size(), 50u);
  int channels = 0;
  for (const auto& j : b.joints) channels += static_cast<int>(j.channels.size());
  EXPECT_EQ(b.motion.cols(), channels);
  for (const char* n : {"mixamorig:Hips", "mixamorig:Head", "mixamorig:LeftHandIndex1",
                        "mixamorig:RightHandThumb3", "mixamorig:LeftToeBase"})
    EXPECT_GE(b.find(n), 0) << n;

  // A plausible human: 1.5 - 2.0 m from the feet to the top of the head
  // (the file is in centimetres, Y up).
  const auto subjects = synth::subjectsFromBvh(synth::SubjectKind::Human, b, 0);
  ASSERT_EQ(subjects.size(), 69u);
  for (std::size_t f = 0; f < subjects.size(); f += 17) {
    const auto& t = subjects[f].truth;
    const double floor = std::min(t.at("foot_l").z(), t.at("foot_r").z());
    EXPECT_GT(t.at("head").z() - floor, 1.5) << "frame " << f;
    EXPECT_LT(t.at("head").z() - floor, 2.0) << "frame " << f;
    if (f == 0) {
      EXPECT_GT(t.at("hand_l").x(), t.at("hand_r").x());  // facing -y: left is +x
    }
    EXPECT_GT(t.at("neck").z(), t.at("pelvis").z());
    EXPECT_TRUE(subjects[f].contains(t.at("pelvis")));
    EXPECT_TRUE(subjects[f].contains(t.at("neck")));
  }
  const auto limited = synth::subjectsFromBvh(synth::SubjectKind::Human, b, 5);
  EXPECT_EQ(limited.size(), 5u);

  for (const std::string side : {"right", "left"}) {
    const auto hands = synth::subjectsFromBvh(synth::SubjectKind::Hand, b, 3, side);
    ASSERT_EQ(hands.size(), 3u);
    for (const auto& h : hands) {
      for (const char* n : {"palm", "thumb", "index", "middle", "ring", "little", "forearm"})
        ASSERT_TRUE(h.truth.count(n)) << n;
      EXPECT_TRUE(h.contains(h.truth.at("palm"))) << side;
      // The hand frame: fingers up, the thumb side +x for a right hand, -x for a left one.
      EXPECT_GT(h.truth.at("middle").z(), 0.05) << side;
      const double dx = h.truth.at("index").x() - h.truth.at("little").x();
      EXPECT_GT(side == "right" ? dx : -dx, 0.0) << side;
    }
  }
}
