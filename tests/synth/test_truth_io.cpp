// Truth files (FORMATS.md section 4): round trip and refusals.
#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/truth_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

using namespace topopose;

namespace {
std::string errorOfFile(const std::string& path, const std::string& content) {
  io::writeFileAtomic(path, content);
  try {
    io::readTruth(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(TruthIo, RoundTrip) {
  const std::string dir = test::scratchDir("truth");
  io::Truth t;
  t.frame = 12;
  t.parts["head"] = Eigen::Vector3d(0.0, 0.0, 1.75);
  t.parts["hand_l"] = Eigen::Vector3d(0.7, -1e-9, 1.4);
  io::writeTruth(t, io::truthPath(dir, 12));
  EXPECT_EQ(io::truthPath(dir, 12), dir + "/12.json");
  const io::Truth r = io::readTruth(dir + "/12.json");
  EXPECT_EQ(r.frame, 12);
  ASSERT_EQ(r.parts.size(), 2u);
  EXPECT_EQ(r.parts.at("head"), t.parts.at("head"));
  EXPECT_EQ(r.parts.at("hand_l"), t.parts.at("hand_l"));
  // The format of the documentation's example reads as is.
  io::writeFileAtomic(dir + "/3.json",
                      R"({"frame": 3, "parts": {"head": [0.0, 0.0, 1.75], "hand_l": [0.7, 0, 1.4]}})");
  io::writeFileAtomic(dir + "/notes.txt", "ignored");
  io::writeFileAtomic(dir + "/summary.json", "{}");  // not a frame number: ignored
  const auto all = io::readTruthDir(dir);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all.at(3).parts.at("hand_l"), Eigen::Vector3d(0.7, 0, 1.4));
}

TEST(TruthIo, RefusalsNameFileAndKey) {
  const std::string dir = test::scratchDir("bad");
  const std::string p = dir + "/1.json";
  std::string e = errorOfFile(p, "{\"frame\": 1, \"parts\": {\"head\": [0, 1]}}");
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("parts.head"), std::string::npos) << e;
  e = errorOfFile(p, "{\"frame\": 1, \"parts\": {\"head\": [0, \"a\", 1]}}");
  EXPECT_NE(e.find("parts.head"), std::string::npos) << e;
  e = errorOfFile(p, "{\"parts\": {}}");
  EXPECT_NE(e.find("\"frame\""), std::string::npos) << e;
  e = errorOfFile(p, "{\"frame\": -2, \"parts\": {}}");
  EXPECT_NE(e.find("\"frame\""), std::string::npos) << e;
  e = errorOfFile(p, "{\"frame\": 1.5, \"parts\": {}}");
  EXPECT_NE(e.find("\"frame\""), std::string::npos) << e;
  e = errorOfFile(p, "{\"frame\": 1}");
  EXPECT_NE(e.find("\"parts\""), std::string::npos) << e;
  e = errorOfFile(p, "{\"frame\": 1, \"parts\": [1, 2]}");
  EXPECT_NE(e.find("\"parts\""), std::string::npos) << e;
  e = errorOfFile(p, "{\"frame\": 1, ");
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  EXPECT_THROW(io::readTruth(dir + "/missing.json"), InputError);
  // A file whose frame differs from its name.
  io::writeFileAtomic(p, "{\"frame\": 2, \"parts\": {}}");
  try {
    io::readTruthDir(dir);
    FAIL() << "no error";
  } catch (const InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("1.json"), std::string::npos) << ex.what();
  }
  EXPECT_THROW(io::readTruthDir(dir + "/nope"), InputError);
}
