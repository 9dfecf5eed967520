#include "topopose/common/error.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/io/files.h"
#include "topopose/io/result_io.h"
#include "topopose/io/tree_io.h"
#include "topopose/io/volume_io.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <fstream>

using topopose::InputError;
namespace io = topopose::io;

namespace {
topopose::SkeletonTree sampleTree() {
  topopose::SkeletonTree t;
  t.vertices = {{0, {0, 0, 1.7}, topopose::VertexKind::Ending, false, Eigen::Vector3d(0, 0, 1.8)},
                {1, {0, 0, 1.4}, topopose::VertexKind::Junction, false, std::nullopt},
                {2, {0.5, 0, 1.4}, topopose::VertexKind::Ending, true, std::nullopt}};
  t.edges = {{0, 1, 0.31, false}, {1, 2, 0.0, true}};
  t.cycles_broken = 1;
  t.cycle_cuts = {Eigen::Vector3d(0.2, 0.1, 1.0)};
  return t;
}
}  // namespace

TEST(TreeIo, RoundTrip) {
  const std::string dir = topopose::test::scratchDir("tree");
  io::writeTree(sampleTree(), dir + "/tree.json");
  const topopose::SkeletonTree t = io::readTree(dir + "/tree.json");
  ASSERT_EQ(t.vertices.size(), 3u);
  ASSERT_EQ(t.edges.size(), 2u);
  EXPECT_TRUE(t.isTree());
  EXPECT_EQ(t.vertices[1].kind, topopose::VertexKind::Junction);
  EXPECT_TRUE(t.vertices[2].anchor);
  ASSERT_TRUE(t.vertices[0].tip.has_value());
  EXPECT_TRUE(t.vertices[0].tip->isApprox(Eigen::Vector3d(0, 0, 1.8)));
  EXPECT_DOUBLE_EQ(t.edges[0].weight, 0.31);
  EXPECT_TRUE(t.edges[1].infinite);
  EXPECT_EQ(t.cycles_broken, 1);
  EXPECT_EQ(t.edges[0].radius, 0.0);  // none written: unknown
  EXPECT_FALSE(t.vertices[0].cut);
}

// An ending made by cutting a cycle says so, and reads back.
TEST(TreeIo, CutEndingsRoundTrip) {
  const std::string dir = topopose::test::scratchDir("tree_cut");
  topopose::SkeletonTree in = sampleTree();
  in.vertices[0].cut = true;
  in.vertices[0].tip_capped = true;
  io::writeTree(in, dir + "/tree.json");
  const auto j = io::readJsonFile(dir + "/tree.json");
  EXPECT_TRUE(j["vertices"][0]["cut"].get<bool>());
  EXPECT_TRUE(j["vertices"][0]["tip_capped"].get<bool>());
  EXPECT_FALSE(j["vertices"][1].contains("cut"));
  EXPECT_FALSE(j["vertices"][1].contains("tip_capped"));
  const topopose::SkeletonTree t = io::readTree(dir + "/tree.json");
  EXPECT_TRUE(t.vertices[0].cut);
  EXPECT_TRUE(t.vertices[0].tip_capped);
  EXPECT_FALSE(t.vertices[2].cut);
  EXPECT_FALSE(t.vertices[2].tip_capped);
}

// The bumps a tree lost (skeleton_graph.h): written when there were any,
// read back, in the tree file and in a result.
TEST(TreeIo, BumpsPrunedRoundTrip) {
  const std::string dir = topopose::test::scratchDir("tree_bumps");
  topopose::SkeletonTree in = sampleTree();
  io::writeTree(in, dir + "/none.json");
  EXPECT_FALSE(io::readJsonFile(dir + "/none.json").contains("bumps_pruned"));
  EXPECT_EQ(io::readTree(dir + "/none.json").bumps_pruned, 0);
  in.bumps_pruned = 3;
  io::writeTree(in, dir + "/tree.json");
  EXPECT_EQ(io::readJsonFile(dir + "/tree.json")["bumps_pruned"], 3);
  EXPECT_EQ(io::readTree(dir + "/tree.json").bumps_pruned, 3);
  topopose::FrameResult r;
  r.frame = 4;
  r.model = "human";
  r.bumps_pruned = 2;
  r.tree = in;
  io::writeResult(r, dir + "/4.json");
  EXPECT_EQ(io::readJsonFile(dir + "/4.json")["bumps_pruned"], 2);
  const topopose::FrameResult back = io::readResult(dir + "/4.json");
  EXPECT_EQ(back.bumps_pruned, 2);
  ASSERT_TRUE(back.tree.has_value());
  EXPECT_EQ(back.tree->bumps_pruned, 3);
}

// Hull radii on an edge: written when known (radius > 0), read back; an
// edge without them reads as unknown (0).
TEST(TreeIo, EdgeRadiiRoundTrip) {
  const std::string dir = topopose::test::scratchDir("tree_radii");
  topopose::SkeletonTree in = sampleTree();
  in.edges[0].radius = 0.047;
  in.edges[0].radius_a = 0.061;
  in.edges[0].radius_b = 0.0385;
  io::writeTree(in, dir + "/tree.json");
  const auto j = io::readJsonFile(dir + "/tree.json");
  EXPECT_DOUBLE_EQ(j["edges"][0]["radius"].get<double>(), 0.047);
  EXPECT_DOUBLE_EQ(j["edges"][0]["radius_a"].get<double>(), 0.061);
  EXPECT_DOUBLE_EQ(j["edges"][0]["radius_b"].get<double>(), 0.0385);
  EXPECT_FALSE(j["edges"][1].contains("radius"));
  EXPECT_FALSE(j["edges"][1].contains("radius_a"));
  const topopose::SkeletonTree t = io::readTree(dir + "/tree.json");
  ASSERT_EQ(t.edges.size(), 2u);
  EXPECT_DOUBLE_EQ(t.edges[0].radius, 0.047);
  EXPECT_DOUBLE_EQ(t.edges[0].radius_a, 0.061);
  EXPECT_DOUBLE_EQ(t.edges[0].radius_b, 0.0385);
  EXPECT_EQ(t.edges[1].radius, 0.0);
  EXPECT_EQ(t.edges[1].radius_a, 0.0);
  EXPECT_EQ(t.edges[1].radius_b, 0.0);
  // The same inside a result file.
  topopose::FrameResult r;
  r.frame = 4;
  r.tree = in;
  io::writeResult(r, dir + "/4.json");
  const topopose::FrameResult back = io::readResult(dir + "/4.json");
  ASSERT_TRUE(back.tree.has_value());
  EXPECT_DOUBLE_EQ(back.tree->edges[0].radius_b, 0.0385);
}

TEST(TreeIo, RefusesBadTreesNamingTheKey) {
  const std::string dir = topopose::test::scratchDir("badtree");
  auto refused = [&](const std::string& text, const std::string& needle) {
    std::ofstream(dir + "/t.json") << text;
    try {
      io::readTree(dir + "/t.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("t.json"), std::string::npos) << e.what();
    }
  };
  refused("{", "JSON");
  refused(R"({"edges": []})", "vertices");
  refused(R"({"vertices": [{"id": 0}], "edges": []})", "vertices[0].position");
  refused(R"({"vertices": [{"id": 1, "position": [0,0,0]}], "edges": []})", "vertices[0].id");
  refused(R"({"vertices": [{"id": 0, "position": [0,0,0], "kind": "leaf"}], "edges": []})", "kind");
  refused(R"({"vertices": [{"id": 0, "position": [0,0,0]}], "edges": [{"a": 0, "b": 3, "weight": 1}]})",
          "edges[0].b");
  refused(R"({"vertices": [{"id": 0, "position": [0,0,0]}, {"id": 1, "position": [0,0,1]}],
              "edges": [{"a": 0, "b": 1, "weight": -1}]})", "edges[0].weight");
  const std::string two = R"({"vertices": [{"id": 0, "position": [0,0,0]}, {"id": 1, "position": [0,0,1]}],
                              "edges": [{"a": 0, "b": 1, "weight": 1, )";
  refused(two + R"("radius": -0.1}]})", "\"edges[0].radius\": expected a radius of 0 or more, got -0.1");
  refused(two + R"("radius": 0.1, "radius_a": "thick"}]})", "\"edges[0].radius_a\": expected a number");
  refused(two + R"("radius": 0.1, "radius_b": -2}]})", "\"edges[0].radius_b\"");
  refused(two + R"("radius": null}]})", "\"edges[0].radius\": expected a number");
}

TEST(ResultIo, RoundTripOfAMatchedAndAnAbortedFrame) {
  const std::string dir = topopose::test::scratchDir("result");
  topopose::FrameResult r;
  r.frame = 12;
  r.matched = true;
  r.distance = 0.183;
  r.threshold = 2.0;
  r.model = "human";
  r.grid = topopose::GridInfo{{100, 100, 92}, 0.024, {-1.188, -1.188, 0.012}};
  r.timings_ms = {{"hull", 4.1}, {"total", 15.0}};
  r.parts = {{"head", {0.01, 0.03, 1.71}, {0.0, 0.0, 1.6}, 0, std::nullopt}};
  r.tree = sampleTree();
  r.cycles_broken = 1;
  io::writeResult(r, dir + "/12.json");
  const auto j = io::readJsonFile(dir + "/12.json");
  EXPECT_EQ(j["status"], "matched");
  EXPECT_TRUE(j["reason"].is_null());
  EXPECT_EQ(j["parts"][0]["name"], "head");
  EXPECT_EQ(j["grid"]["dims"][2], 92);
  const topopose::FrameResult back = io::readResult(dir + "/12.json");
  EXPECT_EQ(back.frame, 12);
  EXPECT_TRUE(back.matched);
  EXPECT_DOUBLE_EQ(*back.distance, 0.183);
  ASSERT_EQ(back.parts.size(), 1u);
  EXPECT_TRUE(back.parts[0].skeleton_position.isApprox(Eigen::Vector3d(0, 0, 1.6)));
  ASSERT_TRUE(back.tree.has_value());
  EXPECT_EQ(back.tree->vertices.size(), 3u);
  // A result file is also a tree file.
  EXPECT_EQ(io::readTree(dir + "/12.json").edges.size(), 2u);

  topopose::FrameResult a;
  a.frame = 3;
  a.parts = r.parts;
  a.abort(topopose::AbortReason::SkeletonHasCycle, "the skeleton has a cycle");
  io::writeResult(a, dir + "/3.json");
  const auto ja = io::readJsonFile(dir + "/3.json");
  EXPECT_EQ(ja["status"], "aborted");
  EXPECT_EQ(ja["reason"], "skeleton_has_cycle");
  EXPECT_TRUE(ja["parts"].empty());
  EXPECT_EQ(io::readResult(dir + "/3.json").reason, topopose::AbortReason::SkeletonHasCycle);
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2);
}

// `--grid auto`: the grid's fit is written as grid.fitted (a radius of 0,
// nothing measured, as null) and read back; a grid given writes none.
TEST(ResultIo, TheGridsFitRoundTrips) {
  const std::string dir = topopose::test::scratchDir("result-fit");
  topopose::FrameResult r;
  r.frame = 1;
  r.model = "human";
  r.grid = topopose::GridInfo{{187, 149, 118}, 0.018, {-1.3, -1.1, -0.9}};
  r.grid->first_grid = 100;
  r.grid->limb_radius = 1.18;
  io::writeResult(r, dir + "/1.json");
  const auto j = io::readJsonFile(dir + "/1.json");
  EXPECT_EQ(j["grid"]["fitted"]["first_grid"], 100);
  EXPECT_EQ(j["grid"]["fitted"]["limb_radius"], 1.18);
  const topopose::FrameResult back = io::readResult(dir + "/1.json");
  ASSERT_TRUE(back.grid);
  EXPECT_EQ(back.grid->first_grid, 100);
  EXPECT_DOUBLE_EQ(back.grid->limb_radius, 1.18);
  r.grid->limb_radius = 0;
  io::writeResult(r, dir + "/1.json");
  EXPECT_TRUE(io::readJsonFile(dir + "/1.json")["grid"]["fitted"]["limb_radius"].is_null());
  EXPECT_EQ(io::readResult(dir + "/1.json").grid->limb_radius, 0.0);
  r.grid->first_grid = 0;
  io::writeResult(r, dir + "/1.json");
  EXPECT_FALSE(io::readJsonFile(dir + "/1.json")["grid"].contains("fitted"));
  // A bad fit names its key.
  auto j2 = j;
  j2["grid"]["fitted"]["first_grid"] = 2.5;
  std::ofstream(dir + "/2.json") << j2.dump();
  try {
    io::readResult(dir + "/2.json");
    ADD_FAILURE() << "a first_grid of 2.5 was read";
  } catch (const topopose::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.fitted.first_grid"), std::string::npos) << e.what();
  }
}

TEST(VolumeIo, RoundTripSnapsToTheLatticeAndRefusesCorruptFiles) {
  const std::string dir = topopose::test::scratchDir("volume");
  topopose::VoxelGrid g({10, 8, 6}, {0.5, -0.25, 1.0}, 0.05);
  g.set(1, 2, 3, 1);
  g.set(9, 7, 5, 1);
  g.set(4, 4, 4, 1);
  io::writeVolume(g, dir + "/hull.pcd");
  const topopose::VoxelGrid back = io::readVolume(dir + "/hull.pcd", 0.05, g.origin());
  EXPECT_EQ(back.count(), 3u);
  for (const Eigen::Vector3i& v : {Eigen::Vector3i(1, 2, 3), Eigen::Vector3i(9, 7, 5)}) {
    const Eigen::Vector3i w = back.toVoxel(g.toWorld(v));
    ASSERT_TRUE(back.contains(w));
    EXPECT_TRUE(back.at(w));
  }
  io::writeVolume(g, dir + "/hull_ascii.pcd", true);
  EXPECT_EQ(io::readVolume(dir + "/hull_ascii.pcd", 0.05).count(), 3u);
  std::ofstream(dir + "/corrupt.pcd") << "# .PCD v0.7\nFIELDS x y z\nSIZE 4 4\nnonsense\n";
  EXPECT_THROW(io::readVolume(dir + "/corrupt.pcd", 0.05), InputError);
  EXPECT_THROW(io::readVolume(dir + "/absent.pcd", 0.05), InputError);
}

TEST(ResultIo, RoundTripOfAPartialFrameWithConfidenceAndHypotheses) {
  const std::string dir = topopose::test::scratchDir("result_partial");
  topopose::FrameResult r;
  r.frame = 7;
  r.partial = true;
  r.missing = {"hand_l", "hand_r"};
  r.distance = 0.31;
  r.confidence = 0.42;
  r.model = "human";
  r.parts = {{"head", {0.0, 0.0, 1.7}, {0.0, 0.0, 1.6}, 2, 0.42}};
  r.hypotheses = {{"closing 0", "aborted", std::nullopt}, {"closing 1", "partial", 0.31}};
  r.hypothesis = 1;
  r.labellings = {{0.31, {{"head", {0.0, 0.0, 1.7}, {0.0, 0.0, 1.6}, 2, std::nullopt}}},
                  {0.5, {{"head", {0.3, 0.0, 1.2}, {0.3, 0.0, 1.2}, 4, std::nullopt}}}};
  io::writeResult(r, dir + "/7.json");
  const auto j = io::readJsonFile(dir + "/7.json");
  EXPECT_EQ(j["status"], "partial");
  EXPECT_TRUE(j["reason"].is_null());
  EXPECT_EQ(j["missing"].dump(), R"(["hand_l","hand_r"])");
  EXPECT_EQ(j["hypotheses"]["tried"], 2);
  const topopose::FrameResult back = io::readResult(dir + "/7.json");
  EXPECT_FALSE(back.matched);
  EXPECT_TRUE(back.partial);
  EXPECT_EQ(back.missing, r.missing);
  ASSERT_TRUE(back.confidence.has_value());
  EXPECT_DOUBLE_EQ(*back.confidence, 0.42);
  ASSERT_EQ(back.parts.size(), 1u);
  ASSERT_TRUE(back.parts[0].confidence.has_value());
  EXPECT_DOUBLE_EQ(*back.parts[0].confidence, 0.42);
  ASSERT_EQ(back.hypotheses.size(), 2u);
  EXPECT_EQ(back.hypothesis, 1);
  EXPECT_EQ(back.hypotheses[1].status, "partial");
  ASSERT_EQ(back.labellings.size(), 2u);
  EXPECT_DOUBLE_EQ(back.labellings[1].distance, 0.5);
  ASSERT_EQ(back.labellings[1].parts.size(), 1u);
  EXPECT_EQ(back.labellings[1].parts[0].vertex, 4);
  EXPECT_TRUE(back.labellings[1].parts[0].position.isApprox(Eigen::Vector3d(0.3, 0.0, 1.2)));
  // A labelling without its distance is refused naming the key.
  std::ofstream(dir + "/badl.json")
      << R"({"frame": 1, "status": "matched", "parts": [], "labellings": [{"parts": []}]})";
  try {
    io::readResult(dir + "/badl.json");
    FAIL() << "accepted a labelling without a distance";
  } catch (const topopose::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("labellings[0]"), std::string::npos) << e.what();
  }
  // A status that is none of the three is refused naming the key.
  std::ofstream(dir + "/bad.json") << R"({"frame": 1, "status": "maybe", "parts": []})";
  try {
    io::readResult(dir + "/bad.json");
    FAIL() << "accepted a bad status";
  } catch (const topopose::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("status"), std::string::npos) << e.what();
  }
}

// What the sequence pass did goes with the frame; an ambiguous frame keeps
// the extremities its labelling could not place.
TEST(ResultIo, RoundTripOfTheSequencePassAndAnAmbiguousFrame) {
  const std::string dir = topopose::test::scratchDir("result_track");
  topopose::FrameResult r;
  r.frame = 3;
  r.labellings = {{0.4, {{"head", {0.0, 0.0, 1.7}, {0.0, 0.0, 1.6}, 2, std::nullopt}}}};
  r.abort(topopose::AbortReason::Ambiguous, "ambiguous");
  r.missing = {"hand_r"};
  topopose::TrackInfo t;
  t.labelling = 2;
  t.changed = true;
  t.swapped = {"hand_l/hand_r"};
  t.jumps = {"foot_l"};
  t.why = "motion";
  r.track = t;
  io::writeResult(r, dir + "/3.json");
  const auto j = io::readJsonFile(dir + "/3.json");
  EXPECT_EQ(j["status"], "aborted");
  EXPECT_EQ(j["missing"].dump(), R"(["hand_r"])");
  EXPECT_EQ(j["track"].dump(),
            R"({"labelling":2,"changed":true,"lifted":false,"swapped":["hand_l/hand_r"],)"
            R"("jumps":["foot_l"],"why":"motion"})");
  const topopose::FrameResult back = io::readResult(dir + "/3.json");
  EXPECT_EQ(back.reason, topopose::AbortReason::Ambiguous);
  EXPECT_EQ(back.missing, r.missing);
  ASSERT_TRUE(back.track.has_value());
  EXPECT_EQ(*back.track, t);
  // Without the pass, no track; a bad one is refused naming its key.
  r.track.reset();
  io::writeResult(r, dir + "/4.json");
  EXPECT_FALSE(io::readJsonFile(dir + "/4.json").contains("track"));
  EXPECT_FALSE(io::readResult(dir + "/4.json").track.has_value());
  std::ofstream(dir + "/bad.json")
      << R"({"frame": 1, "status": "matched", "parts": [], "track": {"labelling": -1,)"
      << R"( "changed": false, "lifted": false, "swapped": [], "jumps": [], "why": ""}})";
  try {
    io::readResult(dir + "/bad.json");
    FAIL() << "accepted a bad track";
  } catch (const topopose::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("track.labelling"), std::string::npos) << e.what();
  }
}
