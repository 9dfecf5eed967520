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
VoxelGrid stickPerson(double lift = 6) {
  const V pelvis(30, 20, 40 + lift), neck(30, 20, 67 + lift), head(30, 20, 80 + lift);
  const V hands[2] = {V(8, 20, 45 + lift), V(52, 20, 45 + lift)};
  const V feet[2] = {V(22, 20, lift), V(38, 20, lift)};
  return topopose::test::voxelise(Eigen::Vector3i(60, 40, 100), [&](const V& p) {
    using topopose::test::segmentDistance;
    bool in = segmentDistance(p, pelvis, neck) <= 6.5 || segmentDistance(p, neck, head) <= 5;
    for (int s = 0; s < 2; ++s)
      in = in || segmentDistance(p, neck, hands[s]) <= 2.5 || segmentDistance(p, pelvis, feet[s]) <= 3;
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
