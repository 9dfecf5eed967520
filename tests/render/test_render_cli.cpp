// `topopose render`: a picture from a result file and its volumes, and clear
// refusals of bad input (exit status 1, one line naming what is wrong).
#include "render_test_util.h"
#include "test_support.h"

#include "topopose/io/files.h"
#include "topopose/io/result_io.h"
#include "topopose/io/volume_io.h"

#include <cstdlib>
#include <fstream>

namespace topopose {
namespace {

std::string stderrOf(const std::string& dir) { return io::readTextFile(dir + "/stderr.txt"); }

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
#if defined(TOPOPOSE_SANITIZED)
    // The renderer's child runs Mesa's GL, whose caches live until exit.
    ::setenv("LSAN_OPTIONS", "detect_leaks=0", 1);
#endif
  }
};

TEST_F(RenderCli, MissingResultFileIsAnInputError) {
  const std::string dir = test::scratchDir("cli");
  const std::string missing = dir + "/no_such_result.json";
  EXPECT_EQ(test::runTopopose("render --result \"" + missing + "\" --out \"" + dir + "/p.png\"", dir),
            1);
  const std::string err = stderrOf(dir);
  EXPECT_NE(err.find("no_such_result.json"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line expected: " << err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/p.png"));
}

TEST_F(RenderCli, RendersAResultWithItsHullAndSkeleton) {
  const std::string dir = test::scratchDir("cli");
  const test::CapsuleScene capsule;
  FrameResult r;
  r.frame = 7;
  r.matched = true;
  r.model = "human";
  r.distance = 0.12;
  r.threshold = 2.0;
  r.parts = capsule.parts;
  r.tree = capsule.tree;
  r.grid = GridInfo{capsule.hull.dims(), capsule.hull.voxelSize(), capsule.hull.origin()};
  io::writeResult(r, dir + "/7.json");
  io::writeVolume(capsule.hull, dir + "/hull.pcd");
  io::writeVolume(capsule.skeleton, dir + "/skeleton.pcd");

  // Without a display, and with one that does not answer (the tool must
  // not let VTK abort on it).
  for (const char* display : {static_cast<const char*>(nullptr), ":987"}) {
    SCOPED_TRACE(display ? display : "DISPLAY unset");
    const std::string old = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
    const bool had = std::getenv("DISPLAY") != nullptr;
    if (display)
      ::setenv("DISPLAY", display, 1);
    else
      ::unsetenv("DISPLAY");
    const std::string png = dir + "/seven" + (display ? "_dead" : "_unset") + ".png";
    const int rc = test::runTopopose("render --result \"" + dir + "/7.json\" --hull \"" + dir +
                                         "/hull.pcd\" --skeleton \"" + dir +
                                         "/skeleton.pcd\" --size 320x240 --out \"" + png + "\"",
                                     dir);
    if (had)
      ::setenv("DISPLAY", old.c_str(), 1);
    else
      ::unsetenv("DISPLAY");
    ASSERT_EQ(rc, 0) << stderrOf(dir);
    test::expectShowsCapsule(png, 320, 240);
  }
}

// Drawing is what loads the full tool's render plugin and with it VTK's
// OpenGL rendering (the commands that draw nothing do not:
// tests/app/test_startup.cpp).
TEST_F(RenderCli, DrawingLoadsTheRenderPlugin) {
  const std::string dir = test::scratchDir("plugin");
  const test::CapsuleScene capsule;
  FrameResult r;
  r.matched = true;
  r.parts = capsule.parts;
  r.tree = capsule.tree;
  io::writeResult(r, dir + "/0.json");
  // The loader writes what it maps to ld.<pid>, for every process of the run.
  ::setenv("LD_DEBUG", "files", 1);
  ::setenv("LD_DEBUG_OUTPUT", (dir + "/ld").c_str(), 1);
  const int rc = test::runTopopose(
      "render --result \"" + dir + "/0.json\" --size 64x64 --out \"" + dir + "/p.png\"", dir);
  ::unsetenv("LD_DEBUG");
  ::unsetenv("LD_DEBUG_OUTPUT");
  ASSERT_EQ(rc, 0) << stderrOf(dir);
  std::string log;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().rfind("ld.", 0) == 0)
      log += io::readTextFile(e.path().string());
  EXPECT_NE(log.find("topopose-render.so"), std::string::npos);
  EXPECT_NE(log.find("libvtkRenderingOpenGL2"), std::string::npos);
}

TEST_F(RenderCli, RefusesBadOptionsWithOneClearLine) {
  const std::string dir = test::scratchDir("cli");
  FrameResult r;
  r.frame = 1;
  io::writeResult(r, dir + "/1.json");
  // A PCD from another tool: no lattice in its header, points 0.25 apart.
  std::ofstream(dir + "/foreign.pcd")
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
         "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0 0 0\n0.25 0 0\n0.5 0 0\n";
  const std::string base = "render --result \"" + dir + "/1.json\" --out \"" + dir + "/p.png\" ";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : {Case{"--view sideways", "sideways"}, Case{"--size 10x", "--size"},
                        Case{"--up 0,0", "--up"}, Case{"--opacity 3", "--opacity"},
                        Case{"--hull \"" + dir + "/missing.pcd\"", "missing.pcd: no such file"},
                        Case{"--hull \"" + dir + "/foreign.pcd\"", "give --voxel-size"},
                        Case{"--hull \"" + dir + "/foreign.pcd\" --voxel-size 0.3", "off the lattice"}}) {
    EXPECT_EQ(test::runTopopose(base + c.args, dir), 1) << c.args;
    const std::string err = stderrOf(dir);
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.args << ": " << err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/p.png"));
}

TEST_F(RenderCli, RunDrawsRelabelledFramesAgainWithTheirHull) {
  // The sequence pass renames the sides of these independent poses after
  // their pictures are drawn; each is drawn again with its hull and
  // skeleton, computed again unless saved, so the picture is the same with
  // or without --save-stages (before, it lost the hull without them).
  const std::string dir = test::scratchDir("cli");
  ASSERT_EQ(test::runTopopose("synth --model human --poses 2 --quiet --out \"" + dir + "/cap\"", dir), 0);
  const std::string run = "run --rig \"" + dir + "/cap/rig.yaml\" --model human --snapshots --out \"" + dir;
  ASSERT_EQ(test::runTopopose(run + "/a\"", dir), 0);
  const std::string err = stderrOf(dir);
  ASSERT_NE(err.find("drawing again the 2 picture(s)"), std::string::npos) << err;
  ASSERT_EQ(test::runTopopose(run + "/b\" --save-stages --quiet", dir), 0);
  for (const char* frame : {"0", "1"}) {
    const std::string a = io::readTextFile(dir + "/a/snapshots/" + frame + ".png");
    const std::string b = io::readTextFile(dir + "/b/snapshots/" + frame + ".png");
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << "frame " << frame;
  }
}

TEST_F(RenderCli, HelpTeachesWithAnExample) {
  const std::string dir = test::scratchDir("cli");
  EXPECT_EQ(test::runTopopose("render --help", dir), 0);
  const std::string out = io::readTextFile(dir + "/stdout.txt");
  for (const char* s : {"--result", "--hull", "--view", "Xvfb", "Example", "800x800"})
    EXPECT_NE(out.find(s), std::string::npos) << s << " missing from:\n" << out;
}

}  // namespace
}  // namespace topopose
