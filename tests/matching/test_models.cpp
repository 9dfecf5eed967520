// Model files: the built-in models load and follow FORMATS.md section 5;
// each kind of bad file is refused with a message that names it.
#include "test_support.h"

#include "topopose/common/error.h"
#include "topopose/io/model_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

using topopose::InputError;
using topopose::ModelTree;
using json = nlohmann::ordered_json;

namespace {

std::vector<std::string> dirs() { return {topopose::test::projectData("models")}; }

json goodModel() {
  return json::parse(R"({
    "name": "toy", "complete": true,
    "parts": ["hub", "up", "left", "right"],
    "edges": [{"a": "hub", "b": "up", "length": 1.0},
              {"a": "hub", "b": "left", "length": 2.0},
              {"a": "hub", "b": "right", "length": 2.0}],
    "coordinate_constraints": [{"part": "up", "of": "hub", "direction": "up"}],
    "between_constraints": [["left", "up", "right"]],
    "symmetric": [["left", "right"]],
    "facing": ["left", "right"]
  })");
}

// The message of the InputError that reading `j` throws ("" when none).
std::string refusal(const json& j) {
  try {
    topopose::io::modelFromJson(j, "toy.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expectMentions(const std::string& msg, std::initializer_list<const char*> words) {
  EXPECT_FALSE(msg.empty()) << "the bad model was accepted";
  EXPECT_NE(msg.find("toy.json"), std::string::npos) << msg;
  for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}

}  // namespace

TEST(ModelFiles, BuiltInModelsLoad) {
  const ModelTree human = topopose::io::readModel("human", dirs());
  EXPECT_EQ(human.parts.size(), 7u);
  for (const char* p : {"head", "neck", "pelvis", "hand_l", "hand_r", "foot_l", "foot_r"})
    EXPECT_GE(human.partIndex(p), 0) << p;
  EXPECT_TRUE(human.complete);
  // The up chain: head > neck > pelvis > each foot, each with a margin.
  ASSERT_EQ(human.coordinate_constraints.size(), 4u);
  for (const auto& c : human.coordinate_constraints) EXPECT_GT(c.margin, 0.0);
  for (const auto& e : human.edges) EXPECT_GT(e.thickness, 0.0);
  EXPECT_EQ(human.symmetric.size(), 2u);
  // The feet tell where the person faces.
  EXPECT_EQ(human.facing, (std::vector<int>{human.partIndex("foot_l"), human.partIndex("foot_r")}));

  const ModelTree hand = topopose::io::readModel("hand", dirs());
  for (const char* p : {"palm", "thumb", "index", "middle", "ring", "little", "forearm"})
    EXPECT_GE(hand.partIndex(p), 0) << p;
  EXPECT_FALSE(hand.complete);
  EXPECT_EQ(hand.chirality, topopose::Chirality::Right);
  ASSERT_EQ(hand.between_constraints.size(), 1u);
  EXPECT_EQ(hand.between_constraints[0].size(), 5u);
  // The thumb leaves the palm at its own junction, nearer the wrist.
  const int thumb = hand.partIndex("thumb"), index = hand.partIndex("index");
  int thumb_parent = -1, index_parent = -1;
  for (const auto& e : hand.edges) {
    if (e.a == thumb || e.b == thumb) thumb_parent = e.a == thumb ? e.b : e.a;
    if (e.a == index || e.b == index) index_parent = e.a == index ? e.b : e.a;
  }
  EXPECT_NE(thumb_parent, index_parent);
  bool infinite = false;
  for (const auto& e : hand.edges) infinite |= e.infinite;
  EXPECT_TRUE(infinite);

  const ModelTree q = topopose::io::readModel("quadruped", dirs());
  for (const char* p : {"head", "shoulders", "hips", "foot_fl", "foot_fr", "foot_hl", "foot_hr", "tail"})
    EXPECT_GE(q.partIndex(p), 0) << p;
}

TEST(ModelFiles, RoundTrip) {
  const ModelTree a = topopose::io::modelFromJson(goodModel(), "toy.json");
  const ModelTree b = topopose::io::modelFromJson(topopose::io::modelToJson(a), "again");
  EXPECT_EQ(a.parts, b.parts);
  EXPECT_EQ(a.edges.size(), b.edges.size());
  EXPECT_EQ(a.between_constraints, b.between_constraints);
  EXPECT_EQ(a.symmetric, b.symmetric);
  EXPECT_EQ(a.facing, (std::vector<int>{2, 3}));
  EXPECT_EQ(a.facing, b.facing);
}

TEST(ModelFiles, UnknownPart) {
  json j = goodModel();
  j["edges"][1]["b"] = "tail";
  expectMentions(refusal(j), {"edges[1].b", "unknown part", "tail"});
  j = goodModel();
  j["coordinate_constraints"][0]["part"] = "head";
  expectMentions(refusal(j), {"coordinate_constraints[0].part", "head"});
  j = goodModel();
  j["between_constraints"][0][1] = "middle";
  expectMentions(refusal(j), {"between_constraints[0][1]", "middle"});
  j = goodModel();
  j["symmetric"][0][0] = "lefty";
  expectMentions(refusal(j), {"symmetric[0][0]", "lefty"});
  j = goodModel();
  j["facing"][1] = "toes";
  expectMentions(refusal(j), {"facing[1]", "toes"});
  j = goodModel();
  j["facing"] = "left";
  expectMentions(refusal(j), {"facing", "expected an array of part names"});
}

TEST(ModelFiles, NotATree) {
  json j = goodModel();
  j["edges"][2] = {{"a", "left"}, {"b", "up"}, {"length", 1.0}};  // cycle hub-up-left, right alone
  expectMentions(refusal(j), {"edges", "not form a tree"});
  j = goodModel();
  j["edges"].erase(2);
  expectMentions(refusal(j), {"edges", "not form a tree", "2 edges for 4 parts"});
  j = goodModel();
  j["parts"].push_back("up");
  expectMentions(refusal(j), {"parts[4]", "listed twice"});
}

TEST(ModelFiles, NegativeOrBadLength) {
  json j = goodModel();
  j["edges"][0]["length"] = -0.5;
  expectMentions(refusal(j), {"edges[0].length", "negative"});
  j["edges"][0]["length"] = "long";
  expectMentions(refusal(j), {"edges[0].length", "long"});
  j = goodModel();
  j["edges"][0]["length"] = "inf";  // an infinite limb on a complete model
  expectMentions(refusal(j), {"complete", "infinite"});
  j["complete"] = false;
  EXPECT_EQ(refusal(j), "");
}

TEST(ModelFiles, BadDirection) {
  json j = goodModel();
  j["coordinate_constraints"][0]["direction"] = "sideways";
  expectMentions(refusal(j), {"coordinate_constraints[0].direction", "sideways"});
  j["coordinate_constraints"][0]["direction"] = {0, 0, 0};
  expectMentions(refusal(j), {"coordinate_constraints[0].direction", "zero"});
  j["coordinate_constraints"][0]["direction"] = {0, 1};
  expectMentions(refusal(j), {"coordinate_constraints[0].direction"});
  j["coordinate_constraints"][0]["direction"] = {0, 1, 0};
  EXPECT_EQ(refusal(j), "");
  j = goodModel();
  j["coordinate_constraints"][0]["part"] = "left";
  j["coordinate_constraints"][0]["of"] = "right";  // not an edge
  expectMentions(refusal(j), {"coordinate_constraints[0]", "not joined by an edge"});
}

TEST(ModelFiles, OtherBadKeys) {
  json j = goodModel();
  j["chirality"] = "ambidextrous";
  expectMentions(refusal(j), {"chirality", "ambidextrous"});
  j = goodModel();
  j.erase("parts");
  expectMentions(refusal(j), {"parts", "missing"});
  j = goodModel();
  j["between_constraints"][0] = {"left", "up"};
  expectMentions(refusal(j), {"between_constraints[0]", "at least 3"});
  j = goodModel();
  j["between_rule"] = "zigzag";
  expectMentions(refusal(j), {"between_rule", "\"ball\" or \"fan\""});
  j["between_rule"] = "fan";  // a complete model has no root to measure the fan from
  expectMentions(refusal(j), {"between_rule", "incomplete model"});
  j = goodModel();
  j["resting_ends"] = "hide";
  expectMentions(refusal(j), {"resting_ends", "\"keep\" or \"drop\"", "hide"});
  j["resting_ends"] = true;
  expectMentions(refusal(j), {"resting_ends", "true"});
}

// Resting ends: kept unless the model says drop (the built-in hand), and
// written back as read.
TEST(ModelFiles, RestingEnds) {
  EXPECT_FALSE(topopose::io::modelFromJson(goodModel(), "toy.json").drop_resting_ends);
  EXPECT_FALSE(topopose::io::readModel("human", dirs()).drop_resting_ends);
  EXPECT_FALSE(topopose::io::readModel("quadruped", dirs()).drop_resting_ends);
  const ModelTree hand = topopose::io::readModel("hand", dirs());
  EXPECT_TRUE(hand.drop_resting_ends);
  EXPECT_TRUE(topopose::io::modelFromJson(topopose::io::modelToJson(hand), "again").drop_resting_ends);
  json j = goodModel();
  j["resting_ends"] = "keep";
  EXPECT_FALSE(topopose::io::modelFromJson(j, "toy.json").drop_resting_ends);
  EXPECT_FALSE(topopose::io::modelToJson(topopose::io::modelFromJson(j, "toy.json")).contains("resting_ends"));
}

// The stub check's slenderness: off (0) unless the model gives one (the
// built-in hand: 5), written back as read; a bad value names the key.
TEST(ModelFiles, EndSlenderness) {
  EXPECT_EQ(topopose::io::modelFromJson(goodModel(), "toy.json").end_slenderness, 0.0);
  EXPECT_EQ(topopose::io::readModel("human", dirs()).end_slenderness, 0.0);
  EXPECT_EQ(topopose::io::readModel("quadruped", dirs()).end_slenderness, 0.0);
  const ModelTree hand = topopose::io::readModel("hand", dirs());
  EXPECT_EQ(hand.end_slenderness, 5.0);
  EXPECT_EQ(topopose::io::modelFromJson(topopose::io::modelToJson(hand), "again").end_slenderness, 5.0);
  EXPECT_FALSE(topopose::io::modelToJson(topopose::io::modelFromJson(goodModel(), "toy.json"))
                   .contains("end_slenderness"));
  json j = goodModel();
  j["end_slenderness"] = 3.5;
  EXPECT_EQ(topopose::io::modelFromJson(j, "toy.json").end_slenderness, 3.5);
  j["end_slenderness"] = -1;
  expectMentions(refusal(j), {"toy.json", "end_slenderness", "a number >= 0", "-1"});
  j["end_slenderness"] = "thin";
  expectMentions(refusal(j), {"end_slenderness", "\"thin\""});
}

// The between rule: ball by default, fan as the built-in hand has it, and
// written back as read.
TEST(ModelFiles, BetweenRule) {
  EXPECT_EQ(topopose::io::modelFromJson(goodModel(), "toy.json").between_rule,
            ModelTree::BetweenRule::Ball);
  const ModelTree hand = topopose::io::readModel("hand", dirs());
  EXPECT_EQ(hand.between_rule, ModelTree::BetweenRule::Fan);
  const ModelTree again = topopose::io::modelFromJson(topopose::io::modelToJson(hand), "again");
  EXPECT_EQ(again.between_rule, ModelTree::BetweenRule::Fan);
  EXPECT_FALSE(topopose::io::modelToJson(topopose::io::modelFromJson(goodModel(), "toy.json"))
                   .contains("between_rule"));
}

TEST(ModelFiles, ResolvesNamesAndPaths) {
  EXPECT_EQ(topopose::io::resolveModelPath("hand", dirs()), topopose::test::projectData("models") + "/hand.json");
  try {
    topopose::io::resolveModelPath("dragon", dirs());
    FAIL() << "an unknown built-in was resolved";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dragon"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("human"), std::string::npos);
  }
  const std::string dir = topopose::test::scratchDir("model");
  std::ofstream(dir + "/bad.json") << "{\"name\": \"x\", \"parts\": [\"a\"], \"edges\": [], ";
  try {
    topopose::io::readModel(dir + "/bad.json", dirs());
    FAIL() << "a truncated file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
}

namespace {

const char* kSmallBvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 3 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Head
    {
      OFFSET 0 4 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 2 0
      }
    }
    JOINT LeftArm
    {
      OFFSET 3 0 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 4 0 0
      }
    }
    JOINT RightArm
    {
      OFFSET -3 0 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET -4 0 0
      }
    }
  }
  JOINT LeftLeg
  {
    OFFSET 1 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftKnee
    {
      OFFSET 0 -4 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 -4 0
      }
    }
  }
  JOINT RightLeg
  {
    OFFSET -1 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightKnee
    {
      OFFSET 0 -4 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 -4 0
      }
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.033333
0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
)";

double edgeLength(const ModelTree& m, const std::string& a, const std::string& b) {
  const int ia = m.partIndex(a), ib = m.partIndex(b);
  for (const auto& e : m.edges)
    if ((e.a == ia && e.b == ib) || (e.a == ib && e.b == ia)) return e.length;
  return -1;
}

}  // namespace

TEST(ModelFromBvh, ChainsBecomeEdgesWithSummedLengths) {
  const auto bvh = topopose::io::parseBvh(kSmallBvh, "small.bvh");
  const ModelTree m = topopose::io::modelFromBvh(bvh, "small");
  EXPECT_EQ(m.check(), "");
  std::set<std::string> parts(m.parts.begin(), m.parts.end());
  EXPECT_EQ(parts, (std::set<std::string>{"Hips", "Spine", "Head", "LeftArm", "RightArm",
                                          "LeftKnee", "RightKnee"}));
  EXPECT_DOUBLE_EQ(edgeLength(m, "Hips", "Spine"), 3.0);
  EXPECT_DOUBLE_EQ(edgeLength(m, "Spine", "Head"), 6.0);
  EXPECT_DOUBLE_EQ(edgeLength(m, "Spine", "LeftArm"), 7.0);
  EXPECT_DOUBLE_EQ(edgeLength(m, "Hips", "RightKnee"), 9.0);
  ASSERT_EQ(m.symmetric.size(), 2u);
  std::set<std::set<std::string>> groups;
  for (const auto& g : m.symmetric) {
    std::set<std::string> s;
    for (int p : g) s.insert(m.parts[static_cast<std::size_t>(p)]);
    groups.insert(s);
  }
  EXPECT_TRUE(groups.count({"LeftArm", "RightArm"}));
  EXPECT_TRUE(groups.count({"LeftKnee", "RightKnee"}));
  // Dropping the head: Spine keeps two arms and its parent, Head disappears.
  const ModelTree d = topopose::io::modelFromBvh(bvh, "small", {"Head"});
  EXPECT_EQ(d.partIndex("Head"), -1);
  EXPECT_EQ(d.parts.size(), 6u);
  EXPECT_EQ(d.check(), "");
}

TEST(ModelFromBvh, MixamoSkeleton) {
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/mixamo_fingers.bvh");
  const auto bvh = topopose::io::readBvh(topopose::test::sharedData("bvh/mixamo_fingers.bvh"));
  const ModelTree m = topopose::io::modelFromBvh(bvh, "mixamo");
  EXPECT_EQ(m.check(), "");
  int ends = 0;
  for (const auto& j : bvh.joints) ends += j.end_site;
  int leaves = 0;
  for (int d : m.degrees()) leaves += d == 1;
  EXPECT_EQ(leaves, ends);
  // Total length is kept: the sum of every joint offset.
  double offsets = 0, lengths = 0;
  for (const auto& j : bvh.joints) offsets += j.offset.norm();
  for (const auto& e : m.edges) lengths += e.length;
  EXPECT_NEAR(lengths, offsets, 1e-9 * offsets);
  EXPECT_GE(m.symmetric.size(), 6u);  // hands, feet, five fingers a side at least
  const ModelTree noeyes = topopose::io::modelFromBvh(bvh, "mixamo", {"Eye"});
  int leaves2 = 0;
  for (int d : noeyes.degrees()) leaves2 += d == 1;
  EXPECT_EQ(leaves2, ends - 2);
  // A model this size is within the alignment's limits.
  EXPECT_LE(static_cast<int>(noeyes.parts.size()), 32);
}
