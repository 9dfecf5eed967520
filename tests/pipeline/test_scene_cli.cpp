// topopose run on a room seen by one depth sensor (an organized PCD):
// --drop-planes labels the person and says what it set aside; without it
// the room joins everything and the frame aborts, saying why.
#include "scene.h"
#include "test_support.h"

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

namespace {
nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}
}  // namespace

TEST(SceneCli, DropPlanesLabelsTheSubjectAndSaysWhatWasSetAside) {
  const std::string dir = topopose::test::scratchDir("room");
  const auto scene = topopose::test::roomWithAPerson();
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/room.pcd", *scene.cloud), 0);
  const std::string run = "run --model human --quiet --no-track --cloud " + dir + "/room.pcd";

  ASSERT_EQ(topopose::test::runTopopose(run + " --out " + dir + "/whole", dir), 0);
  const auto whole = readJson(dir + "/whole/frames/0.json");
  EXPECT_EQ(whole["status"], "aborted") << whole.dump(2);
  EXPECT_EQ(whole["reason"], "hull_touches_border") << whole.dump(2);

  ASSERT_EQ(topopose::test::runTopopose(run + " --drop-planes --snapshots --out " + dir + "/room", dir), 0);
  const auto r = readJson(dir + "/room/frames/0.json");
  EXPECT_NE(r["status"], "aborted") << r.dump(2);
  EXPECT_EQ(r["settings"]["up"], nlohmann::json::parse("[0.0,-1.0,0.0]"));
  const std::string message = r["message"];
  EXPECT_NE(message.find("2 large plane(s) dropped; 2 subject(s) away from the edge of the view, "
                         "the largest kept, in its box "),
            std::string::npos)
      << message;
  // The grid is the subject's (about 2 m across at grid 100), not the room's.
  EXPECT_LT(r["grid"]["voxel_size"].get<double>(), 0.025) << r["grid"].dump();
}
