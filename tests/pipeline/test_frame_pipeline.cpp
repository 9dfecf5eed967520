// pipeline::FramePipeline: the method on one hull, as a library call.
#include "topopose/pipeline/frame_pipeline.h"

#include "topopose/io/model_io.h"

#include "shapes.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

using topopose::AbortReason;
using topopose::FrameResult;
using topopose::VoxelGrid;
using topopose::pipeline::FramePipeline;
using topopose::pipeline::FrameStages;
using topopose::pipeline::Pick;
using V = Eigen::Vector3d;

namespace {

// A human's hull of capsules (voxel units, z up): head, trunk, arms down and
// out, legs apart, `lift` voxels above the bottom of the grid.
// `lumps`: balls of radius 3.5 on the trunk, at these heights above the
// pelvis, half out of it towards the front and the back in turn.
VoxelGrid stickPerson(double lift = 6, const std::vector<double>& lumps = {}) {
  const V pelvis(30, 20, 40 + lift), neck(30, 20, 67 + lift), head(30, 20, 80 + lift);
  const V hands[2] = {V(8, 20, 45 + lift), V(52, 20, 45 + lift)};
  const V feet[2] = {V(22, 20, lift), V(38, 20, lift)};
  return topopose::test::voxelise(Eigen::Vector3i(60, 40, 100), [&](const V& p) {
    using topopose::test::segmentDistance;
    bool in = segmentDistance(p, pelvis, neck) <= 6.5 || segmentDistance(p, neck, head) <= 5;
    for (int s = 0; s < 2; ++s)
      in = in || segmentDistance(p, neck, hands[s]) <= 2.5 || segmentDistance(p, pelvis, feet[s]) <= 3;
    for (std::size_t i = 0; i < lumps.size(); ++i)
      in = in || (p - (pelvis + V(0, (i % 2 ? -1 : 1) * 8.25, lumps[i]))).norm() <= 3.5;
    return in;
  });
}

// The built-in human (data/models/human.json).
topopose::ModelTree human() {
  return topopose::io::readModel("human", topopose::io::modelSearchDirs(TOPOPOSE_DATA_DIR));
}

std::map<std::string, V> positions(const FrameResult& r) {
  std::map<std::string, V> out;
  for (const auto& p : r.parts) out[p.name] = p.position;
  return out;
}

}  // namespace

TEST(FramePipeline, LabelsAStickPerson) {
  FramePipeline labeller;
  labeller.setModel(human());
  FrameStages stages;
  const FrameResult r = labeller.process(stickPerson(), &stages);
  ASSERT_TRUE(r.matched) << r.message;
  EXPECT_EQ(r.model, "human");
  EXPECT_TRUE(r.hypotheses.empty()) << "closing 0 matched: the larger closings are not computed";
  const auto at = positions(r);
  ASSERT_EQ(at.size(), 7u);
  EXPECT_NEAR(at.at("head").z(), 6 + 80 + 5, 3.0);
  for (const char* hand : {"hand_l", "hand_r"}) {
    EXPECT_NEAR(at.at(hand).z(), 6 + 45, 4.0) << hand;
    EXPECT_GT(std::abs(at.at(hand).x() - 30), 18) << hand;
  }
  for (const char* foot : {"foot_l", "foot_r"}) EXPECT_LT(at.at(foot).z(), 6 + 4.0) << foot;
  EXPECT_GT(stages.hull.count(), 0u);
  EXPECT_GT(stages.skeleton.count(), 0u);
  ASSERT_TRUE(r.confidence.has_value());
  for (const char* k : {"hull", "thinning", "graph", "matching"}) EXPECT_EQ(r.timings_ms.count(k), 1u) << k;
}

TEST(FramePipeline, PickingByDistanceAlignsEveryClosing) {
  FramePipeline labeller;
  labeller.setModel(human());
  topopose::pipeline::FrameParameters p;
  p.pick = Pick::Distance;
  labeller.setParameters(p);
  const FrameResult r = labeller.process(stickPerson());
  ASSERT_TRUE(r.matched) << r.message;
  ASSERT_EQ(r.hypotheses.size(), 3u);
  EXPECT_EQ(r.hypotheses[0].name, "closing 0");
  EXPECT_EQ(r.hypotheses[2].name, "closing 2");
  ASSERT_GE(r.hypothesis, 0);
}

TEST(FramePipeline, AbortsWhatItCannotLabel) {
  FramePipeline labeller;
  labeller.setModel(human());
  const VoxelGrid empty(Eigen::Vector3i(20, 20, 20), V::Zero(), 1.0);
  const FrameResult e = labeller.process(empty);
  EXPECT_FALSE(e.matched || e.partial);
  EXPECT_EQ(e.reason, AbortReason::EmptyHull) << e.message;
  // Feet on the grid's floor: a complete model may not leave the volume,
  // and the hull is still handed back to look at.
  FrameStages stages;
  const FrameResult b = labeller.process(stickPerson(0), &stages);
  EXPECT_EQ(b.reason, AbortReason::HullTouchesBorder) << b.message;
  EXPECT_GT(stages.hull.count(), 0u);
  EXPECT_EQ(stages.skeleton.count(), 0u);
  // A threshold below the frame's distance.
  topopose::pipeline::FrameParameters strict;
  strict.matching.threshold = 1e-6;
  labeller.setParameters(strict);
  EXPECT_EQ(labeller.process(stickPerson()).reason, AbortReason::DistanceAboveThreshold);
}

// Lumps on the trunk grow skeleton branches; they are pruned as bumps
// (graph::TreeOptions::bump_factor), the count is reported, and since the
// tree with its bumps puts every extremity in the same place, nothing is
// demoted.
TEST(FramePipeline, BumpsOfTheHullArePrunedAndCounted) {
  FramePipeline labeller;
  labeller.setModel(human());
  topopose::pipeline::FrameParameters prune;
  prune.bump_factor = 2.0;
  labeller.setParameters(prune);
  const FrameResult plain = labeller.process(stickPerson());
  ASSERT_TRUE(plain.matched) << plain.message;
  EXPECT_EQ(plain.bumps_pruned, 0);
  const VoxelGrid lumpy = stickPerson(6, {8, 14, 20});
  const FrameResult r = labeller.process(lumpy);
  ASSERT_TRUE(r.matched) << r.message;
  EXPECT_GE(r.bumps_pruned, 2);
  ASSERT_TRUE(r.tree.has_value());
  EXPECT_EQ(r.tree->bumps_pruned, r.bumps_pruned);
  const auto at = positions(r), was = positions(plain);
  for (const char* part : {"head", "hand_l", "hand_r", "foot_l", "foot_r"})
    EXPECT_LT((at.at(part) - was.at(part)).norm(), 1.5) << part;
  // Kept (the default), they are extra branches of the tree.
  labeller.setParameters({});
  const FrameResult k = labeller.process(lumpy);
  EXPECT_EQ(k.bumps_pruned, 0);
  ASSERT_TRUE(k.tree.has_value());
  EXPECT_GT(k.tree->vertices.size(), r.tree->vertices.size());
}

// The stub check (FrameParameters::end_slenderness, the model's by
// default: 0 for the human): the winner keeps an extremity only where the
// tree without its stubby end branches puts it too. The stick person's
// head (a branch about 13 voxels long and 5 thick) is stubby at S = 5, its
// limbs (12-13 lengths per radius) are not: the head is reported missing,
// the frame partial, the note says why, and the others keep their places.
// Below the head's slenderness nothing changes.
TEST(FramePipeline, TheStubCheckReportsALabelOnAStubbyEndMissing) {
  FramePipeline labeller;
  labeller.setModel(human());
  const FrameResult plain = labeller.process(stickPerson());
  ASSERT_TRUE(plain.matched) << plain.message;
  topopose::pipeline::FrameParameters check;
  check.end_slenderness = 5.0;
  labeller.setParameters(check);
  const FrameResult r = labeller.process(stickPerson());
  EXPECT_TRUE(r.partial) << r.message;
  EXPECT_EQ(r.missing, std::vector<std::string>{"head"});
  EXPECT_NE(r.message.find("end_slenderness"), std::string::npos) << r.message;
  EXPECT_EQ(r.bumps_pruned, 0) << "the reported tree keeps its branches";
  const auto at = positions(r), was = positions(plain);
  for (const char* part : {"hand_l", "hand_r", "foot_l", "foot_r"})
    EXPECT_LT((at.at(part) - was.at(part)).norm(), 1e-9) << part;
  check.end_slenderness = 1.5;
  labeller.setParameters(check);
  const FrameResult low = labeller.process(stickPerson());
  EXPECT_TRUE(low.matched) << low.message;
  EXPECT_EQ(positions(low).size(), was.size());
  // A threshold that the tree without the head does not meet: that tree
  // cannot be aligned, so every extremity rests on the stub.
  ASSERT_TRUE(plain.distance.has_value());
  check.end_slenderness = 5.0;
  check.matching.threshold = *plain.distance + 1e-6;
  labeller.setParameters(check);
  const FrameResult tight = labeller.process(stickPerson());
  EXPECT_TRUE(tight.partial) << tight.message;
  EXPECT_EQ(tight.missing.size(), 5u) << tight.message;
  EXPECT_NE(tight.message.find("not at all"), std::string::npos) << tight.message;
}
