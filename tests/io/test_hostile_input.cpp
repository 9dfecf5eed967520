// Hostile input for the readers (issue 15): every malformed file is one
// InputError naming the file and, where there is one, the key; a size that a
// file declares is checked against the file before anything is allocated.
#include "topopose/common/error.h"
#include "topopose/io/bvh_io.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/files.h"
#include "topopose/io/model_io.h"
#include "topopose/io/result_io.h"
#include "topopose/io/tree_io.h"
#include "topopose/io/truth_io.h"
#include "topopose/io/volume_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using topopose::InputError;
namespace io = topopose::io;

namespace {

// The message of the InputError that `read` throws ("" and a failure when it
// throws nothing or something else).
std::string inputErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "accepted";
  return "";
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A hostile PCD, written to `dir`, and what its refusal must say.
struct PcdCase {
  std::string name, text, needle;
};

// Each case is refused, as a cloud and as a volume, by a message that starts
// with the file and `prefix` and holds the case's needle.
void expectPcdsRefused(const std::string& dir, const std::vector<PcdCase>& cases,
                       const std::string& prefix) {
  for (const PcdCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir + "/" + c.name;
    write(path, c.text);
    for (const std::string& err : {inputErrorOf([&] { io::readCloud(path); }),
                                   inputErrorOf([&] { io::readVolume(path, 0.1); })}) {
      EXPECT_EQ(err.rfind(path + ": " + prefix, 0), 0u) << err;
      EXPECT_NE(err.find(c.needle), std::string::npos) << err;
    }
  }
}

}  // namespace

// 1e400 is beyond double's range: nlohmann reports it as out_of_range.406,
// which used to reach the tool's boundary as an "internal error" naming no
// file. Each JSON reader now says which file, where and which key.
TEST(JsonReaders, ANumberBeyondDoubleIsAnInputErrorNamingFileLineAndKey) {
  const std::string dir = topopose::test::scratchDir("overflow");
  struct Case {
    std::string file, text, key;
    std::function<void(const std::string&)> read;
  };
  const std::vector<Case> cases = {
      {"tree.json", "{\"vertices\": [{\"id\": 0,\n \"position\": [0, 1e400, 0]}], \"edges\": []}",
       "vertices[0].position[1]", [](const std::string& p) { io::readTree(p); }},
      {"truth.json", "{\"frame\": 0, \"parts\": {\"head\": [0, 0,\n\n -1e400]}}", "parts.head[2]",
       [](const std::string& p) { io::readTruth(p); }},
      {"model.json", "{\"name\": \"m\", \"vertices\": [{\"name\": \"a\", \"x\": 1e400}]}",
       "vertices[0].x", [](const std::string& p) { io::readModelFile(p); }},
      {"result.json", "{\"frame\": 1e400}", "frame",
       [](const std::string& p) { io::readResult(p); }},
      {"map.json", "{\"hand_l\": 1e400}", "hand_l",
       [](const std::string& p) { io::readBvhJointMap(p); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = dir + "/" + c.file;
    write(path, c.text);
    const std::string err = inputErrorOf([&] { c.read(path); });
    EXPECT_EQ(err.rfind(path + ": not valid JSON at line ", 0), 0u) << err;
    EXPECT_NE(err.find("key \"" + c.key + "\""), std::string::npos) << err;
    EXPECT_NE(err.find("number overflow"), std::string::npos) << err;
    EXPECT_NE(err.find("1e400"), std::string::npos) << err;
    EXPECT_EQ(err.find("json.exception"), std::string::npos) << err;
  }
  // The line is the one holding the number.
  EXPECT_NE(inputErrorOf([&] { io::readTruth(dir + "/truth.json"); }).find("at line 3,"),
            std::string::npos);
}

// A syntax error names the line, the column and the key too, once.
TEST(JsonReaders, ASyntaxErrorNamesLineColumnAndKey) {
  const std::string dir = topopose::test::scratchDir("syntax");
  write(dir + "/t.json", "{\"vertices\": [\n  {\"id\": 0, \"position\": [0, 0, x]}]}");
  const std::string err = inputErrorOf([&] { io::readTree(dir + "/t.json"); });
  EXPECT_EQ(err.rfind(dir + "/t.json: not valid JSON at line 2, column ", 0), 0u) << err;
  EXPECT_NE(err.find("key \"vertices[0].position[2]\""), std::string::npos) << err;
  EXPECT_NE(err.find("syntax error"), std::string::npos) << err;
  EXPECT_EQ(err.find("parse error at line"), std::string::npos) << err;
}

// Nesting deep enough to exhaust the stack of the recursive dump() and
// destructors is refused while parsing.
TEST(JsonReaders, NestingTooDeepIsRefused) {
  const std::string dir = topopose::test::scratchDir("deep");
  write(dir + "/t.json", "{\"vertices\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  const std::string err = inputErrorOf([&] { io::readTree(dir + "/t.json"); });
  EXPECT_EQ(err.rfind(dir + "/t.json: not valid JSON", 0), 0u) << err;
  EXPECT_NE(err.find("nested deeper than 512"), std::string::npos) << err;
}

// A JSON file larger than any we write is refused from its size, unread (a
// sparse file: no disk space is used).
TEST(JsonReaders, AFileFarLargerThanAnyWeWriteIsRefusedUnread) {
  const std::string dir = topopose::test::scratchDir("huge");
  write(dir + "/t.json", "{");
  fs::resize_file(dir + "/t.json", std::uintmax_t(8) << 30);
  const std::string err = inputErrorOf([&] { io::readTree(dir + "/t.json"); });
  EXPECT_EQ(err.rfind(dir + "/t.json: 8589934592 bytes, larger than the", 0), 0u) << err;
}

// PCD headers on which PCL's reader crashed (SEGV, found by fuzz_pcd): a field
// of COUNT 0, and a line PCL does not know before FIELDS (the fuzzer's had
// NUL bytes, refused as such now; any word will do). Refused by our header check before PCL
// reads them, as is the rest of what the format does not allow.
TEST(CloudReaders, HeadersThatCrashedPclAreInputErrors) {
  const std::string dir = topopose::test::scratchDir("pcd_crash");
  const std::string fields = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  const std::string rest = "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n1 1 1\n";
  static const char kNulLine[] = "\0\0\0\0\0\0\0\xc7" "0.7 - Point Cloud Data\nVERSION 0.7\n";
  const std::vector<PcdCase> cases = {
      {"count0.pcd", "VERSION 0.7\n" + fields + "COUNT 0 1 1\n" + rest, "COUNT 0 for field x"},
      {"nul.pcd", std::string(kNulLine, sizeof kNulLine - 1) + fields + "COUNT 1 1 1\n" + rest,
       "line 1 holds the control character 0x00"},
      {"word.pcd", "VERSION 0.7\nFOO 1\n" + fields + "COUNT 1 1 1\n" + rest, "unknown line \"FOO\""},
      {"order.pcd", "VERSION 0.7\nSIZE 4 4 4\nFIELDS x y z\nTYPE F F F\nCOUNT 1 1 1\n" + rest,
       "SIZE before FIELDS"},
      {"twice.pcd", "VERSION 0.7\n" + fields + "COUNT 1 1 1\nWIDTH 2\n" + rest, "WIDTH twice"},
      {"type.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nCOUNT 1 1 1\n" + rest,
       "TYPE Q with SIZE 4"},
      // fuzz_pcd: x of two values and no WIDTH/POINTS; PCL's conversion then
      // read out of bounds (UBSan: reference binding to null pointer).
      {"count2.pcd",
       "# .PhD v0.7ERSION 0.7\n" + fields + "COUNT 2 2 14\nDATA ascii\n0 0 0\n-.1 0. 05 21\n",
       "COUNT 2 for field x"},
      {"noz.pcd", "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n" + rest, "no field z"},
      // fuzz_pcd again: no WIDTH, nor COUNT, HEIGHT or POINTS (the same
      // fault); its x, a double, is refused first now.
      {"nowidth.pcd",
       "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 8 4 4\nTYPE F F F\n\n"
       "DATA ascii\n0 uuu 1 0 0 0\n0.1 0.2 0.3\n1 1 1\n-0.5 0.25 2\n",
       "field x is TYPE F SIZE 8"},
      {"nowidth4.pcd",
       "VERSION 0.7\n" + fields + "\nDATA ascii\n0.1 0.2 0.3\n1 1 1\n-0.5 0.25 2\n", "no WIDTH line"},
      // x, y, z other than 32-bit floats are not read by PCL's PointXYZ (the
      // coordinate was 0), and the conversion without them corrupted the
      // heap (fuzz_pcd, the allocator's check failing later).
      {"double.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 8 4\nTYPE F F F\nCOUNT 1 1 1\n" + rest,
       "field y is TYPE F SIZE 8"},
      {"int.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F I\nCOUNT 1 1 1\n" + rest,
       "field z is TYPE I SIZE 4"},
      {"height0.pcd", "VERSION 0.7\n" + fields + "COUNT 1 1 1\nWIDTH 2\nHEIGHT 0\nDATA ascii\n0 0 0\n1 1 1\n",
       "WIDTH x HEIGHT is 0"},
      {"points.pcd", "VERSION 0.7\n" + fields + "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n0 0 0\n1 1 1\n",
       "POINTS 3 but WIDTH x HEIGHT is 2"},
  };
  expectPcdsRefused(dir, cases, "corrupt PCD header: ");
  // The same header, well formed, is read.
  write(dir + "/ok.pcd", "VERSION 0.7\n" + fields + "COUNT 1 1 1\n" + rest);
  EXPECT_EQ(io::readCloud(dir + "/ok.pcd").size(), 2u);
}

// fuzz_ply: a PLY of no vertex made PCL's conversion index an empty cloud.
TEST(CloudReaders, APlyWithoutVerticesIsAnInputError) {
  const std::string dir = topopose::test::scratchDir("ply_empty");
  const std::string path = dir + "/empty.ply";
  write(path, "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
              "property float z\nend_header\n");
  const std::string err = inputErrorOf([&] { io::readCloud(path); });
  EXPECT_NE(err.find(path + ": corrupt PLY header: no vertex"), std::string::npos) << err;
}

// fuzz_ply: "element vertex 4444444444444444444" whose property lines were
// misspelt. PCL's reader skips lines it does not know and then visits every
// record of an element it has no property for (a timeout). Refused: a line
// that is not a PLY header keyword, and an element with records but no
// property; comments and obj_info are still read.
TEST(CloudReaders, APlyElementWithoutPropertiesIsAnInputError) {
  const std::string dir = topopose::test::scratchDir("ply_no_property");
  const std::string fuzzed = std::string(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4444444444444444444\nproprety uint8 x\n"
      "propy\nproploat y\nz\nend_header\ndoubl\0\0\0\0\0\0\0\xcd\xcc\xcc\0\0@", 136);
  write(dir + "/fuzzed.ply", fuzzed);
  std::string err = inputErrorOf([&] { io::readCloud(dir + "/fuzzed.ply"); });
  EXPECT_NE(err.find("corrupt PLY header: unknown line \"proprety\""), std::string::npos) << err;
  write(dir + "/bare.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n\n\n\n");
  err = inputErrorOf([&] { io::readCloud(dir + "/bare.ply"); });
  EXPECT_NE(err.find("element vertex declares 3 records but no property"), std::string::npos) << err;
  write(dir + "/ok.ply",
        "ply\nformat ascii 1.0\ncomment made by hand\nobj_info none\nelement vertex 2\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 2 3\n");
  EXPECT_EQ(io::readCloud(dir + "/ok.ply").size(), 2u);
}

// fuzz_volume, twice: a FIELDS line after DATA. PCL's reader reads header
// lines on past DATA, so it undid the fields checked before it; PCL then read
// past its data (ASan: heap-buffer-overflow) or crashed (SEGV, a wild string
// size). Refused as a header line after DATA, for clouds and volumes alike;
// blank lines and comments there are skipped as PCL skips them.
TEST(CloudReaders, AHeaderLineAfterDataIsAnInputError) {
  const std::string dir = topopose::test::scratchDir("pcd_after_data");
  const std::string header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\nDATA ascii\n";
  const std::vector<PcdCase> cases = {
      {"overflow.pcd",
       "# .PCD v0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
       "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii v0.7 -0.7\n"
       "FIELDS x PData file(format\xff\xff\xff\xff\xff\xff\xffX y z\n1 1\nWIDTH 3\nHEIGHT 1\nVIE\n",
       "a FIELDS line after DATA"},
      {"segv.pcd", header + std::string("FIELDS\n\0\n F F 0 0", 17), "a FIELDS line after DATA"},
      {"comment.pcd", header + "\n# a comment\n  WIDTHS 3\n1 2 3\n4 5 6\n7 8 9\n",
       "a WIDTH line after DATA"},
  };
  expectPcdsRefused(dir, cases, "corrupt PCD file: ");
  // Points after DATA, however they begin, are data.
  write(dir + "/ok.pcd", header + "1 2 3\nnan 5 6\n7 8 9\n");
  EXPECT_EQ(io::readCloud(dir + "/ok.pcd").size(), 3u);
}

// PCL's reader takes a header other than as the format (and our check) reads
// it: a second FIELDS line (COLUMNS is its old name) resets the fields' types
// and sizes; POINTS sizes the data from the fields described before it; a
// blank line ends the header; a control character other than tab splits the
// first word of a line but not the rest. Each is refused, with its line
// (fuzz_volume: COLUMNS then FIELDS, and PCL parsed the data on into
// gigabytes; CI found a SEGV in the same reader).
TEST(CloudReaders, HeadersPclReadsOtherwiseAreInputErrors) {
  const std::string dir = topopose::test::scratchDir("pcd_other_reading");
  const std::string fields = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::string size = "WIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  const std::string data = "DATA ascii\n0 0 0\n1 1 1\n";
  const std::vector<PcdCase> cases = {
      {"columns.pcd", "COLUMNS x y w\n" + fields + size + data, "COLUMNS and FIELDS"},
      {"columns2.pcd", fields + "COLUMNS x y z\n" + size + data, "FIELDS and COLUMNS"},
      {"points.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nCOUNT 1 1 1\nWIDTH 2\n" + data,
       "POINTS before COUNT (the format's order is VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, "
       "HEIGHT, VIEWPOINT, POINTS, DATA)"},
      {"width.pcd", "WIDTH 2\n" + fields + "HEIGHT 1\nPOINTS 2\n" + data, "WIDTH before FIELDS"},
      {"type.pcd", "FIELDS x y z\nTYPE F F F\nSIZE 4 4 4\n" + size + data, "TYPE before SIZE"},
      {"blank.pcd", fields + size + " \n" + data, "line 8 is blank"},
      {"cr.pcd", fields + "\r\n" + size + data, "line 5 is blank"},
      {"vtab.pcd", "FIELDS\vw x y z\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n" + size + data,
       "line 1 holds the control character 0x0B"},
      {"nul.pcd", fields + std::string("WIDTH 2\0\n", 9) + "HEIGHT 1\nPOINTS 2\n" + data,
       "line 5 holds the control character 0x00"},
  };
  expectPcdsRefused(dir, cases, "corrupt PCD header: ");
  // The format's order with its optional lines left out, CRLF line ends, tabs
  // and empty lines are read.
  write(dir + "/ok.pcd", "# made by hand\r\nVERSION 0.7\r\n\nFIELDS\tx y z\r\nSIZE 4 4 4\r\n"
                         "TYPE F F F\r\nWIDTH 2\r\nPOINTS 2\r\nDATA ascii\r\n0 0 0\r\n1 1 1\r\n");
  EXPECT_EQ(io::readCloud(dir + "/ok.pcd").size(), 2u);
}
