// The tool's two executables (docs/ARCHITECTURE.md, "The tool: two
// executables"): the commands that draw nothing run in the front end and
// load neither VTK, the GL stack, X11, pcl_io nor OpenCV's video and codecs;
// the others run in the full tool the front end becomes, exactly as if it
// had been started itself. What is loaded is read from the dynamic loader
// (LD_DEBUG=files); no timings here (bench/startup/startup.sh has them).
#include "topopose/io/result_io.h"
#include "topopose/io/tree_io.h"

#include "test_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs `env binary args` with stdout and stderr to files in dir; the exit status.
int run(const std::string& env, const std::string& binary, const std::string& args,
        const std::string& dir) {
  const std::string cmd = env + " \"" + binary + "\" " + args + " >\"" + dir +
                          "/stdout.txt\" 2>\"" + dir + "/stderr.txt\"";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The shared libraries the dynamic loader mapped for `topopose args` (every
// process image of it: the front end and, after execv, the full tool).
std::set<std::string> loadedLibraries(const std::string& args, const std::string& dir,
                                      int& status) {
  const std::string log = dir + "/ld";
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("ld.", 0) == 0) fs::remove(e.path());
  status = run("LD_DEBUG=files LD_DEBUG_OUTPUT='" + log + "'", TOPOPOSE_BINARY, args, dir);
  // Lines "file=PATH [N];  generating link map" (std::regex is avoided: GCC
  // 12 warns inside it under the sanitizers, and warnings are errors).
  std::set<std::string> libs;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("ld.", 0) != 0) continue;
    std::istringstream text(slurp(e.path().string()));
    for (std::string line; std::getline(text, line);) {
      const std::size_t at = line.find("file=");
      if (at == std::string::npos || line.find("generating link map") == std::string::npos) continue;
      const std::size_t end = line.find_first_of(" \t", at);
      libs.insert(fs::path(line.substr(at + 5, end - at - 5)).filename().string());
    }
  }
  return libs;
}

// True when the library's file name begins with one of the prefixes.
bool startsWithAny(const std::string& lib, const std::vector<std::string>& prefixes) {
  for (const std::string& p : prefixes)
    if (lib.rfind(p, 0) == 0) return true;
  return false;
}

// The libraries a command that draws nothing must not load.
std::set<std::string> heavy(const std::set<std::string>& libs) {
  const std::vector<std::string> bad = {"libvtk",    "libGL",              "libOpenGL",
                                        "libEGL",    "libX11",             "libpcl_io",
                                        "libopencv_videoio", "libopencv_imgcodecs"};
  std::set<std::string> found;
  for (const std::string& l : libs)
    if (startsWithAny(l, bad)) found.insert(l);
  return found;
}

std::string joined(const std::set<std::string>& s) {
  std::string out;
  for (const std::string& x : s) out += (out.empty() ? "" : " ") + x;
  return out;
}

// A pelvis-neck spine with a head, two arms and two legs (z up, metres).
void writeHumanTree(const std::string& path) {
  using topopose::VertexKind;
  topopose::SkeletonTree t;
  t.vertices = {{0, {0, 0, 1.0}, VertexKind::Junction, false, std::nullopt},
                {1, {0, 0, 1.45}, VertexKind::Junction, false, std::nullopt},
                {2, {0, 0, 1.7}, VertexKind::Ending, false, std::nullopt},
                {3, {-0.6, 0, 1.4}, VertexKind::Ending, false, std::nullopt},
                {4, {0.6, 0, 1.4}, VertexKind::Ending, false, std::nullopt},
                {5, {-0.15, 0, 0.05}, VertexKind::Ending, false, std::nullopt},
                {6, {0.15, 0, 0.05}, VertexKind::Ending, false, std::nullopt}};
  t.edges = {{0, 1, 0.45}, {1, 2, 0.25}, {1, 3, 0.6}, {1, 4, 0.6}, {0, 5, 0.95}, {0, 6, 0.95}};
  topopose::io::writeTree(t, path);
}

}  // namespace

TEST(Startup, CommandsThatDrawNothingLoadNoHeavyLibrary) {
  const std::string dir = topopose::test::scratchDir("light");
  writeHumanTree(dir + "/tree.json");
  struct Case {
    std::string args;
    int status;
  };
  const std::vector<Case> cases = {
      {"--help", 0},
      {"--version", 0},
      {"match --help", 0},
      {"match --model human --tree " + dir + "/tree.json --out " + dir + "/result.json", 0},
      {"models", 0},
      {"mtach --tree x", 1},  // an unknown command: the suggestion comes from the front end
  };
  for (const Case& c : cases) {
    int status = -1;
    const std::set<std::string> libs = loadedLibraries(c.args, dir, status);
    EXPECT_EQ(status, c.status) << c.args << "\n" << slurp(dir + "/stderr.txt");
    // The loader's log was read: libc at least.
    EXPECT_FALSE(libs.empty()) << c.args;
    EXPECT_EQ(joined(heavy(libs)), "") << c.args << " loads these";
  }
  const topopose::FrameResult r = topopose::io::readResult(dir + "/result.json");
  EXPECT_TRUE(r.matched) << r.message;
  EXPECT_EQ(r.parts.size(), 7u);
}

// A heavy command through the front end: the full tool's output and exit
// status, byte for byte, for help, usage errors and a real run; the front
// end's own --help is the full tool's (one list of commands).
TEST(Startup, OtherCommandsRunInTheFullToolAsIfStartedThemselves) {
  const std::string dir = topopose::test::scratchDir("heavy");
  const std::string front = dir + "/front", full = dir + "/full";
  fs::create_directories(front);
  fs::create_directories(full);
  struct Case {
    std::string args;
    int status;
  };
  const std::vector<Case> cases = {
      {"--help", 0},
      {"match --help", 0},
      {"synth --help", 0},
      {"render --help", 0},
      {"hull --rig", 1},
      {"hull --rig r.yaml --frame 0 --gird 64 --out h.pcd", 1},
      {"run --rig " + dir + "/absent.yaml --model human --out " + dir + "/o", 1},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(run("", TOPOPOSE_BINARY, c.args, front), c.status) << c.args;
    EXPECT_EQ(run("", TOPOPOSE_FULL_BINARY, c.args, full), c.status) << c.args;
    EXPECT_EQ(slurp(front + "/stdout.txt"), slurp(full + "/stdout.txt")) << c.args;
    EXPECT_EQ(slurp(front + "/stderr.txt"), slurp(full + "/stderr.txt")) << c.args;
  }
  EXPECT_NE(slurp(front + "/stderr.txt").find("topopose: "), std::string::npos);

  // A heavy command really runs: a synthetic capture written through the front end.
  ASSERT_EQ(run("", TOPOPOSE_BINARY,
                "synth --model human --poses 1 --cameras 4 --seed 1 --quiet --out " + dir + "/cap",
                front),
            0)
      << slurp(front + "/stderr.txt");
  EXPECT_TRUE(fs::exists(dir + "/cap/rig.yaml"));
  int status = -1;
  const std::set<std::string> libs = loadedLibraries("synth --help", front, status);
  EXPECT_EQ(status, 0);
  EXPECT_FALSE(heavy(libs).empty()) << "the full tool was not loaded: " << joined(libs);
}

// The full tool draws through its render plugin, loaded on the first picture:
// its commands that draw nothing load neither the GL library nor VTK's
// OpenGL rendering. (They do load VTK's common and IO libraries, which
// Debian's libpcl_io needs, and libX11 and libGLX, which OpenCV's videoio
// and imgcodecs need: bench/startup/startup.sh counts them.)
TEST(Startup, OnlyCommandsThatDrawLoadTheGlStack) {
  const std::string dir = topopose::test::scratchDir("gl");
  const std::vector<std::string> drawing = {"libGL.so", "libOpenGL", "libEGL",
                                            "libvtkRenderingOpenGL2", "libvtkRenderingFreeType",
                                            "libvtkInteraction", "topopose-render"};
  for (const std::string args : {"synth --help", "hull --help", "run --help", "render --help",
                                 "eval --help", "plot --help"}) {
    int status = -1;
    const std::set<std::string> libs = loadedLibraries(args, dir, status);
    EXPECT_EQ(status, 0) << args;
    EXPECT_FALSE(heavy(libs).empty()) << args << ": not the full tool";
    for (const std::string& l : libs)
      EXPECT_FALSE(startsWithAny(l, drawing)) << args << " loads " << l;
  }
}

// A full tool without its render plugin draws nothing and says which file
// is missing (exit status 2); what draws nothing still works.
TEST(Startup, AMissingRenderPluginIsNamed) {
  const std::string dir = fs::canonical(topopose::test::scratchDir("noplugin")).string();
  fs::copy_file(TOPOPOSE_FULL_BINARY, dir + "/topopose-full");
  writeHumanTree(dir + "/tree.json");
  const std::string full = dir + "/topopose-full";
  ASSERT_EQ(run("", full,
                "match --model human --tree " + dir + "/tree.json --out " + dir + "/r.json", dir),
            0)
      << slurp(dir + "/stderr.txt");
  EXPECT_EQ(run("", full, "render --result " + dir + "/r.json --out " + dir + "/r.png", dir), 2);
  const std::string err = slurp(dir + "/stderr.txt");
  EXPECT_NE(err.find("topopose: internal error: the render plugin " + dir +
                     "/topopose-render.so is missing"),
            std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir + "/r.png"));
}

// A front end without its full tool (a broken install): the light commands
// still work; the others say which file is missing, exit status 2.
TEST(Startup, AMissingFullToolIsNamed) {
  // Canonical: the front end looks next to its real path.
  const std::string dir = fs::canonical(topopose::test::scratchDir("alone")).string();
  fs::copy_file(TOPOPOSE_BINARY, dir + "/topopose");
  EXPECT_EQ(run("", dir + "/topopose", "--help", dir), 0);
  EXPECT_EQ(run("", dir + "/topopose", "synth --help", dir), 2);
  const std::string err = slurp(dir + "/stderr.txt");
  EXPECT_EQ(err.rfind("topopose: internal error: ", 0), 0u) << err;
  EXPECT_NE(err.find((fs::path(dir) / "topopose-full").string()), std::string::npos) << err;
  EXPECT_NE(err.find("libexec/topopose/topopose-full"), std::string::npos) << err;
  EXPECT_EQ(slurp(dir + "/stdout.txt"), "");
}
