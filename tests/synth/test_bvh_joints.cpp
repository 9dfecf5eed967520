// Which joints of a BVH skeleton play the roles topopose needs: the alias
// table (CMU, Mixamo, Hand_L / hand.L names), joint map files and their
// errors, and the frames kept by a frame step.
#include "topopose/common/error.h"
#include "topopose/io/bvh_io.h"
#include "topopose/synth/bvh_pose.h"
#include "topopose/synth/capture.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

using namespace topopose;
using namespace topopose::synth;

namespace {

// Names of the joints of the small humanoid below, by role.
struct Names {
  std::string pelvis = "Hips", neck = "Neck", head = "Head", hand_l = "LeftHand",
              hand_r = "RightHand", foot_l = "LeftFoot", foot_r = "RightFoot";
};

// A 1.7 m humanoid, Y up, metres, facing +z (so its left is +x). Frame f:
// the root at x = f, height 0.95 + 0.01 f (a frame is known by its pelvis
// height once centred), no rotation.
std::string humanoid(const Names& n, int frames = 10) {
  const std::string rot = "CHANNELS 3 Zrotation Xrotation Yrotation\n";
  auto end = [](const char* off) { return std::string("End Site { OFFSET ") + off + " }\n"; };
  std::string s = "HIERARCHY\nROOT " + n.pelvis + "\n{\nOFFSET 0 0 0\n" +
                  "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  s += "JOINT Spine\n{\nOFFSET 0 0.25 0\n" + rot;
  s += "JOINT " + n.neck + "\n{\nOFFSET 0 0.22 0\n" + rot;
  s += "JOINT " + n.head + "\n{\nOFFSET 0 0.1 0\n" + rot + end("0 0.2 0") + "}\n}\n";
  for (int side = 0; side < 2; ++side) {
    const std::string sx = side == 0 ? "" : "-";
    const std::string& hand = side == 0 ? n.hand_l : n.hand_r;
    s += std::string("JOINT UpperArm") + (side == 0 ? "Links" : "Rechts") + "\n{\nOFFSET " + sx +
         "0.18 0.2 0\n" + rot;
    s += "JOINT " + hand + "\n{\nOFFSET " + sx + "0.5 0 0\n" + rot + end((sx + "0.12 0 0").c_str()) +
         "}\n}\n";
  }
  s += "}\n";  // Spine
  for (int side = 0; side < 2; ++side) {
    const std::string sx = side == 0 ? "" : "-";
    const std::string& foot = side == 0 ? n.foot_l : n.foot_r;
    s += std::string("JOINT Leg") + (side == 0 ? "Links" : "Rechts") + "\n{\nOFFSET " + sx +
         "0.1 -0.05 0\n" + rot;
    s += "JOINT " + foot + "\n{\nOFFSET 0 -0.82 0\n" + rot + end("0 -0.03 0.15") + "}\n}\n";
  }
  s += "}\nMOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.1\n";
  for (int f = 0; f < frames; ++f) {
    s += std::to_string(f) + " " + std::to_string(0.95 + 0.01 * f) + " 0 0 0 0";
    for (int j = 0; j < 11; ++j) s += " 0 0 0";
    s += "\n";
  }
  return s;
}

std::string nameOf(const io::Bvh& b, int j) {
  return j < 0 ? "(none)" : b.joints[static_cast<std::size_t>(j)].name;
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(BvhJoints, AliasesIgnoreCasePrefixesAndSeparators) {
  struct Case {
    Names n;
    const char* rig;
  };
  std::vector<Case> cases;
  cases.push_back({Names{}, "Mixamo-like"});
  Names cmu;  // CMU: lhand / rhand, LeftAnkle; the neck of its ASF files
  cmu.hand_l = "lhand";
  cmu.hand_r = "rhand";
  cmu.foot_l = "LeftAnkle";
  cmu.foot_r = "RightAnkle";
  cmu.neck = "upperneck";
  cases.push_back({cmu, "CMU"});
  Names blender;  // Blender: hand.L, foot.R
  blender.pelvis = "pelvis";
  blender.hand_l = "hand.L";
  blender.hand_r = "hand.R";
  blender.foot_l = "foot.L";
  blender.foot_r = "foot.R";
  blender.head = "head";
  cases.push_back({blender, "Blender"});
  Names underscore;  // Hand_L, a namespace prefix
  underscore.pelvis = "rig:Pelvis";
  underscore.neck = "rig:NECK";
  underscore.head = "rig:HEAD";
  underscore.hand_l = "rig:Hand_L";
  underscore.hand_r = "rig:Hand_R";
  underscore.foot_l = "rig:Foot_L";
  underscore.foot_r = "rig:Foot_R";
  cases.push_back({underscore, "Hand_L"});
  Names biped;  // 3ds Max Biped
  biped.pelvis = "Bip01_Pelvis";
  biped.neck = "Bip01_Neck";
  biped.head = "Bip01_Head";
  biped.hand_l = "Bip01_L_Hand";
  biped.hand_r = "Bip01_R_Hand";
  biped.foot_l = "Bip01_L_Foot";
  biped.foot_r = "Bip01_R_Foot";
  cases.push_back({biped, "Biped"});
  for (const Case& c : cases) {
    const io::Bvh b = io::parseBvh(humanoid(c.n), c.rig);
    const auto roles = findBvhJoints(b);
    EXPECT_EQ(nameOf(b, roles.at("pelvis")), c.n.pelvis) << c.rig;
    EXPECT_EQ(nameOf(b, roles.at("neck")), c.n.neck) << c.rig;
    EXPECT_EQ(nameOf(b, roles.at("head")), c.n.head) << c.rig;
    EXPECT_EQ(nameOf(b, roles.at("hand_l")), c.n.hand_l) << c.rig;
    EXPECT_EQ(nameOf(b, roles.at("hand_r")), c.n.hand_r) << c.rig;
    EXPECT_EQ(nameOf(b, roles.at("foot_l")), c.n.foot_l) << c.rig;
    EXPECT_EQ(nameOf(b, roles.at("foot_r")), c.n.foot_r) << c.rig;
    // The truth: extremities at the end sites, the left hand on +x.
    const auto s = subjectsFromBvh(SubjectKind::Human, b, 1);
    ASSERT_EQ(s.size(), 1u);
    const auto& t = s[0].truth;
    EXPECT_NEAR(t.at("hand_l").x(), 0.18 + 0.5 + 0.12, 1e-9) << c.rig;
    EXPECT_NEAR(t.at("hand_r").x(), -0.8, 1e-9) << c.rig;
    EXPECT_NEAR(t.at("head").z(), 0.95 + 0.25 + 0.22 + 0.1 + 0.2, 1e-9) << c.rig;
    EXPECT_NEAR(t.at("foot_l").z(), 0.95 - 0.05 - 0.82 - 0.03, 1e-9) << c.rig;
    EXPECT_NEAR(t.at("foot_l").y(), -0.15, 1e-9) << c.rig;  // BVH +z is world -y
  }
}

TEST(BvhJoints, UnknownNamesAskForAJointMap) {
  Names n;
  n.hand_l = "LinkeHand";  // "hand" without a left/right mark the rule knows
  const io::Bvh b = io::parseBvh(humanoid(n), "german.bvh");
  const std::string e = errorOf([&] { findBvhJoints(b); });
  EXPECT_NE(e.find("left hand"), std::string::npos) << e;
  EXPECT_NE(e.find("hand_l"), std::string::npos) << e;
  EXPECT_NE(e.find("LeftHand"), std::string::npos) << e;  // the aliases it tried
  EXPECT_NE(e.find("--joint-map"), std::string::npos) << e;
}

TEST(BvhJoints, JointMapFileNamesTheJoints) {
  const std::string dir = test::scratchDir("map");
  Names n;
  n.pelvis = "Becken";
  n.neck = "Hals";
  n.head = "Kopf";
  n.hand_l = "LinkeHand";
  n.hand_r = "RechteHand";
  n.foot_l = "LinkerFuss";
  n.foot_r = "RechterFuss";
  const std::string bvh = writeFile(dir, "german.bvh", humanoid(n));
  const std::string map = writeFile(
      dir, "joints.json",
      R"({"head": "Kopf", "neck": "Hals", "hand_l": "LinkeHand", "hand_r": "rechtehand",
          "foot_l": "LinkerFuss", "foot_r": "RechterFuss"})");
  const io::BvhJointMap jm = io::readBvhJointMap(map);
  EXPECT_EQ(jm.size(), 6u);
  const io::Bvh b = io::readBvh(bvh);
  const auto roles = findBvhJoints(b, jm, map);
  EXPECT_EQ(nameOf(b, roles.at("head")), "Kopf");
  EXPECT_EQ(nameOf(b, roles.at("hand_r")), "RechteHand");  // case-insensitive when unique
  EXPECT_EQ(nameOf(b, roles.at("pelvis")), "Becken");       // not in the map: the root
  // Through the capture writer.
  CaptureOptions o;
  o.bvh = bvh;
  o.joint_map = map;
  o.max_frames = 2;
  o.cameras = 3;
  o.width = o.height = 64;
  o.progress = false;
  writeCapture(o, dir + "/capture");
  EXPECT_TRUE(std::filesystem::exists(dir + "/capture/truth/1.json"));
  // Without the map the same file is refused.
  o.joint_map.clear();
  EXPECT_THROW(writeCapture(o, dir + "/capture2"), InputError);
}

TEST(BvhJoints, BadJointMapsGiveClearErrors) {
  const std::string dir = test::scratchDir("badmap");
  struct Case {
    const char* text;
    std::vector<const char*> want;
  };
  const std::vector<Case> cases = {
      {R"({"hand_left": "LHand"})", {"\"hand_left\"", "unknown role", "hand_l", "foot_r"}},
      {R"({"hand_l": 3})", {"\"hand_l\"", "joint", "string", "3"}},
      {R"({"hand_l": ""})", {"\"hand_l\"", "non-empty"}},
      {R"(["hand_l", "LHand"])", {"JSON object", "hand_l"}},
      {R"({"hand_l": "LHand",)", {"not valid JSON"}},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = writeFile(dir, "map" + std::to_string(k++) + ".json", c.text);
    const std::string e = errorOf([&] { io::readBvhJointMap(path); });
    EXPECT_NE(e.find(path), std::string::npos) << e;
    for (const char* w : c.want) EXPECT_NE(e.find(w), std::string::npos) << w << " in: " << e;
  }
  // A name the skeleton does not have: the file, the key, the joints there are.
  const io::Bvh b = io::parseBvh(humanoid(Names{}), "x.bvh");
  const std::string e =
      errorOf([&] { findBvhJoints(b, {{"hand_l", "LHand"}}, dir + "/joints.json"); });
  for (const char* w : {"joints.json", "\"hand_l\"", "\"LHand\"", "LeftHand", "Spine"})
    EXPECT_NE(e.find(w), std::string::npos) << w << " in: " << e;
  // A missing file.
  const std::string m = errorOf([&] { io::readBvhJointMap(dir + "/nope.json"); });
  EXPECT_NE(m.find("nope.json"), std::string::npos) << m;
  // A joint map without a BVH file.
  CaptureOptions o;
  o.joint_map = dir + "/map0.json";
  o.progress = false;
  EXPECT_THROW(writeCapture(o, dir + "/c"), InputError);
}

TEST(BvhJoints, FrameStepKeepsEveryKthFrame) {
  EXPECT_EQ(bvhKeptFrames(10, 1, 0), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(bvhKeptFrames(10, 3, 0), (std::vector<int>{0, 3, 6, 9}));
  EXPECT_EQ(bvhKeptFrames(10, 4, 2), (std::vector<int>{0, 4}));  // max counts kept frames
  EXPECT_EQ(bvhKeptFrames(10, 20, 0), (std::vector<int>{0}));
  EXPECT_THROW(bvhKeptFrames(10, 0, 0), InputError);
  const io::Bvh b = io::parseBvh(humanoid(Names{}, 10), "x.bvh");
  BvhPoseOptions o;
  o.frame_step = 3;
  const auto s = subjectsFromBvh(SubjectKind::Human, b, o);
  ASSERT_EQ(s.size(), 4u);
  for (std::size_t k = 0; k < s.size(); ++k) {
    // The pelvis height tells the file's frame; centring moved x = 3k to 0.
    EXPECT_NEAR(s[k].truth.at("pelvis").z(), 0.95 + 0.01 * 3.0 * static_cast<double>(k), 1e-9);
    EXPECT_NEAR(s[k].truth.at("pelvis").x(), 0.0, 1e-9);
    EXPECT_NEAR(s[k].truth.at("hand_l").x(), 0.8, 1e-9);
  }
  o.max_frames = 2;
  EXPECT_EQ(subjectsFromBvh(SubjectKind::Human, b, o).size(), 2u);
  o.centre = false;
  o.max_frames = 0;
  EXPECT_NEAR(subjectsFromBvh(SubjectKind::Human, b, o)[3].truth.at("pelvis").x(), 9.0, 1e-9);
}

TEST(BvhJointsRealData, CmuAndMixamoNamesResolve) {
  for (const char* clip : {"bvh/cmu_131_01.bvh", "bvh/cmu_131_02.bvh", "bvh/cmu_131_03.bvh"}) {
    TOPOPOSE_REQUIRE_SHARED_DATA(clip);
    const io::Bvh b = io::readBvh(test::sharedData(clip));
    const auto r = findBvhJoints(b);
    EXPECT_EQ(nameOf(b, r.at("head")), "Head") << clip;
    EXPECT_EQ(nameOf(b, r.at("neck")), "Neck") << clip;
    EXPECT_EQ(nameOf(b, r.at("pelvis")), "Hips") << clip;
    EXPECT_EQ(nameOf(b, r.at("hand_l")), "lhand") << clip;
    EXPECT_EQ(nameOf(b, r.at("hand_r")), "rhand") << clip;
    EXPECT_EQ(nameOf(b, r.at("foot_l")), "LeftAnkle") << clip;
    EXPECT_EQ(nameOf(b, r.at("foot_r")), "RightAnkle") << clip;
    // A standing person, 1.3 - 1.9 m to the head's end site, left and right
    // ends on their own side of the body.
    BvhPoseOptions o;
    o.frame_step = 120;
    const auto subjects = subjectsFromBvh(SubjectKind::Human, b, o);
    ASSERT_GE(subjects.size(), 8u) << clip;
    const auto& t = subjects[0].truth;
    const double floor = std::min(t.at("foot_l").z(), t.at("foot_r").z());
    EXPECT_GT(t.at("head").z() - floor, 1.3) << clip;
    EXPECT_LT(t.at("head").z() - floor, 1.9) << clip;
    EXPECT_GT(t.at("neck").z(), t.at("pelvis").z() + 0.25) << clip;
    EXPECT_LT(t.at("neck").z(), t.at("head").z() - 0.1) << clip;
    EXPECT_GT((t.at("hand_l") - t.at("hand_r")).norm(), 0.2) << clip;
    EXPECT_GT((t.at("foot_l") - t.at("foot_r")).norm(), 0.1) << clip;
  }
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/mixamo_fingers.bvh");
  const io::Bvh m = io::readBvh(test::sharedData("bvh/mixamo_fingers.bvh"));
  const auto r = findBvhJoints(m);
  EXPECT_EQ(nameOf(m, r.at("head")), "mixamorig:Head");
  EXPECT_EQ(nameOf(m, r.at("neck")), "mixamorig:Neck");
  EXPECT_EQ(nameOf(m, r.at("pelvis")), "mixamorig:Hips");
  EXPECT_EQ(nameOf(m, r.at("hand_l")), "mixamorig:LeftHand");
  EXPECT_EQ(nameOf(m, r.at("hand_r")), "mixamorig:RightHand");
  EXPECT_EQ(nameOf(m, r.at("foot_l")), "mixamorig:LeftFoot");
  EXPECT_EQ(nameOf(m, r.at("foot_r")), "mixamorig:RightFoot");
  // The head's truth is the end of the head top, above the head joint.
  const auto s = subjectsFromBvh(SubjectKind::Human, m, 1);
  EXPECT_GT(s[0].truth.at("head").z() - s[0].truth.at("neck").z(), 0.15);
  // A joint map for a Mixamo file may name the head top itself.
  const auto r2 = findBvhJoints(m, {{"head", "mixamorig:HeadTop_End"}}, "map.json");
  EXPECT_EQ(nameOf(m, r2.at("head")), "mixamorig:HeadTop_End");
}
