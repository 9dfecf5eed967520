// `topopose export`: a run's parts as TRC and CSV trajectories, checked
// cell by cell on hand-written results.
#include "topopose/io/result_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using topopose::test::runTopopose;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> cells(const std::string& line, char sep) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

void writeFrame(const std::string& dir, int frame, const std::string& status) {
  topopose::FrameResult r;
  r.frame = frame;
  r.model = "human";
  if (status == "aborted") {
    r.abort(topopose::AbortReason::EmptyHull, "empty");
  } else {
    r.matched = status == "matched";
    r.partial = status == "partial";
    for (const std::string name : {"head", "neck", "pelvis", "hand_l", "hand_r", "foot_l", "foot_r"}) {
      if (r.partial && name == "hand_l") continue;
      topopose::LabelledPart p;
      p.name = name;
      p.position = Eigen::Vector3d(frame, 0.5, name == "head" ? 1.75 : 1.0);
      r.parts.push_back(p);
    }
    if (r.partial) r.missing = {"hand_l"};
  }
  topopose::io::writeResult(r, dir + "/frames/" + std::to_string(frame) + ".json");
}

}  // namespace

TEST(ExportCli, WritesTrcAndCsvWithEmptyCellsForMissingParts) {
  const std::string dir = topopose::test::scratchDir("export");
  writeFrame(dir + "/out", 0, "matched");
  writeFrame(dir + "/out", 1, "partial");
  writeFrame(dir + "/out", 2, "aborted");
  ASSERT_EQ(runTopopose("export " + dir + "/out --trc " + dir + "/take.trc --csv " + dir +
                            "/take.csv --fps 20",
                        dir),
            0)
      << slurp(dir + "/stderr.txt");
  const auto trc = lines(slurp(dir + "/take.trc"));
  ASSERT_EQ(trc.size(), 6u + 3u);
  EXPECT_EQ(trc[0], "PathFileType\t4\t(X/Y/Z)\ttake.trc");
  const auto rate = cells(trc[2], '\t');
  ASSERT_EQ(rate.size(), 8u);
  EXPECT_DOUBLE_EQ(std::stod(rate[0]), 20.0);
  EXPECT_EQ(rate[2], "3");  // frames
  EXPECT_EQ(rate[3], "7");  // markers: every part of the human model
  EXPECT_EQ(rate[4], "m");
  EXPECT_EQ(rate[6], "1");  // the first frame, 1-based
  const auto names = cells(trc[3], '\t');
  ASSERT_EQ(names.size(), 2u + 3u * 7u);
  EXPECT_EQ(names[2], "head");
  EXPECT_EQ(names[5], "neck");
  EXPECT_EQ(names[11], "hand_l");
  EXPECT_EQ(cells(trc[4], '\t')[2], "X1");
  EXPECT_TRUE(trc[5].empty());
  // Frame 2 (row 2): time 0.05 s at 20 fps, hand_l's cells empty.
  const auto row1 = cells(trc[7], '\t');
  ASSERT_EQ(row1.size(), 2u + 3u * 7u);
  EXPECT_EQ(row1[0], "2");
  EXPECT_DOUBLE_EQ(std::stod(row1[1]), 0.05);
  EXPECT_DOUBLE_EQ(std::stod(row1[2]), 1.0);   // head x = frame
  EXPECT_DOUBLE_EQ(std::stod(row1[4]), 1.75);  // head z
  EXPECT_TRUE(row1[11].empty() && row1[12].empty() && row1[13].empty());
  // The aborted frame is a row of empty cells.
  const auto row2 = cells(trc[8], '\t');
  ASSERT_EQ(row2.size(), 2u + 3u * 7u);
  for (std::size_t i = 2; i < row2.size(); ++i) EXPECT_TRUE(row2[i].empty()) << i;

  const auto csv = lines(slurp(dir + "/take.csv"));
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[0].rfind("frame,time,status,head_x,head_y,head_z,neck_x", 0), 0u) << csv[0];
  EXPECT_EQ(cells(csv[2], ',')[2], "partial");
  EXPECT_EQ(cells(csv[3], ',')[2], "aborted");
  EXPECT_EQ(cells(csv[1], ',').size(), 3u + 3u * 7u);
}

TEST(ExportCli, RefusesWhatItCannotWrite) {
  const std::string dir = topopose::test::scratchDir("export_bad");
  writeFrame(dir + "/out", 0, "matched");
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"export " + dir + "/out", "--trc"},
      {"export " + dir + "/out --trc " + dir + "/t.trc", "--fps"},
      {"export " + dir + "/nothere --csv " + dir + "/t.csv", "nothere"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(runTopopose(c.args, dir), 1) << c.args;
    EXPECT_NE(slurp(dir + "/stderr.txt").find(c.needle), std::string::npos)
        << c.args << "\n" << slurp(dir + "/stderr.txt");
  }
  EXPECT_FALSE(std::ifstream(dir + "/t.trc").good());
}
