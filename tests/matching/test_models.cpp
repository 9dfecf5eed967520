// Model files: the built-in models load and follow FORMATS.md section 5;
// each kind of bad file is refused with a message that names it.
#include "test_support.h"

#include "topopose/common/error.h"
#include "topopose/io/model_io.h"

#include <gtest/gtest.h>

#include <fstream>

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
    "symmetric": [["left", "right"]]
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
  ASSERT_EQ(human.coordinate_constraints.size(), 1u);
  EXPECT_EQ(human.symmetric.size(), 2u);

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
