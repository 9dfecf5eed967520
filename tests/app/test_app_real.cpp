// End to end on the real captures of ../shared/data (skipped when absent):
// the David statue, the SR305 hand depth frames, and PCL's sampled scans of
// a man and a horse.
#include "topopose/io/result_io.h"
#include "topopose/io/rig_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using topopose::test::runTopopose;
using topopose::test::sharedData;

namespace {

std::string stderrOf(const std::string& dir) {
  std::ifstream in(dir + "/stderr.txt");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const topopose::LabelledPart* part(const topopose::FrameResult& r, const std::string& name) {
  for (const auto& p : r.parts)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace

TEST(RealData, DavidStatueRunsToAResult) {
  TOPOPOSE_REQUIRE_SHARED_DATA("david/rig.yaml");
  const std::string out = topopose::test::scratchDir("david");
  ASSERT_EQ(runTopopose("run --rig " + sharedData("david/rig.yaml") +
                            " --model human --grid 64 --save-stages --out " + out,
                        out),
            0)
      << stderrOf(out);
  const auto r = topopose::io::readResult(out + "/frames/0.json");
  EXPECT_EQ(r.frame, 0);
  ASSERT_TRUE(r.grid.has_value());
  EXPECT_EQ(r.grid->dims.maxCoeff(), 64);
  // The statue is one solid: the stages exist and the hull is not empty.
  EXPECT_GT(fs::file_size(out + "/stages/0/hull.pcd"), 1000u);
  std::cerr << "david: " << (r.matched ? "matched" : "aborted (" + std::string(topopose::toString(r.reason)) + ")")
            << "\n";
}

TEST(RealData, HandDepthFramesRunWithTheHandModel) {
  TOPOPOSE_REQUIRE_SHARED_DATA("hand_depth/20210326-230536/depth_rig.yaml");
  const std::string out = topopose::test::scratchDir("hand_depth");
  ASSERT_EQ(runTopopose("run --depth-rig " + sharedData("hand_depth/20210326-230536/depth_rig.yaml") +
                            " --model hand --grid 64 --out " + out,
                        out),
            0)
      << stderrOf(out);
  int files = 0, matched = 0;
  for (const auto& e : fs::directory_iterator(out + "/frames")) {
    const auto r = topopose::io::readResult(e.path().string());
    ++files;
    matched += r.matched;
    // A depth hull of a hand held towards the sensor is never empty.
    EXPECT_NE(r.reason, topopose::AbortReason::EmptyHull) << e.path();
    EXPECT_NE(r.reason, topopose::AbortReason::InputError) << e.path() << ": " << r.message;
  }
  EXPECT_EQ(files, 8);
  std::cerr << "hand depth: " << matched << " of 8 frames matched\n";
}

TEST(RealData, MichaelScanMatchesTheHumanModelWithHeadUpAndFeetDown) {
  TOPOPOSE_REQUIRE_SHARED_DATA("pcl/ism_train_michael.pcd");
  const std::string out = topopose::test::scratchDir("michael");
  // Default grid (100). At grid 64 the hull of these sparse samples keeps
  // many small tunnels through the torso and the tree is too large.
  ASSERT_EQ(runTopopose("run --cloud " + sharedData("pcl/ism_train_michael.pcd") +
                            " --model human --up 0,0,1 --out " + out,
                        out),
            0)
      << stderrOf(out);
  const auto r = topopose::io::readResult(out + "/frames/0.json");
  ASSERT_TRUE(r.matched) << topopose::toString(r.reason) << ": " << r.message;
  const auto *head = part(r, "head"), *foot_l = part(r, "foot_l"), *foot_r = part(r, "foot_r"),
             *hand_l = part(r, "hand_l"), *hand_r = part(r, "hand_r");
  ASSERT_TRUE(head && foot_l && foot_r && hand_l && hand_r);
  // The scan stands on z = 0 and is about 136 units tall.
  EXPECT_GT(head->position.z(), 110.0);
  EXPECT_LT(foot_l->position.z(), 25.0);
  EXPECT_LT(foot_r->position.z(), 25.0);
  EXPECT_GT(hand_l->position.z(), 40.0);
  EXPECT_GT(hand_r->position.z(), 40.0);
}

TEST(RealData, HorseScanMatchesTheQuadrupedModel) {
  TOPOPOSE_REQUIRE_SHARED_DATA("pcl/ism_train_horse.pcd");
  const std::string out = topopose::test::scratchDir("horse");
  // Grid 64: at grid 100 the hull of these sparse samples keeps tunnels.
  ASSERT_EQ(runTopopose("run --cloud " + sharedData("pcl/ism_train_horse.pcd") +
                            " --model quadruped --grid 64 --up 0,0,1 --out " + out,
                        out),
            0)
      << stderrOf(out);
  const auto r = topopose::io::readResult(out + "/frames/0.json");
  ASSERT_TRUE(r.matched) << topopose::toString(r.reason) << ": " << r.message;
  // Feet on the ground (z ~ 0, the horse is ~205 units tall), head high.
  for (const char* f : {"foot_fl", "foot_fr", "foot_hl", "foot_hr"}) {
    const auto* p = part(r, f);
    ASSERT_TRUE(p) << f;
    EXPECT_LT(p->position.z(), 40.0) << f;
  }
  const auto *head = part(r, "head"), *tail = part(r, "tail");
  ASSERT_TRUE(head && tail);
  EXPECT_GT(head->position.z(), 120.0);
  // Head and tail at opposite ends of the body (along y).
  EXPECT_GT(std::abs(head->position.y() - tail->position.y()), 150.0);
}

// Real motion (a CMU take) with the subject's front in the rig (synth
// writes where the subject faces in the first frame): the sequence pass
// names the sides, so scoring hand_l against the subject's left hand
// (eval --sides) finds no more faults than scoring the pairs as sets; the
// opposite front makes the right frames wrong when the feet's facing cue is
// off; with no front at all, the feet name the sides.
TEST(RealData, ATakeWithItsFrontNamesTheSubjectsLeft) {
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/cmu_131_01.bvh");
  const std::string dir = topopose::test::scratchDir("front");
  ASSERT_EQ(runTopopose("synth --model human --bvh " + sharedData("bvh/cmu_131_01.bvh") +
                            " --max-frames 12 --cameras 9 --out " + dir + "/cap",
                        dir),
            0)
      << stderrOf(dir);
  const topopose::Rig rig = topopose::io::readRig(dir + "/cap/rig.yaml");
  ASSERT_TRUE(rig.front.has_value());
  ASSERT_EQ(runTopopose("run --rig " + dir + "/cap/rig.yaml --model human --quiet --out " + dir + "/out", dir), 0)
      << stderrOf(dir);
  auto score = [&](const std::string& extra) {
    EXPECT_EQ(runTopopose("eval --results " + dir + "/out --truth " + dir + "/cap/truth" + extra, dir), 0)
        << stderrOf(dir);
    return topopose::io::readJsonFile(dir + "/out/eval.json");
  };
  const auto sets = score(""), sides = score(" --sides");
  ASSERT_GE(sets["scored"].get<int>(), 6) << sets.dump(2);
  EXPECT_EQ(sides["false_positives"], sets["false_positives"]) << sides.dump(2);
  EXPECT_TRUE(sides["sides"].get<bool>());
  const Eigen::Vector3d back = -*rig.front;
  std::ostringstream opposite;
  opposite << back.x() << "," << back.y() << "," << back.z();
  // With the feet's cue off, the opposite front mirrors every right frame.
  ASSERT_EQ(runTopopose("track " + dir + "/out --facing-weight 0 --front " + opposite.str(), dir), 0)
      << stderrOf(dir);
  const auto mirrored = score(" --sides");
  EXPECT_GE(mirrored["false_positives"].get<int>(), sets["right"].get<int>() - 1) << mirrored.dump(2);
  // Without any front, the feet (toes forward) name the sides by themselves.
  ASSERT_EQ(runTopopose("track " + dir + "/out --front none", dir), 0) << stderrOf(dir);
  const auto feet = score(" --sides");
  EXPECT_EQ(feet["false_positives"], sets["false_positives"]) << feet.dump(2);
  const auto track = topopose::io::readJsonFile(dir + "/out/track.json");
  EXPECT_EQ(track["per_frame"][0]["why"], "facing");
  EXPECT_EQ(track["front"], nullptr);
  EXPECT_EQ(track["facing_weight"], 0.25);
}

// Real motion with --min-confidence (the whole CMU take: the rig's volume
// depends on the frames): the frames the matching calls
// ambiguous keep their labellings, and the sequence pass at the end of the
// run lifts those that lie between clear frames, each labelled within the
// scoring tolerance of the truth (FORMATS.md section 4, parts of a
// symmetric pair as a set, the extremities deciding); summary.json counts
// them with their new status.
TEST(RealData, TheSequenceLiftsAmbiguousFramesOfATakeRight) {
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/cmu_131_02.bvh");
  const std::string dir = topopose::test::scratchDir("lift");
  ASSERT_EQ(runTopopose("synth --model human --bvh " + sharedData("bvh/cmu_131_02.bvh") +
                            " --frame-step 12 --cameras 8 --overhead --out " + dir +
                            "/cap",
                        dir),
            0)
      << stderrOf(dir);
  ASSERT_EQ(runTopopose("run --rig " + dir + "/cap/rig.yaml --model human --min-confidence 0.05 "
                        "--quiet --out " + dir + "/out",
                        dir),
            0)
      << stderrOf(dir);
  const auto track = topopose::io::readJsonFile(dir + "/out/track.json");
  ASSERT_GE(track["lifted"].get<int>(), 1) << track.dump(1);
  const int frames = track["frames"].get<int>();
  ASSERT_GE(frames, 100);
  int lifted = 0, ambiguous = 0;
  std::map<std::string, int> by_status;
  for (int f = 0; f < frames; ++f) {
    const auto r = topopose::io::readResult(dir + "/out/frames/" + std::to_string(f) + ".json");
    ++by_status[r.status()];
    ASSERT_TRUE(r.track) << "frame " << f;
    ambiguous += r.reason == topopose::AbortReason::Ambiguous;
    if (!r.track->lifted) continue;
    ++lifted;
    EXPECT_TRUE(r.matched || r.partial) << "frame " << f;
    EXPECT_EQ(r.track->why, "lifted");
    const auto truth = topopose::io::readJsonFile(dir + "/cap/truth/" + std::to_string(f) + ".json")["parts"];
    double extent = 0;
    for (const auto& [a, pa] : truth.items())
      for (const auto& [b, pb] : truth.items())
        extent = std::max(extent, (Eigen::Vector3d(pa[0], pa[1], pa[2]) - Eigen::Vector3d(pb[0], pb[1], pb[2])).norm());
    for (const auto& p : r.parts) {
      // The extremities decide (FORMATS.md section 4).
      static const std::set<std::string> extremities{"head", "hand_l", "hand_r", "foot_l", "foot_r"};
      if (!truth.contains(p.name) || !extremities.count(p.name)) continue;
      std::string other = p.name;
      if (other.size() > 2 && other[other.size() - 2] == '_')
        other.back() = other.back() == 'l' ? 'r' : other.back() == 'r' ? 'l' : other.back();
      double err = 1e9;
      for (const std::string& n : {p.name, other})
        if (truth.contains(n))
          err = std::min(err, (p.position - Eigen::Vector3d(truth[n][0], truth[n][1], truth[n][2])).norm());
      EXPECT_LE(err, 0.1 * extent) << "frame " << f << " " << p.name;
    }
  }
  EXPECT_EQ(lifted, track["lifted"].get<int>());
  const auto summary = topopose::io::readJsonFile(dir + "/out/summary.json");
  for (const char* s : {"matched", "partial", "aborted"})
    EXPECT_EQ(summary["by_status"][s].get<int>(), by_status[s]) << s << ": " << summary.dump(1);
  // Again without lifting: they are ambiguous again, and counted so.
  ASSERT_EQ(runTopopose("track " + dir + "/out --lift-margin 0", dir), 0) << stderrOf(dir);
  EXPECT_EQ(topopose::io::readJsonFile(dir + "/out/track.json")["lifted"], 0);
  int now_ambiguous = 0;
  for (int f = 0; f < frames; ++f)
    now_ambiguous += topopose::io::readResult(dir + "/out/frames/" + std::to_string(f) + ".json").reason ==
                     topopose::AbortReason::Ambiguous;
  EXPECT_EQ(now_ambiguous, ambiguous + lifted);
  EXPECT_EQ(topopose::io::readJsonFile(dir + "/out/summary.json")["by_status"]["aborted"].get<int>(),
            by_status["aborted"] + lifted);
}
