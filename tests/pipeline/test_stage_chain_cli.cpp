// The stage commands chained as a user would (run --save-stages, then tree
// --model and match on each frame's saved hull and skeleton) label every
// frame as `run` does: they call the same library code (FramePipeline's
// processSkeleton, HypothesisSelection) as run's FramePipeline::process.
#include "test_support.h"

#include "topopose/io/files.h"
#include "topopose/io/result_io.h"

#include <gtest/gtest.h>

#include <string>

namespace {
std::string slurp(const std::string& path) { return topopose::io::readTextFile(path); }
}  // namespace

TEST(StageChain, TreeWithAModelThenMatchLabelEachFrameAsRunDoes) {
  using topopose::test::runTopopose;
  const std::string dir = topopose::test::scratchDir("stage-chain");
  ASSERT_EQ(runTopopose("synth --model human --poses 6 --seed 3 --out " + dir + "/cap", dir), 0)
      << slurp(dir + "/stderr.txt");
  // --no-track: each frame's own left/right labelling, as match gives it.
  ASSERT_EQ(runTopopose("run --rig " + dir + "/cap/rig.yaml --model human --grid 64 --no-track "
                        "--save-stages --quiet --out " + dir + "/out",
                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  int cut = 0;  // frames whose skeleton had loops to cut
  for (int f = 0; f < 6; ++f) {
    const std::string stages = dir + "/out/stages/" + std::to_string(f);
    const std::string tree = dir + "/tree" + std::to_string(f) + ".json";
    const std::string match = dir + "/match" + std::to_string(f) + ".json";
    ASSERT_EQ(runTopopose("tree --in " + stages + "/skeleton.pcd --hull " + stages +
                              "/hull.pcd --model human --out " + tree,
                          dir),
              0)
        << slurp(dir + "/stderr.txt");
    ASSERT_EQ(runTopopose("match --model human --tree " + tree + " --out " + match, dir), 0)
        << slurp(dir + "/stderr.txt");
    const topopose::FrameResult run = topopose::io::readResult(dir + "/out/frames/" + std::to_string(f) + ".json");
    const topopose::FrameResult chained = topopose::io::readResult(match);
    SCOPED_TRACE("frame " + std::to_string(f));
    EXPECT_EQ(chained.status(), std::string(run.status()));
    EXPECT_EQ(chained.message, run.message);
    ASSERT_EQ(chained.parts.size(), run.parts.size());
    for (std::size_t i = 0; i < run.parts.size(); ++i) {
      EXPECT_EQ(chained.parts[i].name, run.parts[i].name);
      EXPECT_TRUE(chained.parts[i].position.isApprox(run.parts[i].position, 1e-9))
          << run.parts[i].name;
    }
    EXPECT_EQ(chained.confidence.has_value(), run.confidence.has_value());
    if (run.confidence && chained.confidence) {
      EXPECT_NEAR(*chained.confidence, *run.confidence, 1e-9);
    }
    cut += run.cycles_broken > 0;
  }
  // These poses were chosen so that some skeletons keep loops (an arm on the
  // body): there, tree --model must pick the cut run picked.
  EXPECT_GE(cut, 2);
}

// run --check-grid: recorded in the settings, its time in the timings, and
// a grid out of range refused before any frame.
TEST(StageChain, RunCheckGridIsRecordedAndCheckedLikeTheGrid) {
  using topopose::test::runTopopose;
  const std::string dir = topopose::test::scratchDir("check-grid");
  ASSERT_EQ(runTopopose("synth --model human --poses 2 --seed 4 --out " + dir + "/cap", dir), 0)
      << slurp(dir + "/stderr.txt");
  const std::string run = "run --rig " + dir + "/cap/rig.yaml --model human --grid 64 --quiet ";
  EXPECT_EQ(runTopopose(run + "--check-grid 3 --out " + dir + "/bad", dir), 1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--check-grid"), std::string::npos)
      << slurp(dir + "/stderr.txt");
  ASSERT_EQ(runTopopose(run + "--check-grid 40 --out " + dir + "/out", dir), 0)
      << slurp(dir + "/stderr.txt");
  const topopose::FrameResult r = topopose::io::readResult(dir + "/out/frames/0.json");
  bool recorded = false;
  for (const auto& [name, value] : r.settings) recorded = recorded || (name == "check_grid" && value == "40");
  EXPECT_TRUE(recorded);
  EXPECT_EQ(r.timings_ms.count("check"), 1u);
}
