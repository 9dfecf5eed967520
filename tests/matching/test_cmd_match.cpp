// The match and models commands, run as a user would.
#include "test_support.h"
#include "tree_builder.h"

#include "topopose/io/result_io.h"
#include "topopose/io/tree_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string personTree(const std::string& dir) {
  topopose::test::TreeBuilder b;
  const int neck = b.vertex({0, 0, 1.45}), pelvis = b.vertex({0, 0, 0.95});
  const int head = b.leaf({0, 0, 1.72});
  b.tree.vertices[static_cast<std::size_t>(head)].tip = Eigen::Vector3d(0, 0, 1.8);
  b.edge(neck, head);
  b.edge(neck, b.leaf({0.75, 0, 1.2}), 0.95);
  b.edge(neck, b.leaf({-0.75, 0, 1.2}), 0.95);
  b.edge(neck, pelvis);
  b.edge(pelvis, b.leaf({0.15, 0, 0.03}), 0.9);
  b.edge(pelvis, b.leaf({-0.15, 0, 0.03}), 0.9);
  const std::string path = dir + "/tree.json";
  topopose::io::writeTree(b.tree, path);
  return path;
}

}  // namespace

TEST(CmdMatch, MatchesATreeFile) {
  const std::string dir = topopose::test::scratchDir("match");
  const std::string tree = personTree(dir);
  ASSERT_EQ(topopose::test::runTopopose("match --model human --tree " + tree + " --out " + dir +
                                            "/r.json",
                                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  const topopose::FrameResult r = topopose::io::readResult(dir + "/r.json");
  EXPECT_TRUE(r.matched);
  EXPECT_EQ(r.model, "human");
  EXPECT_EQ(r.parts.size(), 7u);
  for (const auto& p : r.parts)
    if (p.name == "head") {
      EXPECT_TRUE(p.position.isApprox(Eigen::Vector3d(0, 0, 1.8)));
    }
  ASSERT_TRUE(r.tree.has_value());
  EXPECT_EQ(r.tree->vertices.size(), 7u);
  // An aborted frame is still a result, exit status 0.
  ASSERT_EQ(topopose::test::runTopopose("match --model human --threshold 0.001 --tree " + tree +
                                            " --out " + dir + "/r2.json",
                                        dir),
            0);
  const topopose::FrameResult r2 = topopose::io::readResult(dir + "/r2.json");
  EXPECT_FALSE(r2.matched);
  EXPECT_EQ(r2.reason, topopose::AbortReason::DistanceAboveThreshold);
}

// match takes run's matching options, with the same names, help and checks.
TEST(CmdMatch, TakesTheMatchingOptionsOfRun) {
  const std::string dir = topopose::test::scratchDir("options");
  const std::string tree = personTree(dir);
  // The arms' share of the tree (0.95 of 4.47) is just under their share of
  // the model (0.569 of 2.668): a stub at --min-limb-ratio 1, the head (with
  // its tip) and the feet are not.
  ASSERT_EQ(topopose::test::runTopopose("match --model human --min-limb-ratio 1 --tree " + tree +
                                            " --out " + dir + "/r.json",
                                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  const topopose::FrameResult r = topopose::io::readResult(dir + "/r.json");
  EXPECT_EQ(std::string(r.status()), "partial");
  EXPECT_EQ(r.missing, (std::vector<std::string>{"hand_l", "hand_r"}));
  EXPECT_EQ(topopose::test::runTopopose("match --model human --min-confidence 2 --tree " + tree +
                                            " --out " + dir + "/r.json",
                                        dir),
            1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--min-confidence"), std::string::npos);
  EXPECT_EQ(topopose::test::runTopopose("match --model human --fan-names some --tree " + tree +
                                            " --out " + dir + "/r.json",
                                        dir),
            1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--fan-names"), std::string::npos);
  EXPECT_EQ(topopose::test::runTopopose("match --model human --fan-names any --tree " + tree +
                                            " --out " + dir + "/r.json",
                                        dir),
            0);
  // T_c: this whole labelling costs more than 0.001, so it is aborted.
  ASSERT_EQ(topopose::test::runTopopose("match --model human --complete-threshold 0.001 --tree " +
                                            tree + " --out " + dir + "/tc.json",
                                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  const topopose::FrameResult tc = topopose::io::readResult(dir + "/tc.json");
  EXPECT_EQ(tc.reason, topopose::AbortReason::DistanceAboveThreshold);
  EXPECT_NE(tc.message.find("complete threshold 0.001"), std::string::npos) << tc.message;
  EXPECT_EQ(topopose::test::runTopopose("match --model human --complete-threshold -1 --tree " +
                                            tree + " --out " + dir + "/tc.json",
                                        dir),
            1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--complete-threshold"), std::string::npos);
  // The same option lines in both --help texts.
  auto optionLines = [&](const std::string& command) {
    EXPECT_EQ(topopose::test::runTopopose(command + " --help", dir), 0);
    std::istringstream help(slurp(dir + "/stdout.txt"));
    std::string line, out;
    bool in = false;
    while (std::getline(help, line)) {
      const bool starts = line.rfind("  --", 0) == 0;
      if (starts)
        in = line.find("--min-") != std::string::npos || line.find("--resting-ends") != std::string::npos ||
             line.find("--fan-names") != std::string::npos ||
             line.find("--thickness-weight") != std::string::npos ||
             line.find("--complete-threshold") != std::string::npos;
      if (in) out += line + "\n";
    }
    return out;
  };
  const std::string run = optionLines("run"), match = optionLines("match");
  EXPECT_NE(run.find("--min-limb-ratio"), std::string::npos) << run;
  EXPECT_NE(run.find("--fan-names"), std::string::npos) << run;
  EXPECT_NE(run.find("--complete-threshold"), std::string::npos) << run;
  EXPECT_EQ(run, match);
}

TEST(CmdMatch, BadInputIsOneLineAndExitOne) {
  const std::string dir = topopose::test::scratchDir("bad");
  const std::string tree = personTree(dir);
  EXPECT_EQ(topopose::test::runTopopose("match --model dragon --tree " + tree + " --out " + dir + "/r.json", dir), 1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("dragon"), std::string::npos);
  EXPECT_EQ(topopose::test::runTopopose("match --model human --up 0,1 --tree " + tree + " --out " + dir + "/r.json", dir), 1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--up"), std::string::npos);
  std::ofstream(dir + "/m.json") << R"({"name": "m", "parts": ["a", "b"], "edges": [{"a": "a", "b": "c", "length": 1}]})";
  EXPECT_EQ(topopose::test::runTopopose("match --model " + dir + "/m.json --tree " + tree + " --out " + dir + "/r.json", dir), 1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("unknown part \"c\""), std::string::npos) << slurp(dir + "/stderr.txt");
}

TEST(CmdModels, ListsShowsAndDerives) {
  const std::string dir = topopose::test::scratchDir("models");
  ASSERT_EQ(topopose::test::runTopopose("models", dir), 0);
  const std::string out = slurp(dir + "/stdout.txt");
  for (const char* m : {"human", "hand", "quadruped", "thumb", "foot_hl"})
    EXPECT_NE(out.find(m), std::string::npos) << m;
  ASSERT_EQ(topopose::test::runTopopose("models --show hand", dir), 0);
  EXPECT_NE(slurp(dir + "/stdout.txt").find("\"chirality\": \"right\""), std::string::npos);
  ASSERT_EQ(topopose::test::runTopopose("match --help", dir), 0);
  EXPECT_NE(slurp(dir + "/stdout.txt").find("Example"), std::string::npos);
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/mixamo_fingers.bvh");
  ASSERT_EQ(topopose::test::runTopopose("models --from-bvh " + topopose::test::sharedData("bvh/mixamo_fingers.bvh") +
                                            " --drop Eye --out " + dir + "/mix.json",
                                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  ASSERT_EQ(topopose::test::runTopopose("models --show " + dir + "/mix.json", dir), 0);
  EXPECT_NE(slurp(dir + "/stdout.txt").find("LeftHand"), std::string::npos);
}
