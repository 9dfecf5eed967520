// Every example that a command's --help prints runs as printed: the test
// copies each one (joining continued lines) and runs it with /bin/sh in a
// folder that holds what the examples name (synthetic captures, clouds,
// a depth rig, BVH takes from ../shared/data), in an order where each
// example's inputs exist (synth before hull before skeletonize ...).
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/files.h"

#include "test_support.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <algorithm>

namespace fs = std::filesystem;
using topopose::test::runTopopose;

namespace {

// The commands in the order their examples run, as topopose --help lists them.
const std::vector<std::string> kCommands = {"synth", "hull",  "skeletonize", "tree",   "match",
                                            "models", "run",  "eval",        "track",  "export",
                                            "plot",  "render", "demo"};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The example command lines of a --help text: lines that begin with
// "topopose " (after indentation and an optional "then: "), joined with the
// lines they continue on ("\" or "&&" at the end), without a trailing
// "(comment)" set off by spaces.
std::vector<std::string> examplesOf(const std::string& help) {
  std::vector<std::string> out;
  std::istringstream in(help);
  std::string line, pending;
  bool continued = false;
  while (std::getline(in, line)) {
    std::string t = trim(line);
    if (!continued) {
      if (t.rfind("then: ", 0) == 0) t = trim(t.substr(6));
      if (t.rfind("topopose ", 0) != 0) continue;
      pending.clear();
    }
    const auto comment = t.find("   (");
    if (comment != std::string::npos) t = trim(t.substr(0, comment));
    continued = false;
    if (t.size() >= 1 && t.back() == '\\') {
      t = trim(t.substr(0, t.size() - 1));
      continued = true;
    } else if (t.size() >= 2 && t.compare(t.size() - 2, 2, "&&") == 0) {
      continued = true;
    }
    pending += (pending.empty() ? "" : " ") + t;
    if (!continued) out.push_back(pending);
  }
  return out;
}

// A small depth capture: one camera looking at a slab, frame 30 only.
void writeDepthRig(const std::string& dir) {
  fs::create_directories(dir);
  topopose::DepthRig rig;
  topopose::DepthCamera d;
  d.camera.name = "d0";
  d.camera.width = 160;
  d.camera.height = 120;
  d.camera.K << 200, 0, 79.5, 0, 200, 59.5, 0, 0, 1;
  d.depth_scale = 0.001;
  d.depth = "%d.png";
  rig.cameras.push_back(d);
  rig.up = Eigen::Vector3d(0, -1, 0);
  rig.volume_min = Eigen::Vector3d(-0.3, -0.3, 0.8);
  rig.volume_max = Eigen::Vector3d(0.3, 0.3, 1.4);
  topopose::io::writeDepthRig(rig, dir + "/depth_rig.yaml");
}

}  // namespace

TEST(HelpExamples, EveryExampleRunsAsPrinted) {
  TOPOPOSE_REQUIRE_SHARED_DATA("bvh/cmu_131_01.bvh");  // the BVH examples' takes
  const std::string world = topopose::test::scratchDir("world");
  const std::string bin = world + "/bin";
  fs::create_directories(bin);
  fs::create_symlink(TOPOPOSE_BINARY, bin + "/topopose");
  ASSERT_EQ(runTopopose("--help", world), 0);
  const std::string top = slurp(world + "/stdout.txt");
  for (const std::string& c : kCommands) EXPECT_NE(top.find("  " + c + " "), std::string::npos) << c;

  // What the examples name, beyond what earlier examples write.
  fs::copy_file(topopose::test::sharedData("bvh/cmu_131_01.bvh"), world + "/walk.bvh");
  fs::copy_file(topopose::test::sharedData("bvh/cmu_131_01.bvh"), world + "/cmu_131_01.bvh");
  fs::copy_file(topopose::test::sharedData("bvh/cmu_131_02.bvh"), world + "/rig.bvh");
  fs::copy_file(topopose::test::sharedData("bvh/mixamo_fingers.bvh"), world + "/dancer.bvh");
  std::ofstream(world + "/rig_joints.json") << R"({"head": "Head", "hand_l": "lhand"})";
  fs::copy_file(topopose::test::projectData("models/human.json"), world + "/my_model.json");
  writeDepthRig(world + "/hand");
  {
    // The depth frame: a 40x40 px slab 1 m away (16-bit millimetres).
    cv::Mat depth(120, 160, CV_16U, cv::Scalar(0));
    depth(cv::Rect(60, 40, 40, 40)).setTo(1000);
    ASSERT_TRUE(cv::imwrite(world + "/hand/30.png", depth));
  }
  // A volume from another tool: a 6-voxel cube of 1 cm voxels, no lattice line.
  {
    std::ostringstream pts;
    int n = 0;
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 6; ++y)
        for (int z = 0; z < 6; ++z, ++n) pts << 0.01 * x << " " << 0.01 * y << " " << 0.01 * z << "\n";
    std::ofstream(world + "/scan_voxels.pcd")
        << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << n
        << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA ascii\n" << pts.str();
  }

  const std::string env = "cd '" + world + "' && PATH='" + bin + "':\"$PATH\" ";
  auto sh = [&](const std::string& cmd) {
    const std::string full = env + "&& ( " + cmd + " ) >'" + world + "/ex.out' 2>'" + world + "/ex.err'";
    return std::system(full.c_str());
  };
  ASSERT_EQ(sh("true"), 0);
  int ran = 0;
  for (const std::string& c : kCommands) {
    ASSERT_EQ(runTopopose(c + " --help", world), 0) << c;
    std::vector<std::string> examples = examplesOf(slurp(world + "/stdout.txt"));
    EXPECT_FALSE(examples.empty()) << c << " --help prints no example";
    if (c == "hull") {
      // Clouds for the cloud examples: hulls of the capture's frames.
      ASSERT_EQ(sh("topopose hull --rig capture/rig.yaml --frame 1 --grid 64 --out scan.pcd && "
                   "cp scan.pcd frame.pcd && cp scan.pcd a.pcd && cp scan.pcd b0.pcd && "
                   "topopose hull --rig capture/rig.yaml --frame 2 --grid 64 --out b1.pcd"),
                0)
          << slurp(world + "/ex.err");
    }
    if (c == "match") fs::copy_file(world + "/tree.json", world + "/t.json", fs::copy_options::overwrite_existing);
    if (c == "run") {
      // Each run example writes `out` afresh (a resume with other settings
      // is refused, rightly); the first one, on the human capture, last.
      std::rotate(examples.begin(), examples.begin() + 1, examples.end());
    }
    if (c == "render") {
      ASSERT_EQ(sh("topopose synth --model human --poses 13 --cameras 6 --out c13 && topopose run --rig "
                   "c13/rig.yaml --model human --grid 40 --frames 12:12 --save-stages --quiet --out OUT"),
                0)
          << slurp(world + "/ex.err");
    }
    for (const std::string& e : examples) {
      if (c == "run") std::filesystem::remove_all(world + "/out");
      SCOPED_TRACE(e);
      EXPECT_EQ(sh(e), 0) << slurp(world + "/ex.err");
      ++ran;
    }
  }
  EXPECT_GE(ran, 30);
}

// The options run shares with a stage command read the same in both --help
// texts: one name, one help, one range (they are registered once).
TEST(HelpTexts, StageOptionsOfRunAreTheStageCommands) {
  const std::string dir = topopose::test::scratchDir("stage_options");
  auto block = [&](const std::string& command, const std::string& option) {
    EXPECT_EQ(runTopopose(command + " --help", dir), 0) << command;
    std::istringstream help(slurp(dir + "/stdout.txt"));
    std::string line, out;
    bool in = false;
    while (std::getline(help, line)) {
      const std::string t = trim(line);
      if (t.rfind("--", 0) == 0) in = t.rfind(option + " ", 0) == 0;
      else if (t.empty() || t[0] == '[' || line[0] != ' ') in = false;  // a group's title
      if (in) out += t + "\n";
    }
    return out;
  };
  const std::vector<std::pair<std::string, std::string>> shared = {
      {"hull", "--grid"},      {"hull", "--closing"},       {"hull", "--thickness"},
      {"hull", "--box"},       {"hull", "--drop-planes"},        {"skeletonize", "--persistence"},
      {"tree", "--on-cycle"}};
  for (const auto& [command, option] : shared) {
    const std::string in_run = block("run", option);
    ASSERT_FALSE(in_run.empty()) << option;
    EXPECT_EQ(block(command, option), in_run) << command << " " << option;
  }
  // Clouds only, in both.
  for (const std::string command : {"run --model human --out o", "hull --out h.pcd"}) {
    EXPECT_EQ(runTopopose(command + " --rig x.yaml --drop-planes", dir), 1) << command;
    EXPECT_NE(slurp(dir + "/stderr.txt").find("--drop-planes: only with --cloud"), std::string::npos)
        << slurp(dir + "/stderr.txt");
  }
  // One range: 9 is too wide a closing for both.
  EXPECT_EQ(runTopopose("hull --rig x.yaml --closing 9 --out h.pcd", dir), 1);
  EXPECT_NE(slurp(dir + "/stderr.txt").find("--closing"), std::string::npos) << slurp(dir + "/stderr.txt");
}
