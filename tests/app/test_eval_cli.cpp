// `topopose eval` scores only what it can: known answers on hand-written
// results and truth files.
#include "topopose/io/result_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using topopose::test::runTopopose;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A matched human frame with every extremity at x = `x` (the truth puts
// them at x = 0, the head 1.7 m above the feet: tolerance 0.17 m).
topopose::FrameResult humanFrame(int frame, double x, const std::string& model = "human") {
  topopose::FrameResult r;
  r.frame = frame;
  r.model = model;
  r.matched = true;
  r.distance = 0.1;
  for (const auto& [name, z] : std::vector<std::pair<std::string, double>>{
           {"head", 1.7}, {"hand_l", 1.0}, {"hand_r", 1.0}, {"foot_l", 0.0}, {"foot_r", 0.0}}) {
    topopose::LabelledPart p;
    p.name = name;
    p.position = Eigen::Vector3d(x, 0, z);
    p.skeleton_position = p.position;
    r.parts.push_back(p);
  }
  return r;
}

void writeHumanTruth(const std::string& dir, int frame) {
  fs::create_directories(dir);
  std::ofstream(dir + "/" + std::to_string(frame) + ".json")
      << "{\"frame\": " << frame
      << R"(, "parts": {"head": [0, 0, 1.7], "hand_l": [0, 0, 1.0], "hand_r": [0, 0, 1.0],)"
      << R"( "foot_l": [0, 0, 0], "foot_r": [0, 0, 0]}})";
}

}  // namespace

// Truth for 1 of 3 matched frames: the rate is over the one scored.
TEST(EvalCli, ScoresOnlyTheFramesThatHaveTruth) {
  const std::string dir = topopose::test::scratchDir("scored");
  topopose::io::writeResult(humanFrame(0, 0.5), dir + "/res/frames/0.json");  // wrong
  topopose::io::writeResult(humanFrame(1, 0.0), dir + "/res/frames/1.json");
  topopose::io::writeResult(humanFrame(2, 0.0), dir + "/res/frames/2.json");
  writeHumanTruth(dir + "/truth", 0);
  ASSERT_EQ(runTopopose("eval --results " + dir + "/res --truth " + dir + "/truth", dir), 0)
      << slurp(dir + "/stderr.txt");
  const auto j = topopose::io::readJsonFile(dir + "/res/eval.json");
  EXPECT_EQ(j["matched"], 3);
  EXPECT_EQ(j["scored"], 1);
  EXPECT_EQ(j["matched_without_truth"], 2);
  EXPECT_EQ(j["false_positives"], 1);
  EXPECT_DOUBLE_EQ(j["false_positive_rate"].get<double>(), 1.0);
  EXPECT_EQ(j["right"], 0);
  EXPECT_TRUE(j["tolerance"].is_null());
  EXPECT_EQ(j["tolerance_rule"], "10% of the truth extent per frame");
  EXPECT_EQ(j["model"], "human");
  EXPECT_NE(slurp(dir + "/stdout.txt").find("of 1 scored"), std::string::npos)
      << slurp(dir + "/stdout.txt");
  // A fixed tolerance is a number: 0.6 m makes the frame right.
  ASSERT_EQ(runTopopose("eval --results " + dir + "/res --truth " + dir + "/truth --tolerance 0.6", dir), 0);
  const auto k = topopose::io::readJsonFile(dir + "/res/eval.json");
  EXPECT_DOUBLE_EQ(k["tolerance"].get<double>(), 0.6);
  EXPECT_EQ(k["tolerance_rule"], "fixed");
  EXPECT_EQ(k["false_positives"], 0);
}

TEST(EvalCli, RefusesWhatItCannotScore) {
  const std::string dir = topopose::test::scratchDir("refuse");
  writeHumanTruth(dir + "/truth", 0);
  // Hand results against human truth: no extremity in common.
  topopose::FrameResult hand;
  hand.frame = 0;
  hand.model = "hand";
  hand.matched = true;
  topopose::io::writeResult(hand, dir + "/hand/frames/0.json");
  // A model that is not built in, and two models in one folder.
  topopose::io::writeResult(humanFrame(0, 0, "mymodel"), dir + "/custom/frames/0.json");
  topopose::io::writeResult(humanFrame(0, 0), dir + "/mixed/frames/0.json");
  topopose::io::writeResult(humanFrame(1, 0, "quadruped"), dir + "/mixed/frames/1.json");
  topopose::io::writeResult(humanFrame(0, 0), dir + "/human/frames/0.json");
  struct Case {
    std::string args, needle;
  };
  const std::string truth = " --truth " + dir + "/truth";
  const std::vector<Case> cases = {
      {"eval --results " + dir + "/hand" + truth, "share no extremity"},
      {"eval --results " + dir + "/human" + truth + " --model hand", "share no extremity"},
      {"eval --results " + dir + "/custom" + truth, "not built in: give --model"},
      {"eval --results " + dir + "/mixed" + truth, "several models"},
      {"eval --results " + dir + "/human" + truth + " --tolerance -1", "--tolerance"},
      {"eval --results " + dir + "/human" + truth + " --tolerance 0", "--tolerance"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(runTopopose(c.args, dir), 1) << c.args;
    const std::string err = slurp(dir + "/stderr.txt");
    EXPECT_NE(err.find(c.needle), std::string::npos) << c.args << "\n" << err;
  }
  for (const char* d : {"hand", "custom", "mixed", "human"})
    EXPECT_FALSE(fs::exists(dir + "/" + d + "/eval.json")) << d << ": nothing is written";
  // --model says which model scores the mixed folder; a model other than
  // the results' is noted.
  EXPECT_EQ(runTopopose("eval --results " + dir + "/mixed" + truth + " --model human", dir), 0)
      << slurp(dir + "/stderr.txt");
  EXPECT_EQ(runTopopose("eval --results " + dir + "/custom" + truth + " --model human", dir), 0);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("note: scoring results of model \"mymodel\""),
            std::string::npos)
      << slurp(dir + "/stderr.txt");
}

// A sweep keeps the results its folder holds when they were made with its
// settings, refuses others (naming --force), and --force computes them again.
TEST(EvalCli, ASweepRefusesOtherResultsUnlessForced) {
  const std::string dir = topopose::test::scratchDir("sweep");
  ASSERT_EQ(runTopopose("synth --model human --poses 1 --seed 3 --cameras 4 --out " + dir + "/cap", dir), 0)
      << slurp(dir + "/stderr.txt");
  const std::string sweep = "eval --sweep --rig " + dir + "/cap/rig.yaml --model human --truth " + dir +
                            "/cap/truth --results " + dir + "/res --grids 32 --thresholds 2.0";
  ASSERT_EQ(runTopopose(sweep, dir), 0) << slurp(dir + "/stderr.txt");
  // A result of that folder made with other settings (here, another grid).
  const std::string frame = dir + "/res/sweep/grid32/frames/0.json";
  topopose::FrameResult r = topopose::io::readResult(frame);
  for (auto& [key, value] : r.settings)
    if (key == "grid") value = "48";
  topopose::io::writeResult(r, frame);
  EXPECT_EQ(runTopopose(sweep, dir), 1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--force"), std::string::npos) << slurp(dir + "/stderr.txt");
  EXPECT_EQ(runTopopose(sweep + " --force", dir), 0) << slurp(dir + "/stderr.txt");
  EXPECT_TRUE(fs::exists(dir + "/res/eval.json"));
}
