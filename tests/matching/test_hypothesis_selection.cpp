// matching::HypothesisSelection: the winner among a frame's trees, by the
// rules of docs/ALGORITHMS.md section 7, on small exact trees.
#include "topopose/matching/hypothesis_selection.h"

#include "topopose/io/model_io.h"
#include "tree_builder.h"

#include <gtest/gtest.h>

namespace {

using topopose::AbortReason;
using topopose::FrameResult;
using topopose::SkeletonTree;
using topopose::matching::HypothesisSelection;
using topopose::matching::HypothesisSource;
using topopose::matching::Pick;

topopose::ModelTree human() {
  return topopose::io::readModel("human", topopose::io::modelSearchDirs(TOPOPOSE_DATA_DIR));
}

// A person standing, arms out (z up); `arm` is the arms' length, which moves
// the alignment's distance from the model's proportions.
SkeletonTree person(double arm) {
  topopose::test::TreeBuilder b;
  const int neck = b.vertex({0, 0, 1.45}), pelvis = b.vertex({0, 0, 0.95});
  b.edge(neck, b.leaf({0, 0, 1.75}));
  b.edge(neck, b.leaf({arm, 0, 1.3}));
  b.edge(neck, b.leaf({-arm, 0, 1.3}));
  b.edge(neck, pelvis);
  b.edge(pelvis, b.leaf({0.15, 0, 0.03}));
  b.edge(pelvis, b.leaf({-0.15, 0, 0.03}));
  return b.tree;
}

// Three ends: no human.
SkeletonTree stick() {
  topopose::test::TreeBuilder b;
  const int j = b.vertex({0, 0, 1});
  b.edge(j, b.leaf({0, 0, 1.8}));
  b.edge(j, b.leaf({0.2, 0, 0}));
  b.edge(j, b.leaf({-0.2, 0, 0}));
  return b.tree;
}

HypothesisSource source(const std::string& name, int closing, std::size_t tag) {
  HypothesisSource s;
  s.name = name;
  s.closing = closing;
  s.tag = tag;
  return s;
}

}  // namespace

TEST(HypothesisSelection, OneTreeIsLabelledAsTheRegistrationLabelsIt) {
  const topopose::ModelTree model = human();
  topopose::matching::MatchingParameters p;
  HypothesisSelection pick(model, p, Pick::Closing, FrameResult{});
  pick.addTrees({person(0.75)}, {}, source("tree", 0, 7));
  const FrameResult r = pick.report();

  topopose::matching::TreeMatchingRegistration reg;
  reg.setModel(model);
  reg.setParameters(p);
  reg.setInputTree(person(0.75));
  FrameResult direct;
  reg.align(direct);
  ASSERT_TRUE(r.matched) << r.message;
  EXPECT_EQ(r.distance, direct.distance);
  EXPECT_EQ(r.confidence, direct.confidence);
  ASSERT_EQ(r.parts.size(), direct.parts.size());
  for (std::size_t i = 0; i < r.parts.size(); ++i) EXPECT_EQ(r.parts[i].position, direct.parts[i].position);
  EXPECT_TRUE(r.hypotheses.empty()) << "one hypothesis is not listed";
  EXPECT_EQ(pick.winnerTag(), std::optional<std::size_t>(7));
}

TEST(HypothesisSelection, MatchedBeatsPartialThenClosingOrDistanceDecides) {
  const topopose::ModelTree model = human();
  const topopose::matching::MatchingParameters p;
  // Closing 0: a stick (partial at best); closing 1: a person with odd arms;
  // closing 2: a person of the model's proportions (the lower distance).
  for (Pick rule : {Pick::Closing, Pick::Distance}) {
    HypothesisSelection pick(model, p, rule, FrameResult{});
    pick.addTrees({stick()}, {}, source("closing 0", 0, 0));
    EXPECT_FALSE(pick.settled(0));
    pick.addTrees({person(1.4)}, {}, source("closing 1", 1, 1));
    EXPECT_EQ(pick.settled(1), rule == Pick::Closing);
    pick.addTrees({person(0.75)}, {}, source("closing 2", 2, 2));
    const FrameResult r = pick.report();
    ASSERT_TRUE(r.matched);
    ASSERT_EQ(r.hypotheses.size(), 3u);
    EXPECT_NE(r.hypotheses[0].status, "matched");
    const std::size_t want = rule == Pick::Closing ? 1 : 2;
    EXPECT_EQ(pick.winnerTag(), std::optional<std::size_t>(want));
    EXPECT_EQ(r.hypothesis, static_cast<int>(want));
    EXPECT_LT(*r.hypotheses[2].distance, *r.hypotheses[1].distance);
  }
}

TEST(HypothesisSelection, NothingAlignedReportsTheDefaultClosingsAbort) {
  const topopose::ModelTree model = human();
  HypothesisSelection pick(model, {}, Pick::Closing, FrameResult{}, 1);
  pick.addAborted(source("closing 0", 0, 0), AbortReason::HullTouchesBorder, "border 0");
  pick.addAborted(source("closing 1", 1, 0), AbortReason::SkeletonHasCycle, "cycle 1", stick());
  pick.addAborted(source("closing 2", 2, 0), AbortReason::EmptyHull, "empty 2");
  const FrameResult r = pick.report();
  EXPECT_EQ(r.reason, AbortReason::SkeletonHasCycle);
  EXPECT_EQ(r.message, "cycle 1");
  EXPECT_TRUE(r.tree.has_value());
  EXPECT_EQ(r.hypotheses.size(), 3u);
  EXPECT_FALSE(pick.winnerTag());
  // Without a default closing, the first abort is reported.
  HypothesisSelection first(model, {}, Pick::Closing, FrameResult{});
  first.addAborted(source("closing 0", 0, 0), AbortReason::HullTouchesBorder, "border 0");
  first.addAborted(source("closing 1", 1, 0), AbortReason::EmptyHull, "empty 1");
  EXPECT_EQ(first.report().reason, AbortReason::HullTouchesBorder);
}

TEST(HypothesisSelection, KeepConfirmedKeepsTheExtremitiesTheOtherLabellingPutsAlike) {
  const topopose::ModelTree model = human();
  HypothesisSelection pick(model, {}, Pick::Closing, FrameResult{});
  pick.addTrees({person(0.75)}, {}, source("tree", 0, 0));
  const FrameResult reported = pick.report();
  ASSERT_TRUE(reported.matched) << reported.message;
  auto at = [](const FrameResult& r, const std::string& name) {
    for (const auto& p : r.parts)
      if (p.name == name) return p.position;
    return Eigen::Vector3d(Eigen::Vector3d::Constant(1e9));
  };
  // The extremities' extent: hand to hand, 1.5; 15% of it is 0.225.
  FrameResult other = reported;
  for (auto& p : other.parts) {
    if (p.name == "head") p.position += Eigen::Vector3d(0.3, 0, 0);    // beyond: not confirmed
    if (p.name == "foot_l") p.position += Eigen::Vector3d(0.1, 0, 0);  // within
    if (p.name == "hand_l") p.name = "hand_r";                          // a swap counts alike
    else if (p.name == "hand_r") p.name = "hand_l";
  }
  FrameResult r = reported;
  pick.keepConfirmed(r, other, 0.15, "not clear");
  EXPECT_FALSE(r.matched);
  EXPECT_TRUE(r.partial);
  EXPECT_EQ(r.missing, std::vector<std::string>{"head"});
  EXPECT_NE(r.message.find("head: not clear"), std::string::npos) << r.message;
  for (const char* kept : {"hand_l", "hand_r", "foot_l", "foot_r", "neck", "pelvis"})
    EXPECT_EQ(at(r, kept), at(reported, kept)) << kept;
  // What labelled nothing confirms nothing: every extremity is missing.
  FrameResult none = reported;
  FrameResult aborted;
  aborted.abort(AbortReason::EmptyHull, "empty");
  pick.keepConfirmed(none, aborted, 0.15, "not clear");
  EXPECT_TRUE(none.partial);
  EXPECT_EQ(none.missing.size(), 5u);
  // The same labelling confirms all.
  FrameResult same = reported;
  pick.keepConfirmed(same, reported, 0.15, "not clear");
  EXPECT_TRUE(same.matched);
  EXPECT_EQ(same.parts.size(), reported.parts.size());
}
