// End to end: `topopose synth` writes captures, `topopose run` labels them,
// `topopose eval` scores them against the ground truth the synth wrote.
#include "topopose/io/result_io.h"

#include "test_support.h"
#include "topopose/pipeline/grid_fit.h"

#include <gtest/gtest.h>
#include <pcl/common/common.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using topopose::test::runTopopose;

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
std::string stderrOf(const std::string& dir) { return readText(dir + "/stderr.txt"); }
std::string stdoutOf(const std::string& dir) { return readText(dir + "/stdout.txt"); }

// One synthetic capture per model and test process (ctest runs every test
// in its own process, several at once: they must not share a folder).
class EndToEnd : public ::testing::Test {
 protected:
  static std::string root() {
    return (fs::temp_directory_path() / "topopose-tests" / ("e2e-" + std::to_string(::getpid())))
        .string();
  }
  static std::string capture(const std::string& model) {
    const std::string dir = root() + "/" + model;
    if (!fs::exists(dir + "/rig.yaml")) {
      fs::create_directories(root());
      const int rc = runTopopose("synth --model " + model + " --poses 4 --cameras 8 --seed 5 --out " + dir,
                                 root());
      EXPECT_EQ(rc, 0) << stderrOf(root());
    }
    return dir;
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }
};

nlohmann::ordered_json readJson(const std::string& path) { return topopose::io::readJsonFile(path); }

// A result file without its timings, for byte comparisons across runs.
std::string withoutTimings(const std::string& path) {
  auto j = readJson(path);
  j.erase("timings_ms");
  return j.dump();
}

}  // namespace

TEST_F(EndToEnd, HumanCaptureIsLabelledWithinTolerance) {
  const std::string cap = capture("human");
  const std::string out = topopose::test::scratchDir("human");
  // The default grid: at 64 (3.7 cm voxels) the unclosed hull of one of
  // these poses has an arm too thin to keep, and its hypothesis wins.
  ASSERT_EQ(runTopopose("run --rig " + cap + "/rig.yaml --model human --grid 100 --out " + out, out), 0)
      << stderrOf(out);
  ASSERT_EQ(runTopopose("eval --results " + out + " --truth " + cap + "/truth", out), 0)
      << stderrOf(out);
  const auto eval = readJson(out + "/eval.json");
  EXPECT_EQ(eval["frames"], 4);
  EXPECT_GE(eval["matched"].get<int>(), 3) << eval.dump(2);
  EXPECT_EQ(eval["false_positives"], 0) << eval.dump(2);
  // Every matched frame names the seven parts of the model.
  for (int f = 0; f < 4; ++f) {
    const auto r = topopose::io::readResult(out + "/frames/" + std::to_string(f) + ".json");
    if (!r.matched) continue;
    std::set<std::string> names;
    for (const auto& p : r.parts) names.insert(p.name);
    EXPECT_EQ(names, (std::set<std::string>{"head", "neck", "pelvis", "hand_l", "hand_r", "foot_l",
                                            "foot_r"}));
  }
  const auto summary = readJson(out + "/summary.json");
  EXPECT_EQ(summary["frames"], 4);
  EXPECT_EQ(stderrOf(out).find("note:"), std::string::npos) << stderrOf(out);  // 8 views
}

// A rig of fewer than 8 silhouette cameras: the run says, before its frames,
// that such hulls are often labelled wrongly, with the measured rates (not
// with --quiet).
TEST_F(EndToEnd, AFewViewRigIsSaidToGiveWrongLabelsOften) {
  const std::string cap = topopose::test::scratchDir("four");
  ASSERT_EQ(runTopopose("synth --model human --poses 1 --cameras 4 --seed 2 --out " + cap, cap), 0)
      << stderrOf(cap);
  const std::string out = topopose::test::scratchDir("four-out");
  const std::string args = "run --rig " + cap + "/rig.yaml --model human --grid 40 --out " + out;
  ASSERT_EQ(runTopopose(args, out), 0) << stderrOf(out);
  const std::string said = stderrOf(out);
  EXPECT_NE(said.find("topopose run: note: 4 view(s): a visual hull of so few silhouettes"),
            std::string::npos)
      << said;
  EXPECT_NE(said.find("23 of 35 with 4 cameras"), std::string::npos) << said;
  EXPECT_LT(said.find("note:"), said.find("frame 0"));
  // The last line counts the frames by status.
  const auto r = topopose::io::readResult(out + "/frames/0.json");
  const std::string counts = std::string("1 frame(s) computed (") + (r.matched ? "1" : "0") +
                             " matched, " + (r.partial ? "1" : "0") + " partial, " +
                             (r.matched || r.partial ? "0" : "1") + " aborted)";
  EXPECT_NE(said.find(counts), std::string::npos) << said;
  ASSERT_EQ(runTopopose(args + " --force --quiet", out), 0) << stderrOf(out);
  EXPECT_EQ(stderrOf(out).find("note:"), std::string::npos) << stderrOf(out);
}

TEST_F(EndToEnd, HandFingersComeInTheRightOrder) {
  const std::string cap = capture("hand");
  const std::string out = topopose::test::scratchDir("hand");
  ASSERT_EQ(runTopopose("run --rig " + cap + "/rig.yaml --model hand --grid 64 --out " + out, out), 0)
      << stderrOf(out);
  ASSERT_EQ(runTopopose("eval --results " + out + " --truth " + cap + "/truth", out), 0);
  const auto eval = readJson(out + "/eval.json");
  EXPECT_GE(eval["matched"].get<int>(), 2) << eval.dump(2);
  // A mirror labelling (thumb <-> little) would put two fingers out of place.
  EXPECT_LE(eval["false_positives"].get<int>(), eval["matched"].get<int>() / 2) << eval.dump(2);
}

// The left hand on the hip, 9 views: the visual hull is thin all along the
// arm, which makes a loop with the torso. Of the ways to cut it, the model
// keeps the one that leaves the arm whole on the shoulders' junction, at
// every grid size (cutting by thickness alone hung the hand on the hip or
// ended the arm at the elbow at 56, 64, 90 and 128). The synthetic hand sinks
// about 1 cm into the hip, so the arm's end is at the wrist: about 0.15 m
// from the hand's tip, 0.2 m at worst. The cut is what is tested, on the
// 1-voxel closing: with the default hypotheses (closings 0, 1 and 2), the
// unclosed hull wins at grids 56 and 90 with the hand on the wrong vertex.
TEST_F(EndToEnd, HandOnHipKeepsTheArmOnTheShouldersAtEveryGrid) {
  const std::string cap = root() + "/hand_on_hip";
  fs::create_directories(root());
  ASSERT_EQ(runTopopose("synth --model human --pose hand_on_hip --poses 1 --cameras 9 --seed 1 --out " + cap,
                        root()),
            0)
      << stderrOf(root());
  const auto truth = readJson(cap + "/truth/0.json");
  for (int grid : {56, 64, 80, 90, 100, 128}) {
    SCOPED_TRACE("grid " + std::to_string(grid));
    const std::string out = topopose::test::scratchDir("hip" + std::to_string(grid));
    ASSERT_EQ(runTopopose("run --rig " + cap + "/rig.yaml --model human --closing 1 --grid " +
                              std::to_string(grid) + " --out " + out,
                          out),
              0)
        << stderrOf(out);
    const auto r = topopose::io::readResult(out + "/frames/0.json");
    ASSERT_TRUE(r.matched) << r.message;
    EXPECT_GE(r.cycles_broken, 1);
    std::map<std::string, const topopose::LabelledPart*> part;
    for (const auto& p : r.parts) part[p.name] = &p;
    ASSERT_TRUE(part.count("hand_l") && part.count("hand_r") && part.count("neck"));
    ASSERT_TRUE(r.tree.has_value());
    // Left and right are told apart by the evaluation's set rule: the hand
    // on the hip is whichever labelled hand is nearer to it.
    const auto& t = truth["parts"]["hand_l"];
    const Eigen::Vector3d truth_hand(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
    const topopose::LabelledPart* hand = part["hand_l"];
    if ((part["hand_r"]->position - truth_hand).norm() < (hand->position - truth_hand).norm())
      hand = part["hand_r"];
    std::vector<int> next;
    for (const auto& e : r.tree->edges) {
      if (e.a == hand->vertex) next.push_back(e.b);
      if (e.b == hand->vertex) next.push_back(e.a);
    }
    EXPECT_EQ(next, std::vector<int>{part["neck"]->vertex}) << "the hand hangs from elsewhere";
    EXPECT_LE((hand->position - truth_hand).norm(), 0.21);
  }
}

TEST_F(EndToEnd, ThreadCountDoesNotChangeResultsAndRunsResume) {
  const std::string cap = capture("human");
  const std::string one = topopose::test::scratchDir("t1"), two = topopose::test::scratchDir("t2");
  const std::string args = "run --rig " + cap + "/rig.yaml --model human --grid 48 --quiet --out ";
  ASSERT_EQ(runTopopose(args + one + " --threads 1", one), 0) << stderrOf(one);
  ASSERT_EQ(runTopopose(args + two + " --threads 2", two), 0) << stderrOf(two);
  for (int f = 0; f < 4; ++f) {
    const std::string name = "/frames/" + std::to_string(f) + ".json";
    EXPECT_EQ(withoutTimings(one + name), withoutTimings(two + name)) << "frame " << f;
  }
  // Resume: existing results are kept (same bytes, timings included) unless --force.
  const std::string before = topopose::io::readJsonFile(one + "/frames/2.json").dump();
  fs::remove(one + "/frames/1.json");
  ASSERT_EQ(runTopopose("run --rig " + cap + "/rig.yaml --model human --grid 48 --out " + one, one), 0);
  EXPECT_NE(stderrOf(one).find("3 frame(s) already have a result"), std::string::npos) << stderrOf(one);
  EXPECT_TRUE(fs::exists(one + "/frames/1.json"));
  EXPECT_EQ(topopose::io::readJsonFile(one + "/frames/2.json").dump(), before);
}

TEST_F(EndToEnd, ShardsRunWithGnuParallelUnionToASingleRun) {
  if (std::system("parallel --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "GNU parallel is not installed (scripts/install-deps installs it)";
  const std::string cap = capture("human");
  const std::string single = topopose::test::scratchDir("single"), sharded = topopose::test::scratchDir("sharded");
  const std::string args = "run --rig " + cap + "/rig.yaml --model human --grid 40 --quiet --threads 1 --out ";
  ASSERT_EQ(runTopopose(args + single, single), 0);
  const std::string cmd = "parallel -j2 --halt now,fail=1 '" + std::string(TOPOPOSE_BINARY) + "' " + args +
                          sharded + " --shard {}/3 ::: 1 2 3 >" + sharded + "/parallel.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // Shards leave the sequence pass to `topopose track`, once all are done.
  EXPECT_FALSE(fs::exists(sharded + "/track.json"));
  EXPECT_TRUE(fs::exists(single + "/track.json"));
  ASSERT_EQ(runTopopose("track " + sharded, sharded), 0);
  EXPECT_EQ(readJson(single + "/track.json").dump(), readJson(sharded + "/track.json").dump());
  std::set<std::string> a, b;
  for (const auto& e : fs::directory_iterator(single + "/frames")) a.insert(e.path().filename());
  for (const auto& e : fs::directory_iterator(sharded + "/frames")) b.insert(e.path().filename());
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.size(), 4u);
  for (const auto& name : a)
    EXPECT_EQ(withoutTimings(single + "/frames/" + name), withoutTimings(sharded + "/frames/" + name));
}

namespace {

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

// What a run cannot start from is refused before any frame (exit 1, nothing
// written): a cloud file that is not there, a rig whose patterns match no
// file, frames beyond the capture, no --model.
TEST_F(EndToEnd, RunRefusesAnInputItCannotStartFrom) {
  const std::string cap = capture("human");
  const std::string dir = topopose::test::scratchDir("refuse");
  std::ofstream(dir + "/bad_rig.yaml") << replaceAll(readText(cap + "/rig.yaml"), "/%06d.png", "/x%06d.png");
  fs::copy_file(cap + "/rig.yaml", dir + "/rig.yaml");  // its patterns are relative to the yaml
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"run --cloud " + dir + "/nothere.pcd --model human", dir + "/nothere.pcd: no such file"},
      {"run --cloud " + cap + "/truth/0.json," + dir + "/nothere.pcd --model human", "nothere.pcd"},
      {"run --rig " + dir + "/bad_rig.yaml --model human",
       dir + "/bad_rig.yaml: none of its frames 0..3 has a file for every camera"},
      {"run --rig " + dir + "/rig.yaml --model human",
       "none of its frames 0..3 has a file for every camera"},
      {"run --rig " + cap + "/rig.yaml --model human --frames 2:9",
       "--frames 2:9: beyond the capture: the capture's frames are 0..3 (4 frames)"},
      {"run --rig " + cap + "/rig.yaml", "--model is required"},
      {"demo --grid 7", "--grid: Value 7 not in range 8 to 1024"},
      {"run --rig " + cap + "/rig.yaml --model human --grid fine",
       "--grid: expected auto or a whole number in 8..1024, got \"fine\""},
      {"run --rig " + cap + "/rig.yaml --model human --grid 7",
       "--grid: expected auto or a whole number in 8..1024, got \"7\""},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(runTopopose(c.args + " --out " + dir + "/o", dir), 1) << c.args;
    EXPECT_NE(stderrOf(dir).find(c.needle), std::string::npos) << c.args << "\n" << stderrOf(dir);
    EXPECT_FALSE(fs::exists(dir + "/o/frames")) << c.args;
  }
}

// The default grid is auto: each frame at grid 100 first, fitted again only
// when its end limbs come out too thin or too thick. A capture whose volume
// is drawn around the subject keeps grid 100 (the same results as --grid
// 100, which records no fit); in a room 2.5 times as large the limbs are too
// thin at 100, so each frame is made again on a finer grid, and labelled as
// well as in the tight volume.
TEST_F(EndToEnd, TheDefaultGridIsFittedToTheSubject) {
  const std::string tight = capture("human");
  const std::string room = topopose::test::scratchDir("room");
  ASSERT_EQ(runTopopose("synth --model human --poses 4 --cameras 8 --seed 5 --volume-scale 2.5 --quiet --out " +
                            room + "/cap",
                        room),
            0)
      << stderrOf(room);
  auto runOn = [&](const std::string& cap, const std::string& extra, const std::string& out) {
    EXPECT_EQ(runTopopose("run --rig " + cap + "/rig.yaml --model human --quiet --no-track " + extra +
                              " --out " + out,
                          room),
              0)
        << stderrOf(room);
  };
  runOn(tight, "", room + "/auto");
  runOn(tight, "--grid 100", room + "/100");
  runOn(room + "/cap", "", room + "/room");
  int tight_matched = 0, room_matched = 0;
  for (int f = 0; f < 4; ++f) {
    const std::string name = "/frames/" + std::to_string(f) + ".json";
    const auto a = readJson(room + "/auto" + name), fixed = readJson(room + "/100" + name),
               r = readJson(room + "/room" + name);
    EXPECT_EQ(a["settings"]["grid"], "auto");
    EXPECT_EQ(fixed["settings"]["grid"], 100);
    EXPECT_FALSE(fixed["grid"].contains("fitted"));
    ASSERT_TRUE(a["grid"].contains("fitted")) << a["grid"].dump();
    EXPECT_EQ(a["grid"]["fitted"]["first_grid"], 100);
    const double radius = a["grid"]["fitted"]["limb_radius"].get<double>();
    EXPECT_GE(radius, topopose::pipeline::kThinLimbs) << "frame " << f;
    EXPECT_LE(radius, topopose::pipeline::kThickLimbs) << "frame " << f;
    EXPECT_EQ(a["grid"]["dims"], fixed["grid"]["dims"]);
    EXPECT_EQ(a["parts"], fixed["parts"]) << "frame " << f;
    EXPECT_EQ(r["grid"]["fitted"]["first_grid"], 100);
    EXPECT_LT(r["grid"]["fitted"]["limb_radius"].get<double>(), topopose::pipeline::kThinLimbs);
    const int dims = std::max({r["grid"]["dims"][0].get<int>(), r["grid"]["dims"][1].get<int>(),
                               r["grid"]["dims"][2].get<int>()});
    EXPECT_GT(dims, 180) << "frame " << f;
    EXPECT_TRUE(r["timings_ms"].contains("first"));
    tight_matched += a["status"] == "matched";
    room_matched += r["status"] == "matched";
  }
  EXPECT_GE(tight_matched, 3);
  EXPECT_GE(room_matched, tight_matched);
  // And right: every matched frame of the room within tolerance of the truth.
  ASSERT_EQ(runTopopose("eval --results " + room + "/room --truth " + room + "/cap/truth", room), 0)
      << stderrOf(room);
  const auto scores = readJson(room + "/room/eval.json");
  EXPECT_EQ(scores["matched"], room_matched);
  EXPECT_EQ(scores["false_positives"], 0) << scores.dump();
  // The hull command fits its grid alike, and says so.
  ASSERT_EQ(runTopopose("hull --rig " + room + "/cap/rig.yaml --frame 0 --out " + room + "/hull.pcd", room), 0)
      << stderrOf(room);
  EXPECT_NE(stdoutOf(room).find("voxels in radius at grid 100, made again at grid"), std::string::npos)
      << stdoutOf(room);
}

// Every result records the settings that made it; a resume keeps only the
// results this run would have made (any other is refused, naming what
// differs, unless --force) and tries again the frames whose input could not
// be read.
TEST_F(EndToEnd, ResumeKeepsOnlyResultsMadeWithTheSameSettings) {
  const std::string src = capture("human");
  const std::string cap = topopose::test::scratchDir("cap"), out = topopose::test::scratchDir("out");
  fs::copy(src, cap, fs::copy_options::recursive);
  const std::string args = "run --rig " + cap + "/rig.yaml --model human --quiet --threads 1 --out " + out;
  ASSERT_EQ(runTopopose(args + " --grid 40", out), 0) << stderrOf(out);
  const auto result = readJson(out + "/frames/0.json");
  ASSERT_TRUE(result.contains("settings")) << result.dump(2);
  EXPECT_EQ(result["settings"]["grid"], 40);
  EXPECT_EQ(result["settings"]["model"], "human");
  EXPECT_EQ(result["settings"]["input"]["rig"], fs::canonical(cap + "/rig.yaml").string());
  const auto summary = readJson(out + "/summary.json");
  EXPECT_EQ(summary["settings"], result["settings"]);
  EXPECT_EQ(summary["settings_vary"], nlohmann::ordered_json::array());

  const std::string before = readJson(out + "/frames/2.json").dump();
  EXPECT_EQ(runTopopose(args + " --grid 48", out), 1);
  EXPECT_NE(stderrOf(out).find("already holds 4 result(s) this run would not have made"), std::string::npos)
      << stderrOf(out);
  EXPECT_NE(stderrOf(out).find("it was made with grid 40 (this run: 48)"), std::string::npos) << stderrOf(out);
  EXPECT_NE(stderrOf(out).find("--force"), std::string::npos) << stderrOf(out);
  EXPECT_EQ(readJson(out + "/frames/2.json").dump(), before);
  EXPECT_EQ(runTopopose(args + " --grid 40 --min-limb-ratio 0.5", out), 1);
  EXPECT_NE(stderrOf(out).find("min_limb_ratio 0.65 (this run: 0.5)"), std::string::npos) << stderrOf(out);
  EXPECT_EQ(result["settings"]["complete_threshold"], 0.7);
  EXPECT_EQ(runTopopose(args + " --grid 40 --complete-threshold 2", out), 1);
  EXPECT_NE(stderrOf(out).find("complete_threshold 0.7 (this run: 2.0)"), std::string::npos) << stderrOf(out);

  // A frame whose silhouette was missing is tried again once it is there.
  const std::string sil = cap + "/cam00/000001.png";
  fs::rename(sil, sil + ".away");
  ASSERT_EQ(runTopopose(args + " --grid 40 --force", out), 0) << stderrOf(out);
  EXPECT_EQ(readJson(out + "/frames/1.json")["reason"], "input_error");
  fs::rename(sil + ".away", sil);
  ASSERT_EQ(runTopopose("run --rig " + cap + "/rig.yaml --model human --threads 1 --grid 40 --out " + out, out), 0);
  EXPECT_NE(stderrOf(out).find("3 frame(s) already have a result"), std::string::npos) << stderrOf(out);
  EXPECT_NE(stderrOf(out).find("1 frame(s) had an input error: tried again"), std::string::npos) << stderrOf(out);
  EXPECT_NE(readJson(out + "/frames/1.json")["reason"], "input_error");

  // A forced re-run of some frames with other settings: the summary says
  // which settings its results do not share.
  ASSERT_EQ(runTopopose(args + " --grid 48 --frames 0:1 --force", out), 0) << stderrOf(out);
  const auto mixed = readJson(out + "/summary.json");
  EXPECT_EQ(mixed["settings_vary"], nlohmann::ordered_json::array({"grid"})) << mixed.dump(2);
  EXPECT_FALSE(mixed["settings"].contains("grid"));
  EXPECT_EQ(mixed["settings"]["model"], "human");
}

// Clouds: a second, smaller subject is dropped and the result says so;
// --box keeps the first alone; a cloud merged with itself gives the same
// hull; an organized cloud's up is its sensor's.
TEST_F(EndToEnd, CloudsOfSeveralSubjectsBoxesMergesAndSensorUp) {
  const std::string cap = capture("human");
  const std::string dir = topopose::test::scratchDir("clouds");
  ASSERT_EQ(runTopopose("hull --rig " + cap + "/rig.yaml --frame 0 --grid 64 --out " + dir + "/one.pcd", dir), 0)
      << stderrOf(dir);
  pcl::PointCloud<pcl::PointXYZ> one, two;
  ASSERT_EQ(pcl::io::loadPCDFile(dir + "/one.pcd", one), 0);
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(one, lo, hi);
  two = one;
  // A child-sized copy (half the size) 1.5 m to the side.
  for (const auto& p : one.points)
    two.push_back(pcl::PointXYZ(lo.x() + 0.5f * (p.x - lo.x()) + 1.5f + (hi.x() - lo.x()),
                                lo.y() + 0.5f * (p.y - lo.y()), lo.z() + 0.5f * (p.z - lo.z())));
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/two.pcd", two), 0);

  const std::string run = "run --model human --quiet --no-track --cloud ";
  ASSERT_EQ(runTopopose(run + dir + "/one.pcd --out " + dir + "/a", dir), 0) << stderrOf(dir);
  const auto a = readJson(dir + "/a/frames/0.json");
  const std::string several = "the largest of several shapes is labelled";
  EXPECT_EQ(a["message"].get<std::string>().find(several), std::string::npos) << a["message"];

  ASSERT_EQ(runTopopose(run + dir + "/two.pcd --out " + dir + "/b", dir), 0) << stderrOf(dir);
  const auto b = readJson(dir + "/b/frames/0.json");
  EXPECT_GE(b["dropped"]["components"].get<int>(), 1) << b.dump(2);
  if (b["status"] != "aborted") {
    EXPECT_NE(b["message"].get<std::string>().find(several), std::string::npos) << b["message"];
  }

  std::ostringstream box;
  box << lo.x() - 0.1 << "," << lo.y() - 0.1 << "," << lo.z() - 0.1 << "," << hi.x() + 0.1 << ","
      << hi.y() + 0.1 << "," << hi.z() + 0.1;
  ASSERT_EQ(runTopopose(run + dir + "/two.pcd --box " + box.str() + " --out " + dir + "/c", dir), 0)
      << stderrOf(dir);
  const auto c = readJson(dir + "/c/frames/0.json");
  EXPECT_EQ(c["message"].get<std::string>().find(several), std::string::npos) << c["message"];
  EXPECT_LT(c["dropped"]["voxels"].get<int>(), b["dropped"]["voxels"].get<int>()) << c.dump(2);
  EXPECT_EQ(c["settings"]["box"].size(), 6u);
  EXPECT_EQ(runTopopose("run --model human --rig " + cap + "/rig.yaml --box " + box.str() + " --out " + dir + "/x", dir),
            1);
  EXPECT_NE(stderrOf(dir).find("--box: only with --cloud"), std::string::npos) << stderrOf(dir);

  // The same file twice in one frame (overlapping sensors): the same hull.
  ASSERT_EQ(runTopopose(run + dir + "/one.pcd," + dir + "/one.pcd --out " + dir + "/d", dir), 0)
      << stderrOf(dir);
  const auto d = readJson(dir + "/d/frames/0.json");
  EXPECT_EQ(d["grid"], a["grid"]);
  EXPECT_EQ(d["status"], a["status"]);
  EXPECT_EQ(d["parts"], a["parts"]);
  EXPECT_EQ(d["tree"], a["tree"]);

  // One sensor's organized frame in its camera frame: up is -y.
  pcl::PointCloud<pcl::PointXYZ> organized(4, 3, pcl::PointXYZ(0, 0, 2));
  for (std::size_t i = 0; i < organized.size(); ++i)
    organized[i].x = 0.01f * static_cast<float>(i % 4), organized[i].y = 0.01f * static_cast<float>(i / 4);
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir + "/kinect.pcd", organized), 0);
  ASSERT_EQ(runTopopose(run + dir + "/kinect.pcd --out " + dir + "/e", dir), 0) << stderrOf(dir);
  EXPECT_EQ(readJson(dir + "/e/frames/0.json")["settings"]["up"], nlohmann::ordered_json::parse("[0.0,-1.0,0.0]"));
  ASSERT_EQ(runTopopose(run + dir + "/kinect.pcd --up 0,0,1 --out " + dir + "/f", dir), 0) << stderrOf(dir);
  EXPECT_EQ(readJson(dir + "/f/frames/0.json")["settings"]["up"], nlohmann::ordered_json::parse("[0.0,0.0,1.0]"));
}

// A mistyped option or command gets the likely one.
TEST(Cli, MistypedOptionsAndCommandsGetASuggestion) {
  const std::string dir = topopose::test::scratchDir("typo");
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"run --rig r.yaml --modle human --out o", "no option --modle; did you mean --model?"},
      {"run --rig r.yaml --model human --gird 64 --out o", "did you mean --grid?"},
      {"run --rgi r.yaml --model human --out o", "did you mean --rig?"},
      {"run --rig r.yaml --model human --snapshot --out o", "did you mean --snapshots?"},
      {"eval --results o --truht t", "did you mean --truth?"},
      {"rnu --rig r.yaml", "unknown command \"rnu\"; did you mean run?"},
      {"trak o", "did you mean track?"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(runTopopose(c.args, dir), 1) << c.args;
    EXPECT_NE(stderrOf(dir).find(c.needle), std::string::npos) << c.args << "\n" << stderrOf(dir);
  }
  EXPECT_EQ(runTopopose("run --rig r.yaml --model human --zzzzzz 1 --out o", dir), 1);
  EXPECT_NE(stderrOf(dir).find("no option --zzzzzz (topopose run --help lists them)"), std::string::npos)
      << stderrOf(dir);
}

namespace {

// Starts `topopose args` as a child (stdout and stderr to files in out_dir);
// the returned pid is topopose's own (the shell execs it).
pid_t startTopopose(const std::string& args, const std::string& out_dir) {
  const std::string cmd = std::string("exec \"") + TOPOPOSE_BINARY + "\" " + args + " >\"" + out_dir +
                          "/stdout.txt\" 2>\"" + out_dir + "/stderr.txt\"";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

std::vector<std::string> resultFiles(const std::string& out) {
  std::vector<std::string> names;
  if (!fs::is_directory(out + "/frames")) return names;
  for (const auto& e : fs::directory_iterator(out + "/frames")) {
    const std::string name = e.path().filename().string();
    if (name[0] != '.' && e.path().extension() == ".json") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> temporaries(const std::string& out) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(out))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      names.push_back(e.path().string());
  return names;
}

}  // namespace

// A run stopped part-way by a signal (Ctrl-C: SIGINT; a scheduler: SIGTERM;
// the out-of-memory killer or a scheduler's last word: SIGKILL) leaves only
// whole results, and the same command again finishes it with the results of
// a run never stopped. SIGINT and SIGTERM are caught: the frames running
// finish, nothing is left half-written, the log says the run can be
// resumed and the exit status is the shell's for that signal (130, 143).
TEST_F(EndToEnd, ARunStoppedBySignalResumesToTheResultsOfACleanRun) {
  const std::string cap = root() + "/ten";
  fs::create_directories(root());
  ASSERT_EQ(runTopopose("synth --model human --poses 10 --cameras 6 --seed 3 --out " + cap, root()), 0)
      << stderrOf(root());
  const std::string args =
      "run --rig " + cap + "/rig.yaml --model human --grid 40 --threads 1 --quiet --out ";
  const std::string clean = topopose::test::scratchDir("clean");
  ASSERT_EQ(runTopopose(args + clean, clean), 0) << stderrOf(clean);
  ASSERT_EQ(resultFiles(clean).size(), 10u);

  for (const int sig : {SIGINT, SIGTERM, SIGKILL}) {
    SCOPED_TRACE(strsignal(sig));
    const std::string out = topopose::test::scratchDir("sig" + std::to_string(sig));
    const pid_t pid = startTopopose(args + out, out);
    ASSERT_GT(pid, 0);
    // Part-way: once the first result is written. The bound only keeps a
    // broken tool from hanging the test.
    for (int i = 0; i < 60000 && resultFiles(out).empty(); ++i) ::usleep(2000);
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const std::size_t written = resultFiles(out).size();
    ASSERT_GE(written, 1u);
    ASSERT_LT(written, 10u) << "the run ended before the signal: not a test of stopping";
    if (sig == SIGKILL) {
      EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    } else {
      ASSERT_TRUE(WIFEXITED(status)) << "killed instead of stopping cleanly";
      EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
      const std::string err = stderrOf(out);
      EXPECT_NE(err.find(std::string("stopped by ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT")),
                std::string::npos)
          << err;
      EXPECT_NE(err.find("the same command again resumes the run"), std::string::npos) << err;
      EXPECT_EQ(temporaries(out), std::vector<std::string>{});
      EXPECT_TRUE(fs::exists(out + "/summary.json"));
    }
    // Resume: only the missing frames are computed.
    ASSERT_EQ(runTopopose(args + out, out), 0) << stderrOf(out);
    ASSERT_EQ(resultFiles(out), resultFiles(clean));
    for (const std::string& name : resultFiles(clean))
      EXPECT_EQ(withoutTimings(out + "/frames/" + name), withoutTimings(clean + "/frames/" + name))
          << name;
    const auto summary = readJson(out + "/summary.json");
    EXPECT_EQ(summary["frames"], 10);
    EXPECT_EQ(summary["by_status"], readJson(clean + "/summary.json")["by_status"]);
  }
}

// The issue's two cases, from the command line: a PCD declaring 2,000,000,000
// points over 1 kB of data (23 GB before it was checked), and a PNG
// silhouette declaring 30000x30000 pixels for a 640x480 camera (957 MB
// decoded). Each is an aborted frame naming the file, and the tool's peak
// memory stays within 200 MB of what listing its models takes.
TEST(Cli, DeclaredSizesBeyondTheFileAreAbortedFramesInBoundedMemory) {
  const std::string dir = topopose::test::scratchDir("sizes");
  double baseline = 0, peak = 0;
  ASSERT_EQ(topopose::test::runTopoposeMeasured("models", dir, baseline), 0) << stderrOf(dir);
  {
    std::ofstream f(dir + "/big.pcd");
    f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 2000000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2000000000\nDATA ascii\n";
    for (int i = 0; i < 85; ++i) f << "0.5 1.5 2.5\n";
  }
  ASSERT_EQ(topopose::test::runTopoposeMeasured("run --cloud " + dir + "/big.pcd --model human --out " +
                                                    dir + "/cloud",
                                                dir, peak),
            0)
      << stderrOf(dir);
  auto r = topopose::io::readResult(dir + "/cloud/frames/0.json");
  EXPECT_EQ(r.status(), "aborted");
  EXPECT_NE(r.message.find(dir + "/big.pcd: its header declares 2000000000 points"), std::string::npos)
      << r.message;
  EXPECT_LE(peak, baseline + 200) << "baseline " << baseline << " MB";

  auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char((v >> 16) & 0xff), char((v >> 8) & 0xff), char(v & 0xff)};
  };
  std::ofstream(dir + "/0.png", std::ios::binary)
      << std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + "IHDR" + be32(30000) + be32(30000) +
             std::string("\x08\x00\x00\x00\x00", 5) + be32(0) + be32(900000) + "IDAT" +
             std::string(900000, '\x78');
  std::ofstream(dir + "/rig.yaml")
      << "%YAML:1.0\n---\nvolume:\n   min: [-1., -1., 0.]\n   max: [1., 1., 2.]\nframes: \"0:0\"\n"
         "cameras:\n   - name: cam00\n     image_size: [640, 480]\n"
         "     K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [500., 0., 320., 0., 500., 240., 0., 0., 1.]}\n"
         "     R: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0., 0., 0.]}\n"
         "     t: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0., 0., 3.]}\n"
         "     silhouettes: \"%d.png\"\n";
  ASSERT_EQ(topopose::test::runTopoposeMeasured(
                "run --rig " + dir + "/rig.yaml --model human --out " + dir + "/png", dir, peak),
            0)
      << stderrOf(dir);
  r = topopose::io::readResult(dir + "/png/frames/0.json");
  EXPECT_EQ(r.status(), "aborted");
  EXPECT_NE(r.message.find(dir + "/0.png: image is 30000x30000 (from its header) but camera cam00 "
                                 "declares image_size [640, 480]"),
            std::string::npos)
      << r.message;
  EXPECT_LE(peak, baseline + 200) << "baseline " << baseline << " MB";
}

TEST(Cli, BadInputGivesExitOneAndNamesTheFault) {
  const std::string dir = topopose::test::scratchDir("bad");
  struct Case {
    std::string args, needle;
  };
  // A number beyond double's range in each JSON the tool reads (issue 15).
  std::ofstream(dir + "/huge_tree.json") << R"({"vertices": [{"id": 0, "position": [0, 0, 1e400]}], "edges": []})";
  std::ofstream(dir + "/huge_model.json") << R"({"name": "m", "scale": 1e400})";
  fs::create_directories(dir + "/truth");
  std::ofstream(dir + "/truth/0.json") << R"({"frame": 0, "parts": {"head": [0, 1e400, 0]}})";
  topopose::FrameResult aborted;
  aborted.frame = 0;
  topopose::io::writeResult(aborted, dir + "/res/frames/0.json");
  const std::vector<Case> cases = {
      {"match --model human --tree " + dir + "/huge_tree.json --out " + dir + "/r.json",
       dir + "/huge_tree.json: not valid JSON at line 1, column 44, key \"vertices[0].position[2]\": "
             "number overflow parsing '1e400'"},
      {"run --rig " + dir + "/absent.yaml --model " + dir + "/huge_model.json --out " + dir + "/o",
       dir + "/huge_model.json: not valid JSON at line 1, column 24, key \"scale\": number overflow"},
      {"eval --results " + dir + "/res --truth " + dir + "/truth",
       dir + "/truth/0.json: not valid JSON at line 1, column 36, key \"parts.head[1]\": number overflow"},
      {"run --rig " + dir + "/absent.yaml --model human --out " + dir + "/o", "absent.yaml"},
      {"run --rig " + dir + "/absent.yaml --model nosuchmodel --out " + dir + "/o", "nosuchmodel"},
      {"run --model human --out " + dir + "/o", "rig"},
      {"run --cloud " + dir + "/x.pcd --model human --grid 3 --out " + dir + "/o", "--grid"},
      {"eval --results " + dir + "/none --truth " + dir, "none"},
      {"run --rig a.yaml --model human --shard 5/2 --out " + dir + "/o", "shard"},
      {"frobnicate", "frobnicate"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(runTopopose(c.args, dir), 1) << c.args;
    const std::string err = stderrOf(dir);
    EXPECT_NE(err.find(c.needle), std::string::npos) << c.args << "\n" << err;
  }
}

// Two shards and an unsharded run at once on one folder (a cluster job and
// a user's run overlapping): every run ends well, and once they are done,
// `topopose track` gives the results and summary of one clean run. (The
// unsharded run's own pass may run before the shards are done: the README
// says to run track after them.)
TEST_F(EndToEnd, ConcurrentShardsAndARunOnOneFolderGiveTheCleanResults) {
  const std::string cap = root() + "/concurrent";
  fs::create_directories(root());
  ASSERT_EQ(runTopopose("synth --model human --poses 10 --cameras 6 --seed 4 --out " + cap, root()), 0)
      << stderrOf(root());
  const std::string args = "run --rig " + cap + "/rig.yaml --model human --grid 40 --threads 1 --quiet --out ";
  const std::string clean = topopose::test::scratchDir("clean");
  ASSERT_EQ(runTopopose(args + clean, clean), 0) << stderrOf(clean);

  const std::string out = topopose::test::scratchDir("shared");
  std::vector<std::string> logs;
  std::vector<pid_t> pids;
  for (const std::string& extra : {std::string(" --shard 1/2"), std::string(" --shard 2/2"), std::string()}) {
    const std::string log = topopose::test::scratchDir("log" + std::to_string(pids.size()));
    pids.push_back(startTopopose(args + out + extra, log));
    logs.push_back(log);
  }
  for (std::size_t i = 0; i < pids.size(); ++i) {
    int status = 0;
    ASSERT_EQ(::waitpid(pids[i], &status, 0), pids[i]);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << stderrOf(logs[i]);
  }
  ASSERT_EQ(runTopopose("track " + out, out), 0) << stderrOf(out);
  ASSERT_EQ(resultFiles(out), resultFiles(clean));
  for (const std::string& name : resultFiles(clean))
    EXPECT_EQ(withoutTimings(out + "/frames/" + name), withoutTimings(clean + "/frames/" + name)) << name;
  // track.json says what its own pass changed, which depends on the
  // labelling it found: the rest is the clean run's.
  const auto a = readJson(out + "/track.json"), b = readJson(clean + "/track.json");
  for (const char* key : {"model", "max_gap", "front", "frames", "segments"}) EXPECT_EQ(a[key], b[key]) << key;
  for (std::size_t i = 0; i < b["per_frame"].size(); ++i)
    EXPECT_EQ(a["per_frame"][i]["why"], b["per_frame"][i]["why"]) << i;
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  const auto summary = readJson(out + "/summary.json");
  EXPECT_EQ(summary["frames"], 10);
  EXPECT_EQ(summary["by_status"], readJson(clean + "/summary.json")["by_status"]);
}
