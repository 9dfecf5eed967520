// The `topopose synth` command: help, refusals, and the files it writes.
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(CliSynth, HelpTeaches) {
  const std::string dir = topopose::test::scratchDir("help");
  ASSERT_EQ(topopose::test::runTopopose("synth --help", dir), 0);
  const std::string out = slurp(dir + "/stdout.txt");
  for (const char* s : {"--model", "--poses", "--bvh", "--cameras", "--image-size", "--seed", "--out",
                        "human", "hand", "quadruped", "rig.yaml", "truth", "Example", "default"})
    EXPECT_NE(out.find(s), std::string::npos) << s;
}

TEST(CliSynth, BadModelAndSizeAreRefused) {
  const std::string dir = topopose::test::scratchDir("bad");
  EXPECT_EQ(topopose::test::runTopopose("synth --model dog --out " + dir + "/o", dir), 1);
  std::string err = slurp(dir + "/stderr.txt");
  EXPECT_NE(err.find("\"dog\""), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/rig.yaml"));
  EXPECT_EQ(topopose::test::runTopopose("synth --model hand --image-size 640 --out " + dir + "/o", dir), 1);
  err = slurp(dir + "/stderr.txt");
  EXPECT_NE(err.find("--image-size"), std::string::npos) << err;
  EXPECT_EQ(topopose::test::runTopopose("synth --model hand --cameras 0 --out " + dir + "/o", dir), 1);
  EXPECT_EQ(topopose::test::runTopopose("synth --model hand --pose hand_on_hip --out " + dir + "/o", dir), 1);
  EXPECT_EQ(topopose::test::runTopopose("synth --model human --poses 2 --bvh x.bvh --out " + dir + "/o", dir), 1);
  EXPECT_EQ(topopose::test::runTopopose("synth --model human", dir), 1);  // --out is required
}

TEST(CliSynth, WritesTheCapture) {
  const std::string dir = topopose::test::scratchDir("run");
  const std::string out = dir + "/capture";
  ASSERT_EQ(topopose::test::runTopopose("synth --model quadruped --poses 2 --cameras 3 --overhead "
                                        "--image-size 160x120 --seed 7 --out " + out, dir), 0)
      << slurp(dir + "/stderr.txt");
  namespace fs = std::filesystem;
  EXPECT_TRUE(fs::exists(out + "/rig.yaml"));
  for (const char* f : {"/cam00/000000.png", "/cam02/000001.png", "/cam03/000001.png",
                        "/truth/0.json", "/truth/1.json"})
    EXPECT_TRUE(fs::exists(out + f)) << f;
  EXPECT_FALSE(fs::exists(out + "/cam04"));
  const std::string rig = slurp(out + "/rig.yaml");
  EXPECT_NE(rig.find("[ 160, 120 ]"), std::string::npos);
  EXPECT_NE(slurp(out + "/truth/1.json").find("\"tail\""), std::string::npos);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("frame 2/2"), std::string::npos);  // progress
}

TEST(CliSynth, BvhOptionsAndPresets) {
  const std::string dir = topopose::test::scratchDir("bvhopts");
  ASSERT_EQ(topopose::test::runTopopose("synth --help", dir), 0);
  const std::string help = slurp(dir + "/stdout.txt");
  for (const char* s : {"--frame-step", "--joint-map", "hand_l", "foot_r", "LHand", "centred per frame",
                        "arms_raised", "arms_crossed", "hands_on_hips", "arms_along_body"})
    EXPECT_NE(help.find(s), std::string::npos) << s;
  // A preset.
  EXPECT_EQ(topopose::test::runTopopose("synth --model human --pose arms_crossed --poses 1 --cameras 2 "
                                        "--image-size 64x48 --quiet --out " + dir + "/crossed", dir), 0)
      << slurp(dir + "/stderr.txt");
  EXPECT_TRUE(std::filesystem::exists(dir + "/crossed/truth/0.json"));
  // A bad joint map: one line naming the file and the key.
  std::ofstream(dir + "/map.json") << R"({"left_hand": "LHand"})";
  std::ofstream(dir + "/x.bvh") << "HIERARCHY\n";
  EXPECT_EQ(topopose::test::runTopopose("synth --model human --bvh " + dir + "/x.bvh --joint-map " + dir +
                                        "/map.json --out " + dir + "/o", dir), 1);
  const std::string err = slurp(dir + "/stderr.txt");
  EXPECT_NE(err.find("map.json"), std::string::npos) << err;
  EXPECT_NE(err.find("\"left_hand\""), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
  // --frame-step needs --bvh, and at least 1.
  EXPECT_EQ(topopose::test::runTopopose("synth --model human --frame-step 2 --out " + dir + "/o", dir), 1);
  EXPECT_EQ(topopose::test::runTopopose("synth --model human --bvh " + dir + "/x.bvh --frame-step 0 --out " +
                                        dir + "/o", dir), 1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--frame-step"), std::string::npos);
}
