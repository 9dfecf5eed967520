// The scoring of FORMATS.md section 4 on frames small enough to score by
// hand: which parts decide, symmetric groups compared as sets, the default
// tolerance, and the counts of the report.
#include "topopose/evaluation/evaluation.h"

#include <gtest/gtest.h>

namespace {

using topopose::AbortReason;
using topopose::FrameResult;
using topopose::LabelledPart;
using topopose::ModelTree;
using topopose::io::Truth;
namespace ev = topopose::evaluation;

// A star: a torso with a head, two hands and an infinite "rest" limb.
ModelTree starModel() {
  ModelTree m;
  m.name = "star";
  m.parts = {"torso", "head", "hand_l", "hand_r", "rest"};
  m.edges = {{0, 1, 0.3}, {0, 2, 0.6}, {0, 3, 0.6}, {0, 4, 0.0}};
  m.edges[3].infinite = true;
  m.symmetric = {{2, 3}};
  return m;
}

Truth starTruth(int frame) {
  Truth t;
  t.frame = frame;
  t.parts = {{"torso", {0, 0, 1}}, {"head", {0, 0, 2}}, {"hand_l", {-1, 0, 1}}, {"hand_r", {1, 0, 1}}};
  return t;
}

FrameResult matched(int frame, const std::vector<std::pair<std::string, Eigen::Vector3d>>& parts) {
  FrameResult r;
  r.frame = frame;
  r.matched = true;
  for (const auto& [name, p] : parts) {
    LabelledPart lp;
    lp.name = name;
    lp.position = p;
    r.parts.push_back(lp);
  }
  return r;
}

TEST(Evaluation, TheSpecOfAModelIsItsFiniteLeavesAndItsGroups) {
  const ev::ScoringSpec spec = ev::scoringSpec(starModel());
  EXPECT_EQ(spec.extremities, (std::set<std::string>{"head", "hand_l", "hand_r"}));
  ASSERT_EQ(spec.symmetric.size(), 1u);
  EXPECT_EQ(spec.symmetric[0], (std::vector<std::string>{"hand_l", "hand_r"}));
}

TEST(Evaluation, ASymmetricPairIsComparedAsASet) {
  const ev::ScoringSpec spec = ev::scoringSpec(starModel());
  // Left and right swapped, each 0.05 off its truth: the same errors as
  // unswapped, since shape cannot tell the two apart.
  const FrameResult r = matched(
      0, {{"head", {0, 0, 2.1}}, {"hand_l", {1.05, 0, 1}}, {"hand_r", {-1, 0, 1.05}}});
  const auto e = ev::partErrors(r, starTruth(0), spec);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NEAR(e.at("head"), 0.1, 1e-12);
  EXPECT_NEAR(e.at("hand_l"), 0.05, 1e-12);
  EXPECT_NEAR(e.at("hand_r"), 0.05, 1e-12);
  // With one hand only, it is scored against the nearer truth.
  const auto one = ev::partErrors(matched(0, {{"hand_r", {-1, 0, 1.02}}}), starTruth(0), spec);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one.begin()->second, 0.02, 1e-12);
}

TEST(Evaluation, TheToleranceIsATenthOfTheTruthsExtentUnlessGiven) {
  // The farthest two truth parts are the hands, 2 apart.
  EXPECT_NEAR(ev::frameTolerance(starTruth(0), {}), 0.2, 1e-12);
  ev::EvalOptions o;
  o.tolerance = 0.05;
  EXPECT_EQ(ev::frameTolerance(starTruth(0), o), 0.05);
}

TEST(Evaluation, TheReportCountsMatchedWrongPartialAndAborted) {
  const ev::ScoringSpec spec = ev::scoringSpec(starModel());
  std::vector<FrameResult> results;
  // 0: right (every extremity within 0.2).
  results.push_back(matched(0, {{"head", {0, 0, 2.1}}, {"hand_l", {-1, 0, 1}}, {"hand_r", {1, 0, 1}}}));
  // 1: wrong: the head 0.5 off.
  results.push_back(matched(1, {{"head", {0, 0, 1.5}}, {"hand_l", {-1, 0, 1}}, {"hand_r", {1, 0, 1}}}));
  // 2: wrong: a hand missing from a matched frame.
  results.push_back(matched(2, {{"head", {0, 0, 2}}, {"hand_l", {-1, 0, 1}}}));
  // 3: partial, two extremities labelled, one right.
  FrameResult p = matched(3, {{"head", {0, 0, 2}}, {"hand_l", {0, 0, 0}}});
  p.matched = false;
  p.partial = true;
  results.push_back(p);
  // 4: aborted.
  FrameResult a;
  a.frame = 4;
  a.abort(AbortReason::EmptyHull, "empty");
  results.push_back(a);
  // 5: matched, but no truth: not scored.
  results.push_back(matched(5, {{"head", {0, 0, 2}}}));
  std::map<int, Truth> truth;
  for (int f = 0; f < 5; ++f) truth[f] = starTruth(f);

  const ev::EvalReport r = ev::evaluate(results, truth, spec, {});
  EXPECT_EQ(r.frames, 6);
  EXPECT_EQ(r.matched, 4);
  EXPECT_EQ(r.without_truth, 1);
  EXPECT_EQ(r.scored(), 3);
  EXPECT_EQ(r.false_positives, 2);
  EXPECT_EQ(r.false_positive_frames, (std::vector<int>{1, 2}));
  EXPECT_NEAR(r.falsePositiveRate(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.matchingRate(), 4.0 / 6.0, 1e-12);
  EXPECT_EQ(r.partial, 1);
  EXPECT_EQ(r.partial_extremities_labelled, 2);
  EXPECT_EQ(r.partial_extremities_right, 1);
  EXPECT_EQ(r.aborted_by_reason.at("empty_hull"), 1);
  EXPECT_EQ(r.parts.at("head").frames, 3);
  EXPECT_EQ(r.parts.at("head").within_tolerance, 2);
  EXPECT_EQ(r.parts.at("hand_r").missing, 1);
  // The torso is not an extremity: it never decides (unless all_parts).
  EXPECT_EQ(r.parts.at("torso").missing, 3);
  ev::EvalOptions all;
  all.all_parts = true;
  EXPECT_EQ(ev::evaluate(results, truth, spec, all).false_positives, 3);
}

TEST(Evaluation, TheMedianOfNoneOddAndEvenCounts) {
  EXPECT_EQ(ev::median({}), 0.0);
  EXPECT_EQ(ev::median({3, 1, 2}), 2.0);
  EXPECT_EQ(ev::median({4, 1, 3, 2}), 2.5);
}

}  // namespace
