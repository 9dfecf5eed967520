#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/rig_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <fstream>

using topopose::InputError;
namespace io = topopose::io;

namespace {

topopose::Rig sampleRig() {
  topopose::Rig rig;
  rig.up = Eigen::Vector3d(0, 0, 1);
  rig.volume_min = Eigen::Vector3d(-1.2, -1.2, 0.0);
  rig.volume_max = Eigen::Vector3d(1.2, 1.2, 2.2);
  rig.silhouette_threshold = 100;
  rig.frames = std::make_pair(0, 3);
  topopose::Camera a;
  a.name = "cam00";
  a.width = 640;
  a.height = 480;
  a.K << 500, 0, 319.5, 0, 510, 239.5, 0, 0, 1;
  a.R = topopose::rodrigues(Eigen::Vector3d(0.1, 0.2, -0.3));
  a.t = Eigen::Vector3d(0.1, -0.2, 3.0);
  a.has_dist = true;
  a.dist << -0.1, 0.01, 0.001, 0.002, 0.0;
  a.silhouettes = "cam00/%06d.png";
  topopose::Camera b;
  b.name = "cam01";
  b.width = 320;
  b.height = 240;
  b.has_P = true;
  b.P << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12.5;
  b.silhouettes = "cam01/%06d.png";
  rig.cameras = {a, b};
  return rig;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

const char* kHeader =
    "%YAML:1.0\n---\nup: [0., 0., 1.]\nvolume:\n   min: [-1., -1., 0.]\n   max: [1., 1., 2.]\n";

std::string cameraK(const std::string& name, const std::string& extra = "",
                    const std::string& K = "[500., 0., 320., 0., 500., 240., 0., 0., 1.]",
                    const std::string& Kdims = "rows: 3, cols: 3") {
  return "   - name: " + name +
         "\n     image_size: [640, 480]\n     K: !!opencv-matrix {" + Kdims + ", dt: d, data: " +
         K +
         "}\n     R: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0., 0., 0.]}\n     t: "
         "!!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0., 0., 3.]}\n     silhouettes: \"" +
         name + "/%06d.png\"\n" + extra;
}

// Reading `text` must fail with a message that contains every one of `needles`.
void expectRefused(const std::string& dir, const std::string& text,
                   const std::vector<std::string>& needles) {
  const std::string path = dir + "/rig.yaml";
  writeText(path, text);
  try {
    io::readRig(path);
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

}  // namespace

TEST(RigIo, RoundTripKeepsEveryField) {
  const std::string dir = topopose::test::scratchDir("rig");
  const topopose::Rig rig = sampleRig();
  io::writeRig(rig, dir + "/rig.yaml");
  const std::string text = io::readTextFile(dir + "/rig.yaml");
  EXPECT_EQ(text.rfind("%YAML:1.0", 0), 0u);
  const topopose::Rig back = io::readRig(dir + "/rig.yaml");
  EXPECT_TRUE(back.up.isApprox(rig.up));
  EXPECT_TRUE(back.volume_min.isApprox(rig.volume_min));
  EXPECT_TRUE(back.volume_max.isApprox(rig.volume_max));
  EXPECT_EQ(back.silhouette_threshold, 100);
  ASSERT_TRUE(back.frames.has_value());
  EXPECT_EQ(*back.frames, std::make_pair(0, 3));
  ASSERT_EQ(back.cameras.size(), 2u);
  const auto& a = back.cameras[0];
  EXPECT_EQ(a.name, "cam00");
  EXPECT_EQ(a.width, 640);
  EXPECT_FALSE(a.has_P);
  EXPECT_TRUE(a.K.isApprox(rig.cameras[0].K));
  EXPECT_TRUE(a.R.isApprox(rig.cameras[0].R));
  EXPECT_TRUE(a.t.isApprox(rig.cameras[0].t));
  EXPECT_TRUE(a.has_dist);
  EXPECT_TRUE(a.dist.isApprox(rig.cameras[0].dist));
  EXPECT_EQ(a.silhouettes, "cam00/%06d.png");
  const auto& b = back.cameras[1];
  EXPECT_TRUE(b.has_P);
  EXPECT_TRUE(b.P.isApprox(rig.cameras[1].P));
  EXPECT_EQ(b.height, 240);
  EXPECT_EQ(io::framePath(back, b.silhouettes, 7), dir + "/cam01/000007.png");
  EXPECT_EQ(io::rigFrames(back), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_FALSE(back.front.has_value());
  // The subject's front, when the rig knows it.
  topopose::Rig facing = rig;
  facing.front = Eigen::Vector3d(0, -1, 0);
  io::writeRig(facing, dir + "/facing.yaml");
  const topopose::Rig f = io::readRig(dir + "/facing.yaml");
  ASSERT_TRUE(f.front.has_value());
  EXPECT_TRUE(f.front->isApprox(Eigen::Vector3d(0, -1, 0)));
}

TEST(RigIo, AcceptsRodriguesAndDefaultsFramesToExistingFiles) {
  const std::string dir = topopose::test::scratchDir("rodrigues");
  writeText(dir + "/rig.yaml", std::string(kHeader) + "cameras:\n" + cameraK("c0"));
  const topopose::Rig rig = io::readRig(dir + "/rig.yaml");
  EXPECT_TRUE(rig.cameras[0].R.isIdentity());
  EXPECT_EQ(rig.silhouette_threshold, 127);
  EXPECT_TRUE(io::rigFrames(rig).empty());
  std::filesystem::create_directories(dir + "/c0");
  for (int f : {2, 3, 5}) writeText(dir + "/c0/" + topopose::formatFramePattern("%06d.png", f), "x");
  EXPECT_EQ(io::rigFrames(rig), (std::vector<int>{2, 3, 5}));
}

TEST(RigIo, RefusesMalformedFilesNamingTheFault) {
  const std::string dir = topopose::test::scratchDir("bad");
  const std::string H = kHeader;
  // Unreadable / missing file.
  try {
    io::readRig(dir + "/absent.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.yaml"), std::string::npos);
  }
  expectRefused(dir, "%YAML:1.0\n---\nup: [0, 0\n  bad: ][", {"YAML"});
  // Not YAML: the message gives the line.
  expectRefused(dir, H + "cameras:\n" + cameraK("c0") + "  \"unclosed: [\n", {"line 15: not valid YAML", "quoted scalar that starts on line 14"});
  // One document only; the top level is a mapping.
  expectRefused(dir, H + "cameras:\n" + cameraK("c0") + "---\nup: [0., 0., 1.]\n",
                {"2 YAML documents", "expected one"});
  expectRefused(dir, "%YAML:1.0\n---\n- a\n- b\n", {"mapping of keys at the top level"});
  expectRefused(dir, "%YAML:1.0\n---\n", {"empty"});
  // A camera that is not a mapping; a number in quotes is a string.
  expectRefused(dir, H + "cameras:\n   - cam00\n", {"camera #0", "not a mapping"});
  expectRefused(dir, H + "silhouette_threshold: \"127\"\ncameras:\n" + cameraK("c0"),
                {"\"silhouette_threshold\"", "expected a number"});
  // No cameras.
  expectRefused(dir, H, {"cameras"});
  expectRefused(dir, H + "cameras: []\n", {"cameras"});
  // Missing keys, naming the camera.
  expectRefused(dir, "%YAML:1.0\n---\ncameras:\n" + cameraK("c0"), {"volume"});
  {
    std::string c = cameraK("cam01");
    c.erase(c.find("     K:"), c.find("     R:") - c.find("     K:"));
    expectRefused(dir, H + "cameras:\n" + cameraK("c0") + c, {"cam01", "\"K\"", "missing"});
  }
  {
    std::string c = cameraK("cam07");
    c.erase(c.find("     t:"), c.find("     silhouettes") - c.find("     t:"));
    expectRefused(dir, H + "cameras:\n" + c, {"cam07", "\"t\"", "missing"});
  }
  {
    std::string c = cameraK("cam03");
    c.erase(c.find("     silhouettes"));
    expectRefused(dir, H + "cameras:\n" + c, {"cam03", "silhouettes"});
  }
  // Wrong matrix size.
  expectRefused(dir, H + "cameras:\n" + cameraK("cam02", "", "[1., 2., 3., 4., 5., 6.]", "rows: 2, cols: 3"),
                {"cam02", "\"K\"", "3x3", "2x3"});
  // Bad image size, bad pattern.
  {
    std::string c = cameraK("cam04");
    c.replace(c.find("[640, 480]"), 10, "[640]");
    expectRefused(dir, H + "cameras:\n" + c, {"cam04", "image_size"});
  }
  {
    std::string c = cameraK("cam05");
    c.replace(c.find("cam05/%06d.png"), 14, "cam05/frame.png");
    expectRefused(dir, H + "cameras:\n" + c, {"cam05", "silhouettes", "%d"});
  }
  // A front along up tells no side.
  expectRefused(dir, "%YAML:1.0\n---\nup: [0., 0., 1.]\nfront: [0., 0., 2.]\n" + H.substr(H.find("volume")) +
                         "cameras:\n" + cameraK("c0"),
                {"\"front\"", "not along up"});
  // Volume inverted.
  expectRefused(dir,
                "%YAML:1.0\n---\nvolume:\n   min: [1., 1., 1.]\n   max: [0., 2., 2.]\ncameras:\n" +
                    cameraK("c0"),
                {"volume", "max"});
}

TEST(FrameRange, ParsesAndRefuses) {
  EXPECT_EQ(io::parseFrameRange("0:99", "x"), std::make_pair(0, 99));
  EXPECT_EQ(io::parseFrameRange("5", "x"), std::make_pair(5, 5));
  EXPECT_THROW(io::parseFrameRange("9:2", "x"), InputError);
  EXPECT_THROW(io::parseFrameRange("a:b", "x"), InputError);
  EXPECT_THROW(io::parseFrameRange("1:2x", "x"), InputError);
}
