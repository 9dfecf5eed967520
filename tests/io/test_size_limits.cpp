// Declared sizes far beyond the file (issue 15): each reader refuses them with
// one InputError naming the file and the size, before anything allocates
// what the file declares. The process's peak memory is measured around each
// read: without the checks, PCL, OpenCV and the BVH parser allocate the
// declared gigabytes first (23 GB for the PCD below).
#include "topopose/common/error.h"
#include "topopose/io/bvh_io.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/image_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/size_checks.h"
#include "topopose/io/volume_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using topopose::InputError;
namespace io = topopose::io;

namespace {

// What a refused read may add to the process's peak memory.
constexpr double kMemoryBoundMb = 200.0;

void write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Runs `read`, which must throw an InputError whose message contains every
// needle, within kMemoryBoundMb of extra peak memory.
void expectRefusedInBoundedMemory(const std::function<void()>& read,
                                  const std::vector<std::string>& needles) {
  const double before = topopose::test::peakMemoryMb();
  std::string message;
  try {
    read();
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    message = e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
  }
  for (const std::string& n : needles) EXPECT_NE(message.find(n), std::string::npos) << message;
  EXPECT_LE(topopose::test::peakMemoryMb() - before, kMemoryBoundMb) << message;
}

const std::string kPcdHead =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
    "TYPE F F F\nCOUNT 1 1 1\nWIDTH 2000000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
    "POINTS 2000000000\n";

// 1 kB of data after the header.
std::string kilobyte(const std::string& unit) {
  std::string s;
  while (s.size() + unit.size() <= 1024) s += unit;
  return s;
}

}  // namespace

// The case: 2,000,000,000 points declared, 1 kB of data.
TEST(SizeLimits, APcdDeclaringBillionsOfPointsIsRefusedFromItsHeader) {
  const std::string dir = topopose::test::scratchDir("pcd");
  write(dir + "/ascii.pcd", kPcdHead + "DATA ascii\n" + kilobyte("0.5 1.5 2.5\n"));
  write(dir + "/binary.pcd", kPcdHead + "DATA binary\n" + std::string(1024, '\0'));
  for (const std::string name : {"ascii.pcd", "binary.pcd"}) {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    const std::vector<std::string> needles = {
        path + ": its header declares 2000000000 points of 12 bytes", "but the file has"};
    expectRefusedInBoundedMemory([&] { io::readCloud(path); }, needles);
    expectRefusedInBoundedMemory([&] { io::readVolume(path, 0.01); }, needles);
  }
  // binary_compressed: the block's sizes are checked against the header and
  // against what LZF can expand.
  auto le32 = [](std::uint32_t v) {
    return std::string{char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff), char(v >> 24)};
  };
  const std::string small_head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000000\n"
      "HEIGHT 1\nPOINTS 100000000\nDATA binary_compressed\n";
  write(dir + "/lzf.pcd", small_head + le32(1000) + le32(1200000000) + std::string(1000, 'x'));
  expectRefusedInBoundedMemory([&] { io::readCloud(dir + "/lzf.pcd"); },
                               {dir + "/lzf.pcd", "1000 compressed bytes cannot hold the 1200000000"});
  write(dir + "/block.pcd", small_head + le32(500000000) + le32(1200000000) + std::string(1000, 'x'));
  expectRefusedInBoundedMemory([&] { io::readCloud(dir + "/block.pcd"); },
                               {dir + "/block.pcd", "a compressed block of 500000000 bytes"});
}

TEST(SizeLimits, APlyDeclaringBillionsOfVerticesIsRefusedFromItsHeader) {
  const std::string dir = topopose::test::scratchDir("ply");
  const std::string props = "property float x\nproperty float y\nproperty float z\n";
  write(dir + "/binary.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n" +
                                 props + "end_header\n" + std::string(1024, '\0'));
  write(dir + "/ascii.ply", "ply\nformat ascii 1.0\nelement vertex 2000000000\n" + props +
                                "element face 5\nproperty list uchar int vertex_indices\n"
                                "end_header\n" + kilobyte("0 1 2\n"));
  for (const std::string name : {"binary.ply", "ascii.ply"}) {
    SCOPED_TRACE(name);
    const std::string path = dir + "/" + name;
    const std::vector<std::string> needles = {path + ": its header declares 2000000000 vertex",
                                              "but the file has"};
    expectRefusedInBoundedMemory([&] { io::readCloud(path); }, needles);
    expectRefusedInBoundedMemory([&] { io::readVolume(path, 0.01); }, needles);
  }
}

// fuzz_volume: three points up to 1515 apart read as a volume on voxels of
// 0.05 asked for 1.5e9 voxels (1.5 GB, and a timeout counting them); here
// two points 50 apart on each axis ask for 1e9. A volume
// read on a voxel size given spans at most 2^28 voxels, as a lattice its
// header declares; the bound is checked before the grid is allocated.
TEST(SizeLimits, AVolumeSpanningBillionsOfVoxelsIsRefusedUnallocated) {
  const std::string dir = topopose::test::scratchDir("volume_span");
  write(dir + "/far.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
        "POINTS 2\nDATA ascii\n0 0 0\n50 50 50\n");
  expectRefusedInBoundedMemory([&] { io::readVolume(dir + "/far.pcd", 0.05); },
                               {dir + "/far.pcd: the point cloud spans 1001 x 1001 x 1001 voxels",
                                "more than the 268435456 allowed"});
  // The same points on voxels of 5 are a small volume.
  EXPECT_EQ(io::readVolume(dir + "/far.pcd", 5.0).count(), 2u);
}

// Clouds that fit their header are read as before.
TEST(SizeLimits, CloudsThatFitTheirHeaderAreRead) {
  const std::string dir = topopose::test::scratchDir("fit");
  write(dir + "/a.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
        "POINTS 2\nDATA ascii\n0 0 0\n1 2 3");
  EXPECT_EQ(io::readCloud(dir + "/a.pcd").size(), 2u);
  write(dir + "/a.ply",
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n1 2 3\n");
  EXPECT_EQ(io::readCloud(dir + "/a.ply").size(), 2u);
}

// A 30000x30000 PNG (a decompression bomb: 900 MB decoded from under 1 MB)
// as the silhouette of a 640x480 camera is refused from its IHDR, undecoded.
TEST(SizeLimits, AnImageOfAnotherSizeThanTheRigsIsRefusedFromItsHeader) {
  const std::string dir = topopose::test::scratchDir("png");
  auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char((v >> 16) & 0xff), char((v >> 8) & 0xff), char(v & 0xff)};
  };
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + "IHDR" + be32(30000) +
                          be32(30000) + std::string("\x08\x00\x00\x00\x00", 5) + be32(0) +
                          be32(900000) + "IDAT" + std::string(900000, '\x78');
  write(dir + "/bomb.png", png);
  const std::string path = dir + "/bomb.png";
  const std::vector<std::string> needles = {
      path + ": image is 30000x30000 (from its header) but camera cam00 declares image_size [640, 480]"};
  expectRefusedInBoundedMemory([&] { io::readGrayImage(path, 640, 480, "camera cam00"); }, needles);
  expectRefusedInBoundedMemory([&] { io::readColorImage(path, 640, 480, "camera cam00"); }, needles);
  expectRefusedInBoundedMemory([&] { io::readDepthImage(path, 640, 480, "camera cam00"); }, needles);
  expectRefusedInBoundedMemory([&] { io::readBackgroundFrames(path, 640, 480, "camera cam00"); },
                               needles);
  // A format whose size is not read from its header is refused, not decoded.
  write(dir + "/x.img", "neither");
  expectRefusedInBoundedMemory([&] { io::readGrayImage(dir + "/x.img", 640, 480, "camera cam00"); },
                               {dir + "/x.img", "PNG, JPEG, BMP, PNM, TIFF, WebP"});
}

// The header probe agrees with OpenCV's decoder on every format it reads.
TEST(SizeLimits, TheHeaderProbeReadsTheSizeOfEveryFormat) {
  const std::string dir = topopose::test::scratchDir("probe");
  const cv::Mat gray(23, 37, CV_8UC1, cv::Scalar(200)), color(23, 37, CV_8UC3, cv::Scalar(1, 2, 3));
  int probed = 0;
  for (const std::string ext : {".png", ".jpg", ".bmp", ".pgm", ".ppm", ".pbm", ".pam", ".pfm",
                                ".tiff", ".webp", ".sr", ".hdr"}) {
    SCOPED_TRACE(ext);
    const std::string path = dir + "/image" + ext;
    if (!cv::haveImageWriter(path)) continue;
    cv::Mat img = ext == ".ppm" || ext == ".jpg" ? color : gray;
    if (ext == ".pfm" || ext == ".hdr") img.convertTo(img, CV_32F);
    if (ext == ".hdr") cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
    ASSERT_TRUE(cv::imwrite(path, img));
    const auto size = io::probeImageSize(path);
    ASSERT_TRUE(size.has_value());
    EXPECT_EQ(size->width, 37);
    EXPECT_EQ(size->height, 23);
    EXPECT_EQ(io::readGrayImage(path, 37, 23, "camera c").size(), cv::Size(37, 23));
    ++probed;
  }
  EXPECT_GE(probed, 5);  // PNG, JPEG, BMP and PNM at least
  write(dir + "/text.txt", "not an image");
  EXPECT_FALSE(io::probeImageSize(dir + "/text.txt").has_value());
  write(dir + "/short.png", std::string("\x89PNG\r\n\x1a\n", 8) + "abc");
  EXPECT_THROW(io::probeImageSize(dir + "/short.png"), InputError);
}

// OpenCV's YAML reader allocates an opencv-matrix's rows x cols before its
// data: the declared size is checked against the data first.
TEST(SizeLimits, RigMatricesDeclaringHugeSizesAreRefusedBeforeOpenCvAllocates) {
  const std::string dir = topopose::test::scratchDir("rig");
  const std::string head =
      "%YAML:1.0\n---\nvolume:\n   min: [-1., -1., 0.]\n   max: [1., 1., 2.]\ncameras:\n"
      "   - name: cam00\n     image_size: [640, 480]\n";
  const std::string tail =
      "     R: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0., 0., 0.]}\n"
      "     t: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [0., 0., 3.]}\n"
      "     silhouettes: \"%06d.png\"\n";
  write(dir + "/huge.yaml", head +
                                "     K: !!opencv-matrix {rows: 100000, cols: 100000, dt: d, data: [1.]}\n" +
                                tail);
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/huge.yaml"); },
                               {dir + "/huge.yaml", "camera cam00", "key \"K\"", "100000x100000",
                                "expected 1 to 64 rows and columns"});
  write(dir + "/short.yaml", head +
                                 "     K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [1., 2.]}\n" +
                                 tail);
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/short.yaml"); },
                               {dir + "/short.yaml", "key \"K\"", "3x3 with 2 values in data"});
  // image_size: a double beyond int's range, and beyond any camera's.
  std::string big = head + "     K: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [1., 0., 0., 0., "
                           "1., 0., 0., 0., 1.]}\n" + tail;
  big.replace(big.find("[640, 480]"), 10, "[1e300, 480]");
  write(dir + "/size.yaml", big);
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/size.yaml"); },
                               {dir + "/size.yaml", "key \"image_size\"", "1 to 16384"});
  // The depth rig shares the matrix reader.
  write(dir + "/depth_rig.yaml",
        "%YAML:1.0\n---\nvolume: { min: [-0.3, -0.3, 0.2], max: [0.3, 0.3, 0.8] }\n"
        "depth_cameras:\n   - name: d0\n     image_size: [640, 480]\n"
        "     K: !!opencv-matrix {rows: 60000, cols: 60000, dt: d, data: [1.]}\n"
        "     depth_scale: 0.001\n     depth: \"%d.png\"\n");
  expectRefusedInBoundedMemory([&] { io::readDepthRig(dir + "/depth_rig.yaml"); },
                               {dir + "/depth_rig.yaml", "key \"K\"", "60000x60000"});
}

// What reaches the YAML parser (yaml-cpp, recursive) is bounded: its size and
// its nesting.
TEST(SizeLimits, RigFilesTooLargeOrTooDeepNeverReachTheYamlParser) {
  const std::string dir = topopose::test::scratchDir("yaml");
  write(dir + "/large.yaml", "%YAML:1.0\n---\n");
  fs::resize_file(dir + "/large.yaml", std::uintmax_t(4) << 30);  // sparse: no disk used
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/large.yaml"); },
                               {dir + "/large.yaml: 4294967296 bytes, larger than the 1048576"});
  write(dir + "/deep.yaml", "%YAML:1.0\n---\nup: " + std::string(100000, '[') + "\n");
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/deep.yaml"); },
                               {dir + "/deep.yaml: line 3: more than 16 [ or {"});
  std::string indented = "%YAML:1.0\n---\n";
  for (int i = 0; i < 200; ++i) indented += std::string(std::size_t(i), ' ') + "k" + std::to_string(i) + ":\n";
  write(dir + "/indent.yaml", indented);
  expectRefusedInBoundedMemory([&] { io::readDepthRig(dir + "/indent.yaml"); },
                               {dir + "/indent.yaml: line 132: indented more than 128 spaces"});
  // Block indicators opening nodes on one line nest as deep as indentation.
  std::string dashes = "%YAML:1.0\n---\ncameras:\n";
  for (int i = 0; i < 100000; ++i) dashes += "- ";
  write(dir + "/dashes.yaml", dashes + "x\n");
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/dashes.yaml"); },
                               {dir + "/dashes.yaml: line 4: indented more than 128 spaces"});
  // fuzz_depth_rig: OpenCV's parser (used before yaml-cpp) never returned from this (content after
  // the document start, then a block sequence).
  write(dir + "/marker.yaml",
        "%YAML:1.0\n---`volume: { auto nea: nearest ,{ize: 0.32 }\nd:\n   - nam%YAMLe: d0 K: !!imaa:1.");
  expectRefusedInBoundedMemory([&] { io::readDepthRig(dir + "/marker.yaml"); },
                               {dir + "/marker.yaml: line 2: \"---\" must be alone on its line"});
  write(dir + "/marker2.yaml", "%YAML:1.0\n--- v: 1\nd:\n   - x");
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/marker2.yaml"); },
                               {dir + "/marker2.yaml: line 2"});
  // yaml-cpp 0.7 never returned from a document that starts with a flow
  // entry (found by fuzz_rig when it parsed rig files).
  write(dir + "/comma.yaml", "%YAML:1.0\n, 0., 0.\nup: [0., 0., 1.]\n");
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/comma.yaml"); },
                               {dir + "/comma.yaml: line 2: not valid YAML"});
  // Aliases are refused (a rig has no use for them), and so is a key twice.
  write(dir + "/alias.yaml", "%YAML:1.0\n---\nup: &u [0., 0., 1.]\nfront: *u\n");
  expectRefusedInBoundedMemory([&] { io::readRig(dir + "/alias.yaml"); },
                               {dir + "/alias.yaml: line 4: YAML aliases"});
  write(dir + "/twice.yaml", "%YAML:1.0\n---\nup: [0., 0., 1.]\nup: [0., 1., 0.]\n");
  expectRefusedInBoundedMemory([&] { io::readDepthRig(dir + "/twice.yaml"); },
                               {dir + "/twice.yaml: line 4: key \"up\" given twice"});
  // Brackets in quotes and comments are not nesting.
  write(dir + "/quoted.yaml", "%YAML:1.0\n---\n# [[[[[[[[[[[[[[[[[[[[\nname: \"[[[[[[[[[[[[[[[[[[[[\"\n");
  try {
    io::readRig(dir + "/quoted.yaml");
    ADD_FAILURE() << "accepted a rig without cameras";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("nested too deep"), std::string::npos) << e.what();
  }
}

// "Frames: 100000000" over a file of two motion lines.
TEST(SizeLimits, ABvhDeclaringMoreFramesThanItHoldsIsRefusedUnallocated) {
  const std::string dir = topopose::test::scratchDir("bvh");
  std::string bvh =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  // 40 joints of 6 channels: 1e8 frames would be 192 GB of motion.
  for (int i = 0; i < 39; ++i)
    bvh += "  JOINT j" + std::to_string(i) +
           "\n  {\n    OFFSET 0 1 0\n    CHANNELS 6 Xposition Yposition Zposition Zrotation "
           "Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n";
  bvh += "}\nMOTION\nFrames: 100000000\nFrame Time: 0.04\n";
  std::string line;
  for (int c = 0; c < 240; ++c) line += "0 ";
  bvh += line + "\n" + line + "\n";
  write(dir + "/long.bvh", bvh);
  expectRefusedInBoundedMemory([&] { io::readBvh(dir + "/long.bvh"); },
                               {dir + "/long.bvh", "expected 100000000 motion lines", "found 2"});
  // Joints nested deeper than any skeleton would exhaust the recursive parser's stack.
  std::string deep = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 100000; ++i) deep += "JOINT j { OFFSET 0 0 0\n";
  write(dir + "/deep.bvh", deep);
  expectRefusedInBoundedMemory([&] { io::readBvh(dir + "/deep.bvh"); },
                               {dir + "/deep.bvh", "joints nested more than 256 deep"});
}
