// The matching stage: coordinate constraints, threshold, between
// constraints with chirality and palm side, symmetric groups, parts.
#include "tree_builder.h"

#include "topopose/common/error.h"
#include "topopose/io/model_io.h"
#include "topopose/matching/tree_matching_registration.h"

#include <gtest/gtest.h>

#include <sstream>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using topopose::AbortReason;
using topopose::Chirality;
using topopose::FrameResult;
using topopose::ModelTree;
using topopose::SkeletonTree;
using topopose::matching::TreeMatchingRegistration;
using topopose::test::TreeBuilder;
using V = Eigen::Vector3d;

namespace {

ModelTree builtin(const std::string& name) {
  return topopose::io::readModel(name, {std::string(TOPOPOSE_DATA_DIR) + "/models"});
}

std::map<std::string, int> labels(const FrameResult& r) {
  std::map<std::string, int> out;
  for (const auto& p : r.parts) out[p.name] = p.vertex;
  return out;
}

FrameResult match(const ModelTree& model, const SkeletonTree& tree,
                  const topopose::matching::MatchingParameters& params = {}) {
  TreeMatchingRegistration reg;
  reg.setModel(model);
  reg.setInputTree(tree);
  reg.setParameters(params);
  FrameResult r;
  reg.align(r);
  return r;
}

// A standing person, z up (metres), with the parts' vertex ids recorded.
struct Person {
  TreeBuilder b;
  int head, neck, pelvis, hand_l, hand_r, foot_l, foot_r;
  Person() {
    neck = b.vertex({0, 0, 1.45});
    head = b.leaf({0, 0, 1.72});
    hand_l = b.leaf({0.75, 0, 1.2});
    pelvis = b.vertex({0, 0, 0.95});
    hand_r = b.leaf({-0.75, 0, 1.2});
    foot_l = b.leaf({0.15, 0, 0.03});
    foot_r = b.leaf({-0.15, 0, 0.03});
    b.edge(neck, head);
    b.edge(neck, hand_l, 0.95);
    b.edge(neck, hand_r, 0.95);
    b.edge(neck, pelvis);
    b.edge(pelvis, foot_l, 0.9);
    b.edge(pelvis, foot_r, 0.9);
  }
};

}  // namespace

TEST(TreeMatchingRegistration, LabelsAPersonUpToLeftRight) {
  Person p;
  const FrameResult r = match(builtin("human"), p.b.tree);
  ASSERT_TRUE(r.matched) << r.message;
  auto l = labels(r);
  EXPECT_EQ(l["head"], p.head);
  EXPECT_EQ(l["neck"], p.neck);
  EXPECT_EQ(l["pelvis"], p.pelvis);
  EXPECT_EQ(std::set<int>({l["hand_l"], l["hand_r"]}), std::set<int>({p.hand_l, p.hand_r}));
  EXPECT_EQ(std::set<int>({l["foot_l"], l["foot_r"]}), std::set<int>({p.foot_l, p.foot_r}));
  // The documented left/right rule: increasing data vertex id in the group's order.
  EXPECT_LT(l["hand_l"], l["hand_r"]);
  EXPECT_LT(l["foot_l"], l["foot_r"]);
  EXPECT_EQ(r.parts.size(), 7u);
  EXPECT_LT(*r.distance, 0.2);
}

TEST(TreeMatchingRegistration, TipIsThePartPosition) {
  Person p;
  p.b.tree.vertices[static_cast<std::size_t>(p.head)].tip = V(0, 0, 1.80);
  const FrameResult r = match(builtin("human"), p.b.tree);
  ASSERT_TRUE(r.matched);
  for (const auto& part : r.parts)
    if (part.name == "head") {
      EXPECT_TRUE(part.position.isApprox(V(0, 0, 1.80)));
      EXPECT_TRUE(part.skeleton_position.isApprox(V(0, 0, 1.72)));
    }
}

TEST(TreeMatchingRegistration, CoordinateConstraintPutsTheHeadOnTheTrueHead) {
  // A tree that reads the same upside down: a short spur hangs below the
  // pelvis (a prop held between the legs), closer in length to the model's
  // head than the short true head is. By shape alone the head goes on the
  // spur (deleting the true head is cheaper than deleting the spur); "head
  // above neck" puts it back on the true head.
  TreeBuilder b;
  const int neck = b.vertex({0, 0, 1.45}), pelvis = b.vertex({0, 0, 0.95});
  const int head = b.leaf({0, 0, 1.65}), spur = b.leaf({0, 0.02, 0.67});
  b.edge(neck, head, 0.20);
  b.edge(pelvis, spur, 0.28);
  b.edge(neck, b.leaf({0.7, 0, 1.3}), 0.9);
  b.edge(neck, b.leaf({-0.7, 0, 1.3}), 0.9);
  b.edge(neck, pelvis, 0.5);
  b.edge(pelvis, b.leaf({0.15, 0, 0.03}), 0.9);
  b.edge(pelvis, b.leaf({-0.15, 0, 0.03}), 0.9);
  topopose::matching::MatchingParameters params;
  params.coordinate_constraints = false;
  FrameResult off = match(builtin("human"), b.tree, params);
  ASSERT_TRUE(off.matched);
  EXPECT_EQ(labels(off)["head"], spur);
  params.coordinate_constraints = true;
  FrameResult on = match(builtin("human"), b.tree, params);
  ASSERT_TRUE(on.matched);
  EXPECT_EQ(labels(on)["head"], head);
  EXPECT_EQ(labels(on)["neck"], neck);
  EXPECT_GE(*on.distance, *off.distance);
  // The same tree with the world upside down: the constraint now wants the spur.
  params.up = V(0, 0, -1);
  EXPECT_EQ(labels(match(builtin("human"), b.tree, params))["head"], spur);
}

TEST(TreeMatchingRegistration, CoordinateConstraintsHoldWhereThePartsAreReported) {
  // A split neck: the head and one arm leave a junction v, the other arm
  // and the torso a junction r 0.1 above it (one model vertex over a
  // contracted data edge). Measured from v the head is high enough above
  // the neck and the pelvis not far enough below it; from r, the reverse.
  // The alignment measures each constraint from the vertex where its path
  // leaves, so it would keep the neck on v or r and the torso on P, though
  // wherever the neck is reported one constraint of the up chain fails.
  TreeBuilder b;
  const int v = b.vertex({0, 0, 1.40}), r = b.vertex({0, 0, 1.50});
  const int pelvis = b.vertex({0, 0, 1.30});
  b.edge(v, b.leaf({0, 0, 1.55}), 0.3);
  b.edge(v, b.leaf({0.7, 0, 1.3}), 0.95);
  b.edge(v, r, 0.1);
  b.edge(r, b.leaf({-0.7, 0, 1.3}), 0.95);
  b.edge(r, pelvis, 0.5);
  b.edge(pelvis, b.leaf({0.15, 0, 0.03}), 0.9);
  b.edge(pelvis, b.leaf({-0.15, 0, 0.03}), 0.9);
  const ModelTree human = builtin("human");
  const FrameResult res = match(human, b.tree);
  // The needs: margin x the edge's share of the model's length x the data
  // tree's length (4.6); head - neck 0.079, neck - pelvis 0.124.
  double model_total = 0.0, data_total = 0.0;
  for (const auto& e : human.edges) model_total += e.length;
  for (const auto& e : b.tree.edges) data_total += e.weight;
  std::map<std::string, V> at;
  for (const auto& p : res.parts) at[p.name] = p.skeleton_position;
  int checked = 0;
  for (const auto& cc : human.coordinate_constraints) {
    const std::string &part = human.parts[static_cast<std::size_t>(cc.part)],
                      &of = human.parts[static_cast<std::size_t>(cc.of)];
    if (!at.count(part) || !at.count(of)) continue;
    double length = 0.0;
    for (const auto& e : human.edges)
      if ((e.a == cc.part && e.b == cc.of) || (e.a == cc.of && e.b == cc.part)) length = e.length;
    EXPECT_GT((at[part] - at[of]).z(), cc.margin * length / model_total * data_total)
        << part << " above " << of << "; " << res.message;
    ++checked;
  }
  // Whatever the labelling, the neck is reported and measured.
  ASSERT_TRUE(at.count("neck")) << res.message;
  EXPECT_GE(checked, 1);
}

TEST(TreeMatchingRegistration, UnsatisfiableCoordinateConstraint) {
  // A finite tree can always be aligned by deleting everything, so a
  // constraint nothing satisfies shows as distance (then the threshold);
  // with an infinite limb that cannot be deleted it is reported as such.
  ModelTree m;
  m.name = "stick";
  m.parts = {"low", "high"};
  m.edges = {{0, 1, 1, false}};
  m.coordinate_constraints.push_back({1, 0, topopose::CoordinateConstraint::Direction::Up, V::UnitZ()});
  TreeBuilder flat;  // a horizontal stick: neither end is above the other
  flat.edge(flat.leaf({0, 0, 1}), flat.leaf({1, 0, 1}));
  EXPECT_NEAR(*match(m, flat.tree).distance, 2.0, 1e-12);
  topopose::matching::MatchingParameters off;
  off.coordinate_constraints = false;
  EXPECT_NEAR(*match(m, flat.tree, off).distance, 0.0, 1e-12);
  m.edges[0].infinite = true;
  m.complete = false;
  flat.tree.edges[0].infinite = true;
  const FrameResult r = match(m, flat.tree);
  EXPECT_FALSE(r.matched);
  EXPECT_EQ(r.reason, AbortReason::ConstraintsUnsatisfiable) << r.message;
  EXPECT_TRUE(match(m, flat.tree, off).matched);
}

TEST(TreeMatchingRegistration, ThresholdCycleAndSize) {
  Person p;
  topopose::matching::MatchingParameters params;
  // A very different tree: a single long limb with a tiny fork.
  TreeBuilder b;
  const int j = b.vertex({0, 0, 0});
  b.edge(j, b.leaf({0, 0, 5}));
  b.edge(j, b.leaf({0.1, 0, 0}));
  b.edge(j, b.leaf({-0.1, 0, 0}));
  params.threshold = 0.4;
  FrameResult r = match(builtin("human"), b.tree, params);
  EXPECT_FALSE(r.matched);
  EXPECT_EQ(r.reason, AbortReason::DistanceAboveThreshold);
  ASSERT_TRUE(r.distance.has_value());
  EXPECT_GT(*r.distance, 0.4);
  EXPECT_TRUE(r.parts.empty());

  SkeletonTree cyc = p.b.tree;
  cyc.edges.push_back({p.hand_l, p.foot_l, 0.5, false});
  EXPECT_EQ(match(builtin("human"), cyc).reason, AbortReason::SkeletonHasCycle);

  TreeBuilder chain;  // a path of 46 vertices: beyond the documented 40
  int prev = chain.vertex({0, 0, 0});
  for (int i = 0; i < 45; ++i) {
    const int v = chain.vertex({0, 0, i + 1.0});
    chain.edge(prev, v);
    prev = v;
  }
  r = match(builtin("human"), chain.tree);
  EXPECT_EQ(r.reason, AbortReason::TreeTooLarge) << r.message;
  EXPECT_NE(r.message.find("46"), std::string::npos) << r.message;
}

// T_c: a whole labelling far from the model is aborted, the distance kept;
// at or above T_d, or above the distance, the rule is off; a partial frame
// keeps T_d alone.
TEST(TreeMatchingRegistration, AWholeLabellingFarFromTheModelIsAborted) {
  // A person whose arms are six times too long (no stub rule, so that
  // only the distance judges it).
  TreeBuilder b;
  const int neck = b.vertex({0, 0, 1.45});
  const int pelvis = b.vertex({0, 0, 0.95});
  b.edge(neck, b.leaf({0, 0, 1.72}));
  b.edge(neck, b.leaf({5.9, 0, 1.2}), 6.0);
  b.edge(neck, b.leaf({-5.9, 0, 1.2}), 6.0);
  b.edge(neck, pelvis);
  b.edge(pelvis, b.leaf({0.15, 0, 0.03}), 0.9);
  b.edge(pelvis, b.leaf({-0.15, 0, 0.03}), 0.9);
  topopose::matching::MatchingParameters params;
  params.min_limb_ratio = 0;
  EXPECT_DOUBLE_EQ(params.complete_threshold, 0.7);
  params.complete_threshold = params.threshold;  // off
  const FrameResult whole = match(builtin("human"), b.tree, params);
  ASSERT_TRUE(whole.matched) << whole.message;
  ASSERT_TRUE(whole.distance.has_value());
  const double d = *whole.distance;
  ASSERT_GT(d, 0.7);
  ASSERT_LT(d, params.threshold);

  params.complete_threshold = 0.7;
  const FrameResult far = match(builtin("human"), b.tree, params);
  EXPECT_FALSE(far.matched);
  EXPECT_FALSE(far.partial);
  EXPECT_EQ(far.reason, AbortReason::DistanceAboveThreshold);
  EXPECT_TRUE(far.parts.empty());
  ASSERT_TRUE(far.distance.has_value());
  EXPECT_DOUBLE_EQ(*far.distance, d);
  EXPECT_NE(far.message.find("complete threshold 0.7"), std::string::npos) << far.message;

  params.complete_threshold = d + 0.01;
  EXPECT_TRUE(match(builtin("human"), b.tree, params).matched);
  params.complete_threshold = 0.7;
  params.threshold = 0.7;  // T_c at T_d: off, and T_d alone aborts
  const FrameResult td = match(builtin("human"), b.tree, params);
  EXPECT_EQ(td.reason, AbortReason::DistanceAboveThreshold);
  EXPECT_EQ(td.message.find("complete threshold"), std::string::npos) << td.message;

  // A partial frame (no arms) is judged by T_d alone.
  TreeBuilder armless;
  const int n2 = armless.vertex({0, 0, 1.45});
  const int p2 = armless.vertex({0, 0, 0.95});
  armless.edge(n2, armless.leaf({0, 0, 1.72}));
  armless.edge(n2, p2);
  armless.edge(p2, armless.leaf({0.15, 0, 0.03}), 0.9);
  armless.edge(p2, armless.leaf({-0.15, 0, 0.03}), 0.9);
  topopose::matching::MatchingParameters strict;
  strict.complete_threshold = 0.01;
  const FrameResult part = match(builtin("human"), armless.tree, strict);
  EXPECT_TRUE(part.partial) << part.message;
  ASSERT_TRUE(part.distance.has_value());
  EXPECT_GT(*part.distance, 0.01);
}

namespace {

// A model of a palm with four identical fingers and an arm, chain f1..f4.
ModelTree fourFingers() {
  ModelTree m;
  m.name = "four";
  m.parts = {"palm", "arm", "f1", "f2", "f3", "f4"};
  m.edges = {{0, 1, 1.0, false}, {0, 2, 1.0, false}, {0, 3, 1.0, false},
             {0, 4, 1.0, false}, {0, 5, 1.0, false}};
  m.between_constraints = {{2, 3, 4, 5}};
  return m;
}

// Palm at the origin, arm down, four unit fingers fanned in the xz plane at
// the given angles (degrees from +x), added in the order given.
SkeletonTree fan(const std::vector<double>& degrees, std::vector<int>& finger_ids) {
  TreeBuilder b;
  const int palm = b.vertex({0, 0, 0});
  b.edge(palm, b.leaf({0, 0, -1}));
  finger_ids.clear();
  for (double a : degrees) {
    const double r = a * M_PI / 180;
    const int f = b.leaf({std::cos(r), 0, std::sin(r)});
    b.edge(palm, f);
    finger_ids.push_back(f);
  }
  return b.tree;
}

}  // namespace

TEST(TreeMatchingRegistration, ChainOrdersFourIdenticalFingers) {
  int changed = 0;
  std::vector<double> angles = {50, 75, 100, 125};
  std::sort(angles.begin(), angles.end());
  do {
    std::vector<int> ids;
    const SkeletonTree t = fan(angles, ids);
    TreeMatchingRegistration reg;
    reg.setModel(fourFingers());
    reg.setInputTree(t);
    FrameResult r;
    ASSERT_TRUE(reg.align(r)) << r.message;
    changed += reg.getBetweenReport().changed;
    // The labels f1..f4 must go along the fan, one way or the other.
    auto l = labels(r);
    std::vector<double> order;
    for (const char* f : {"f1", "f2", "f3", "f4"}) {
      const auto& p = t.vertices[static_cast<std::size_t>(l[f])].position;
      order.push_back(std::atan2(p.z(), p.x()));
    }
    const bool up = std::is_sorted(order.begin(), order.end());
    const bool down = std::is_sorted(order.rbegin(), order.rend());
    EXPECT_TRUE(up || down) << order[0] << " " << order[1] << " " << order[2] << " " << order[3];
  } while (std::next_permutation(angles.begin(), angles.end()));
  EXPECT_GT(changed, 0) << "the optimum alone was always in order: the chain was not exercised";
}

// Fingers of four lengths whose lengths put the cheapest labelling out of
// the fan's order: the chain's order costs more, within between_tolerance
// it is taken, beyond it the frame aborts saying what that order costs.
TEST(TreeMatchingRegistration, AChainOrderTooCostlyIsReportedWithItsCost) {
  ModelTree m = fourFingers();
  for (int f = 1; f <= 4; ++f) m.edges[static_cast<std::size_t>(f)].length = 0.5 + 0.5 * f;
  TreeBuilder b;
  const int palm = b.vertex({0, 0, 0});
  b.edge(palm, b.leaf({0, 0, -1}));
  const std::vector<std::pair<double, double>> fingers = {{50, 1.0}, {75, 2.0}, {100, 1.5}, {125, 2.5}};
  for (const auto& [a, len] : fingers) {
    const double r = a * M_PI / 180;
    b.edge(palm, b.leaf({len * std::cos(r), 0, len * std::sin(r)}), len);
  }
  TreeMatchingRegistration loose;
  loose.setModel(m);
  loose.setInputTree(b.tree);
  FrameResult ok;
  ASSERT_TRUE(loose.align(ok)) << ok.message;
  EXPECT_TRUE(loose.getBetweenReport().changed) << ok.message;
  topopose::matching::MatchingParameters strict;
  strict.between_tolerance = 0.0;
  const FrameResult r = match(m, b.tree, strict);
  EXPECT_EQ(r.reason, AbortReason::ConstraintsUnsatisfiable) << r.message;
  std::ostringstream cost;
  cost.precision(4);
  cost << *ok.distance;
  EXPECT_NE(r.message.find("kept, the best of them at distance " + cost.str() + ")"),
            std::string::npos)
      << r.message;
}

TEST(TreeMatchingRegistration, BrokenChainIsReported) {
  // Four fingers leaving the palm towards the corners of a regular
  // tetrahedron: any three base points make an equilateral triangle, so no
  // order has its inner points between their neighbours.
  TreeBuilder b;
  const int palm = b.vertex({0, 0, 0});
  b.edge(palm, b.leaf({0, 0, -3}), 1.0);
  for (const V& d : {V(1, 1, 1), V(1, -1, -1), V(-1, 1, -1), V(-1, -1, 1)})
    b.edge(palm, b.leaf(d.normalized()), 1.0);
  FrameResult r = match(fourFingers(), b.tree);
  EXPECT_FALSE(r.matched);
  EXPECT_EQ(r.reason, AbortReason::ConstraintsUnsatisfiable);
  EXPECT_NE(r.message.find("chain"), std::string::npos) << r.message;
  topopose::matching::MatchingParameters keep;
  keep.keep_best_when_unsatisfiable = true;
  r = match(fourFingers(), b.tree, keep);
  EXPECT_TRUE(r.matched);
  EXPECT_NE(r.message.find("kept the optimal alignment"), std::string::npos) << r.message;
}

TEST(TreeMatchingRegistration, PartInsideAMergedPathIsInterpolated) {
  // A model with a degree-2 part (an elbow) on the way to the hand.
  ModelTree m;
  m.name = "arm";
  m.parts = {"shoulder", "elbow", "hand", "a", "b"};
  m.edges = {{0, 1, 1, false}, {1, 2, 1, false}, {0, 3, 2, false}, {0, 4, 2, false}};
  TreeBuilder t;
  const int s = t.vertex({0, 0, 0});
  const int h = t.leaf({2, 0, 0});
  t.edge(s, h);
  t.edge(s, t.leaf({0, 2, 0}));
  t.edge(s, t.leaf({0, -2, 0}));
  const FrameResult r = match(m, t.tree);
  ASSERT_TRUE(r.matched);
  bool found = false;
  for (const auto& p : r.parts)
    if (p.name == "elbow") {
      found = true;
      EXPECT_NEAR(p.position.x(), 1.0, 1e-9);
      EXPECT_NEAR(p.position.y(), 0.0, 1e-9);
    }
  EXPECT_TRUE(found);
}

TEST(TreeMatchingRegistration, LabelsAStandingQuadruped) {
  // A dog facing +x, z up: the head-and-neck and the tail are told apart by
  // where they hang (shoulders vs hips) and by length; feet are below.
  TreeBuilder b;
  const int shoulders = b.vertex({0.5, 0, 0.6}), hips = b.vertex({-0.5, 0, 0.6});
  const int head = b.leaf({1.0, 0, 0.9}), tail = b.leaf({-1.0, 0, 0.8});
  const int fl = b.leaf({0.5, 0.15, 0}), fr = b.leaf({0.5, -0.15, 0});
  const int hl = b.leaf({-0.5, 0.15, 0}), hr = b.leaf({-0.5, -0.15, 0});
  b.edge(shoulders, hips);
  b.edge(shoulders, head, 0.62);
  b.edge(hips, tail, 0.55);
  for (int f : {fl, fr}) b.edge(shoulders, f, 0.62);
  for (int f : {hl, hr}) b.edge(hips, f, 0.62);
  const FrameResult r = match(builtin("quadruped"), b.tree);
  ASSERT_TRUE(r.matched) << r.message;
  auto l = labels(r);
  EXPECT_EQ(l["head"], head);
  EXPECT_EQ(l["tail"], tail);
  EXPECT_EQ(l["shoulders"], shoulders);
  EXPECT_EQ(l["hips"], hips);
  EXPECT_EQ(std::set<int>({l["foot_fl"], l["foot_fr"]}), std::set<int>({fl, fr}));
  EXPECT_EQ(std::set<int>({l["foot_hl"], l["foot_hr"]}), std::set<int>({hl, hr}));
}

// Arms lying along the body: the tree has head and feet but no arm branch.
// The paper's alignment puts the hands somewhere (a junction, or deletes
// them); the rule reports the frame partial with both hands missing.
TEST(TreeMatchingRegistration, MissingArmsMakeAPartialFrame) {
  TreeBuilder b;
  const int neck = b.vertex({0, 0, 1.45});
  const int head = b.leaf({0, 0, 1.72});
  const int pelvis = b.vertex({0, 0, 0.95});
  const int foot_l = b.leaf({0.15, 0, 0.03});
  const int foot_r = b.leaf({-0.15, 0, 0.03});
  b.edge(neck, head);
  b.edge(neck, pelvis);
  b.edge(pelvis, foot_l, 0.9);
  b.edge(pelvis, foot_r, 0.9);
  (void)head;
  const FrameResult r = match(builtin("human"), b.tree);
  EXPECT_FALSE(r.matched);
  ASSERT_TRUE(r.partial) << r.message;
  EXPECT_EQ(r.reason, topopose::AbortReason::None);
  // Three endings for five extremities: two are missing, named in the
  // message. (Which two is decided by the alignment cost, which by length
  // alone prefers to drop short limbs: a known weakness, see ALGORITHMS.md.)
  EXPECT_EQ(r.missing.size(), 2u);
  for (const std::string& m : r.missing) EXPECT_NE(r.message.find(m), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("3 endings"), std::string::npos) << r.message;
  EXPECT_EQ(r.parts.size(), 5u);
  // Every labelled extremity sits on an ending, and no two on the same one.
  std::set<int> used;
  for (const auto& part : r.parts) {
    if (part.name == "neck" || part.name == "pelvis") continue;
    EXPECT_EQ(b.tree.vertices[static_cast<std::size_t>(part.vertex)].kind, topopose::VertexKind::Ending)
        << part.name;
    EXPECT_TRUE(used.insert(part.vertex).second) << part.name;
  }
  EXPECT_EQ(used, std::set<int>({head, foot_l, foot_r}));
  EXPECT_EQ(labels(r)["pelvis"], pelvis);
  // Without partial results, it aborts.
  topopose::matching::MatchingParameters strict;
  strict.allow_partial = false;
  const FrameResult s = match(builtin("human"), b.tree, strict);
  EXPECT_FALSE(s.partial);
  EXPECT_FALSE(s.matched);
}

// A short stub where an arm lies against the body is no hand.
TEST(TreeMatchingRegistration, AStubIsNotAHand) {
  Person p;
  p.b.tree.edges[1].weight = 0.08;  // neck - hand_l: 8 cm instead of 95
  const FrameResult r = match(builtin("human"), p.b.tree);
  ASSERT_TRUE(r.partial) << r.message;
  ASSERT_EQ(r.missing.size(), 1u);
  EXPECT_TRUE(r.missing[0] == "hand_l" || r.missing[0] == "hand_r");
  EXPECT_NE(r.message.find("stub"), std::string::npos) << r.message;
  EXPECT_EQ(r.parts.size(), 6u);
}

// A limb is measured from its junction to its tip: the model's lengths reach
// the surface, the skeleton's branch stops about a radius short of it.
TEST(TreeMatchingRegistration, AStubIsMeasuredToItsTip) {
  // Finite total 3.42 + 0.5 = 3.92 m; the model's arm is 0.569 / 2.668 of
  // its length. The branch alone: 0.5 / 3.92 / 0.2133 = 0.598 of that share,
  // a stub at the default 0.65; with a 0.1 m tip, 0.6 / 3.92 / 0.2133 = 0.718.
  Person p;
  p.b.tree.edges[1].weight = 0.5;
  const FrameResult stub = match(builtin("human"), p.b.tree);
  ASSERT_TRUE(stub.partial) << stub.message;
  ASSERT_EQ(stub.missing.size(), 1u);
  EXPECT_NE(stub.message.find("stub"), std::string::npos) << stub.message;
  auto& v = p.b.tree.vertices[static_cast<std::size_t>(p.hand_l)];
  v.tip = v.position + Eigen::Vector3d(0.1, 0, 0);
  const FrameResult arm = match(builtin("human"), p.b.tree);
  EXPECT_TRUE(arm.matched) << arm.message;
  // The threshold is the parameter: 0.75 makes it a stub again, 0 turns the rule off.
  topopose::matching::MatchingParameters strict;
  strict.min_limb_ratio = 0.75;
  EXPECT_TRUE(match(builtin("human"), p.b.tree, strict).partial);
  p.b.tree.edges[1].weight = 0.01;
  topopose::matching::MatchingParameters off;
  off.min_limb_ratio = 0;
  EXPECT_TRUE(match(builtin("human"), p.b.tree, off).matched);
}

// A hand on a cut end whose hull goes on past it (its tip was capped) rests
// on the body: with resting ends dropped it is missing, not guessed. The
// parameters drop or keep; by default the model decides (the human keeps,
// a model with "resting_ends": "drop" drops).
TEST(TreeMatchingRegistration, AHandRestingOnTheBodyIsMissing) {
  Person p;
  auto& v = p.b.tree.vertices[static_cast<std::size_t>(p.hand_l)];
  v.cut = true;
  v.tip_capped = true;
  topopose::matching::MatchingParameters drop;
  drop.resting_ends = topopose::matching::RestingEnds::Drop;
  const FrameResult r = match(builtin("human"), p.b.tree, drop);
  ASSERT_TRUE(r.partial) << r.message;
  ASSERT_EQ(r.missing.size(), 1u);
  EXPECT_TRUE(r.missing[0] == "hand_l" || r.missing[0] == "hand_r");
  EXPECT_NE(r.message.find("rests on the body"), std::string::npos) << r.message;
  EXPECT_EQ(r.parts.size(), 6u);
  for (const auto& part : r.parts) EXPECT_NE(part.vertex, p.hand_l) << part.name;
  // The rule off (the human model's default, or Keep), or a cut end whose
  // tip was not capped: matched.
  EXPECT_FALSE(builtin("human").drop_resting_ends);
  EXPECT_TRUE(match(builtin("human"), p.b.tree).matched);
  topopose::ModelTree dropping = builtin("human");
  dropping.drop_resting_ends = true;
  const FrameResult by_model = match(dropping, p.b.tree);
  EXPECT_TRUE(by_model.partial) << by_model.message;
  EXPECT_EQ(by_model.missing, r.missing);
  topopose::matching::MatchingParameters keep;
  keep.resting_ends = topopose::matching::RestingEnds::Keep;
  EXPECT_TRUE(match(dropping, p.b.tree, keep).matched);
  EXPECT_TRUE(topopose::matching::dropsRestingEnds({}, dropping));
  EXPECT_FALSE(topopose::matching::dropsRestingEnds(keep, dropping));
  EXPECT_TRUE(topopose::matching::dropsRestingEnds(drop, builtin("human")));
  v.tip_capped = false;
  EXPECT_TRUE(match(builtin("human"), p.b.tree, drop).matched);
}

// Arms raised: an X-shaped tree (hands above the head, feet below). Upside
// down, the feet would be hands and the hands feet; the up chain forbids it.
TEST(TreeMatchingRegistration, UpChainKeepsAnXTheRightWayUp) {
  TreeBuilder b;
  const int neck = b.vertex({0, 0, 1.45});
  const int head = b.leaf({0, 0, 1.62});
  const int hand_l = b.leaf({0.45, 0, 2.05});
  const int hand_r = b.leaf({-0.45, 0, 2.05});
  const int pelvis = b.vertex({0, 0, 0.95});
  const int foot_l = b.leaf({0.35, 0, 0.05});
  const int foot_r = b.leaf({-0.35, 0, 0.05});
  b.edge(neck, head);
  b.edge(neck, hand_l, 0.8);
  b.edge(neck, hand_r, 0.8);
  b.edge(neck, pelvis);
  b.edge(pelvis, foot_l, 0.95);
  b.edge(pelvis, foot_r, 0.95);
  const FrameResult r = match(builtin("human"), b.tree);
  ASSERT_TRUE(r.matched) << r.message;
  auto l = labels(r);
  EXPECT_EQ(l["head"], head);
  EXPECT_EQ(l["neck"], neck);
  EXPECT_EQ(l["pelvis"], pelvis);
  EXPECT_EQ(std::set<int>({l["hand_l"], l["hand_r"]}), std::set<int>({hand_l, hand_r}));
  // Seen upside down (up = -z) the same tree has no valid labelling.
  topopose::matching::MatchingParameters down;
  down.up = -V::UnitZ();
  const FrameResult d = match(builtin("human"), b.tree, down);
  EXPECT_FALSE(d.matched);
}

// Confidence: a clear person is confident; a labelling it must guess is not.
TEST(TreeMatchingRegistration, ConfidenceOnFrameAndParts) {
  Person p;
  const FrameResult r = match(builtin("human"), p.b.tree);
  ASSERT_TRUE(r.matched);
  ASSERT_TRUE(r.confidence.has_value());
  EXPECT_GT(*r.confidence, 0.3);
  EXPECT_LE(*r.confidence, 1.0);
  // The frame's confidence is the smallest of its extremities'.
  double smallest = 1.0;
  for (const auto& part : r.parts) {
    ASSERT_TRUE(part.confidence.has_value()) << part.name;
    if (part.name != "neck" && part.name != "pelvis") smallest = std::min(smallest, *part.confidence);
  }
  EXPECT_DOUBLE_EQ(*r.confidence, smallest);
  // A clear person has no alternative labelling: only its own.
  ASSERT_EQ(r.labellings.size(), 1u);
  EXPECT_DOUBLE_EQ(r.labellings[0].distance, *r.distance);
  // A hand raised beside the head, its branch as long as the head's: head
  // and hand trade places at no cost, and a minimum confidence rejects it.
  Person q;
  q.b.tree.vertices[static_cast<std::size_t>(q.hand_l)].position = V(0.27, 0, 1.45 + 0.27);
  q.b.tree.edges[1].weight = 0.27;
  q.b.tree.edges[0].weight = 0.27;
  const FrameResult tie = match(builtin("human"), q.b.tree);
  ASSERT_TRUE(tie.confidence.has_value()) << tie.message;
  EXPECT_LT(*tie.confidence, 0.05);
  // The labellings weighed (here, with alternatives): the frame's own first, then the alternatives,
  // best first, each distinct; every part's confidence is 1 - d / d_alt of
  // one of them.
  ASSERT_GE(tie.labellings.size(), 2u);
  EXPECT_LE(tie.labellings.size(), topopose::matching::kMaxLabellings);
  EXPECT_DOUBLE_EQ(tie.labellings[0].distance, *tie.distance);
  // (its own as aligned: it may hold a part the frame then drops)
  ASSERT_GE(tie.labellings[0].parts.size(), tie.parts.size());
  for (const auto& part : tie.parts)
    EXPECT_TRUE(std::any_of(tie.labellings[0].parts.begin(), tie.labellings[0].parts.end(),
                            [&](const topopose::LabelledPart& l) {
                              return l.name == part.name && l.vertex == part.vertex;
                            }))
        << part.name;
  auto extremities = [](const topopose::Labelling& l) {
    std::map<std::string, int> v;
    for (const auto& p : l.parts) v[p.name] = p.vertex;
    return std::vector<int>{v["head"], std::min(v["hand_l"], v["hand_r"]),
                            std::max(v["hand_l"], v["hand_r"]), std::min(v["foot_l"], v["foot_r"]),
                            std::max(v["foot_l"], v["foot_r"]), v["neck"], v["pelvis"]};
  };
  for (std::size_t i = 1; i < tie.labellings.size(); ++i) {
    EXPECT_GE(tie.labellings[i].distance, tie.labellings[i - 1].distance - 1e-12);
    for (std::size_t k = 0; k < i; ++k)
      EXPECT_NE(extremities(tie.labellings[i]), extremities(tie.labellings[k])) << i << " " << k;
  }
  for (const auto& part : tie.parts) {
    if (!(*part.confidence < 1.0)) continue;
    const double d_alt = *tie.distance / (1.0 - *part.confidence);
    EXPECT_TRUE(std::any_of(tie.labellings.begin() + 1, tie.labellings.end(),
                            [&](const topopose::Labelling& l) { return std::abs(l.distance - d_alt) < 1e-9; }))
        << part.name << " " << d_alt;
  }
  topopose::matching::MatchingParameters picky;
  picky.min_confidence = 0.2;
  const FrameResult a = match(builtin("human"), q.b.tree, picky);
  EXPECT_FALSE(a.matched);
  EXPECT_EQ(a.reason, topopose::AbortReason::Ambiguous);
  EXPECT_TRUE(a.parts.empty());
  // Per part instead: the head and the raised hand are not reported, the
  // feet are; the frame is partial.
  topopose::matching::MatchingParameters per_part;
  per_part.min_part_confidence = 0.2;
  const FrameResult pp = match(builtin("human"), q.b.tree, per_part);
  ASSERT_TRUE(pp.partial) << pp.message;
  EXPECT_NE(std::find(pp.missing.begin(), pp.missing.end(), "head"), pp.missing.end()) << pp.message;
  EXPECT_NE(pp.message.find("ambiguous"), std::string::npos) << pp.message;
  const auto lp = labels(pp);
  EXPECT_EQ(lp.count("head"), 0u);
  EXPECT_EQ(std::set<int>({lp.at("foot_l"), lp.at("foot_r")}), std::set<int>({q.foot_l, q.foot_r}));
  ASSERT_TRUE(pp.confidence.has_value());
  EXPECT_GE(*pp.confidence, 0.2);
}

// An extremity on a cut end (where a limb touched the body) must be more
// confident than one on a free ending: the raised hand that trades places
// with the head at no cost is missing when its ending is a cut end, and
// labelled when it is free; a confident cut end is labelled.
TEST(TreeMatchingRegistration, AnAmbiguousExtremityOnACutEndIsMissing) {
  Person q;
  q.b.tree.vertices[static_cast<std::size_t>(q.hand_l)].position = V(0.27, 0, 1.45 + 0.27);
  q.b.tree.edges[1].weight = 0.27;
  q.b.tree.edges[0].weight = 0.27;
  // (its short branches are no stubs here: the rule under test alone)
  topopose::matching::MatchingParameters base;
  ASSERT_DOUBLE_EQ(base.min_cut_end_confidence, 0.1);
  base.min_limb_ratio = 0;
  const FrameResult free_end = match(builtin("human"), q.b.tree, base);
  ASSERT_TRUE(free_end.matched) << free_end.message;
  ASSERT_LT(*free_end.confidence, 0.1);
  std::string on_raised;  // the part the frame puts on the raised hand's vertex
  for (const auto& part : free_end.parts)
    if (part.vertex == q.hand_l) on_raised = part.name;
  ASSERT_FALSE(on_raised.empty());
  q.b.tree.vertices[static_cast<std::size_t>(q.hand_l)].cut = true;
  const FrameResult cut = match(builtin("human"), q.b.tree, base);
  ASSERT_TRUE(cut.partial) << cut.message;
  EXPECT_EQ(cut.missing, std::vector<std::string>{on_raised}) << cut.message;
  EXPECT_NE(cut.message.find(on_raised + " on a cut end (a loop of the skeleton was cut there"), std::string::npos)
      << cut.message;
  EXPECT_NE(cut.message.find("confidence below 0.1"), std::string::npos) << cut.message;
  for (const auto& part : cut.parts) EXPECT_NE(part.vertex, q.hand_l) << part.name;
  // The other parts keep their labels and confidences (the head's, on a
  // free ending, is as low and is kept).
  EXPECT_EQ(cut.parts.size(), free_end.parts.size() - 1);
  // The rule off: matched again.
  topopose::matching::MatchingParameters off = base;
  off.min_cut_end_confidence = 0;
  EXPECT_TRUE(match(builtin("human"), q.b.tree, off).matched);
  // A confident hand on a cut end is labelled.
  Person p;
  p.b.tree.vertices[static_cast<std::size_t>(p.hand_l)].cut = true;
  const FrameResult clear = match(builtin("human"), p.b.tree, base);
  ASSERT_TRUE(clear.matched) << clear.message;
  EXPECT_GE(*clear.confidence, 0.1);
}

// Thickness tells a quadruped's head (thick) from its tail (thin) when they
// are the same length: whichever of the two limbs is thick is the head.
// Without the thickness term the labelling cannot depend on the radii, so it
// is the same for both, and wrong for one of them.
TEST(TreeMatchingRegistration, ThicknessTellsHeadFromTail) {
  TreeBuilder b;
  const int sh = b.vertex({0.5, 0, 0.9});
  const int hips = b.vertex({-0.5, 0, 0.9});
  const int front = b.leaf({1.1, 0, 1.1});
  const int back = b.leaf({-1.1, 0, 1.1});
  const int f[4] = {b.leaf({0.5, 0.2, 0}), b.leaf({0.5, -0.2, 0}), b.leaf({-0.5, 0.2, 0}),
                    b.leaf({-0.5, -0.2, 0})};
  b.edge(sh, hips, 1.0);
  b.edge(sh, front, 0.6);
  b.edge(hips, back, 0.6);
  for (int i = 0; i < 4; ++i) b.edge(i < 2 ? sh : hips, f[i], 0.9);
  auto withThickLimb = [&](int thick) {
    SkeletonTree t = b.tree;
    for (auto& e : t.edges) {
      const int end = std::max(e.a, e.b);  // the leaf of a limb edge, hips for the trunk
      e.radius = end == hips ? 0.15 : end == thick ? 0.09 : (end == front || end == back) ? 0.02 : 0.035;
    }
    return t;
  };
  topopose::matching::MatchingParameters with, without;
  with.thickness_weight = 0.5;
  without.thickness_weight = 0.0;
  for (int thick : {front, back}) {
    const FrameResult r = match(builtin("quadruped"), withThickLimb(thick), with);
    ASSERT_TRUE(r.matched) << r.message;
    EXPECT_EQ(labels(r)["head"], thick);
    EXPECT_EQ(labels(r)["tail"], thick == front ? back : front);
  }
  EXPECT_EQ(labels(match(builtin("quadruped"), withThickLimb(front), without))["head"],
            labels(match(builtin("quadruped"), withThickLimb(back), without))["head"]);
}

// Two alignments of one frame (the skeleton with and without its bumps):
// an extremity is kept only where both put it, within the tolerance.
TEST(TreeMatchingRegistration, ExtremitiesTwoTreesDisagreeOnAreMissing) {
  Person p;
  const ModelTree model = builtin("human");
  const FrameResult base = match(model, p.b.tree);
  ASSERT_TRUE(base.matched) << base.message;
  ASSERT_EQ(base.parts.size(), 7u);
  TreeMatchingRegistration reg;
  reg.setModel(model);
  reg.setInputTree(p.b.tree);
  FrameResult r;
  reg.align(r);
  auto at = [](FrameResult& f, const std::string& name) -> topopose::LabelledPart& {
    return *std::find_if(f.parts.begin(), f.parts.end(),
                         [&](const topopose::LabelledPart& q) { return q.name == name; });
  };
  // The same labels, one a little off (within the tolerance): nothing changes.
  FrameResult same = r;
  at(same, "head").position += V(0.004, 0, 0);
  FrameResult kept = r;
  reg.keepAgreedExtremities(kept, same, 0.005, "why");
  EXPECT_TRUE(kept.matched);
  EXPECT_EQ(kept.parts.size(), 7u);
  // Left and right swapped is the same labelling (they cost the same).
  FrameResult swapped = r;
  std::swap(at(swapped, "hand_l").name, at(swapped, "hand_r").name);
  FrameResult same_sides = r;
  reg.keepAgreedExtremities(same_sides, swapped, 0.005, "why");
  EXPECT_TRUE(same_sides.matched);
  EXPECT_EQ(same_sides.parts.size(), 7u);
  // The other puts one hand elsewhere and has no right foot; an internal
  // part moved is not compared (junctions merge when a bump goes).
  FrameResult other = r;
  at(other, "hand_l").position += V(0, 0, -0.3);
  at(other, "neck").position += V(0, 0, -0.2);
  other.parts.erase(std::find_if(other.parts.begin(), other.parts.end(),
                                 [](const topopose::LabelledPart& q) { return q.name == "foot_r"; }));
  other.missing.push_back("foot_r");
  other.matched = false;
  other.partial = true;
  FrameResult out = r;
  reg.keepAgreedExtremities(out, other, 0.005, "labelled elsewhere with the bumps kept");
  EXPECT_FALSE(out.matched);
  EXPECT_TRUE(out.partial);
  EXPECT_EQ(out.parts.size(), 5u);
  std::set<std::string> missing(out.missing.begin(), out.missing.end());
  EXPECT_EQ(missing, (std::set<std::string>{"hand_l", "foot_r"}));
  EXPECT_NE(out.message.find("hand_l, foot_r: labelled elsewhere with the bumps kept"), std::string::npos)
      << out.message;
  EXPECT_EQ(labels(out).count("neck"), 1u);
  // An other that aborted says nothing about the labels.
  FrameResult aborted = r;
  aborted.abort(AbortReason::TreeTooLarge, "too large");
  FrameResult untouched = r;
  reg.keepAgreedExtremities(untouched, aborted, 0.005, "why");
  EXPECT_TRUE(untouched.matched);
  EXPECT_EQ(untouched.parts.size(), 7u);
}

// Every parameter a setter takes is what its getter returns (the single
// setters write into the parameters getParameters() returns).
TEST(TreeMatchingRegistrationParameters, GettersReturnWhatTheSettersTook) {
  TreeMatchingRegistration reg;
  SkeletonTree t;
  t.vertices.resize(3);
  reg.setInputTree(t);
  reg.setThreshold(1.5);
  reg.setUpDirection(Eigen::Vector3d(0, 1, 0));
  reg.setChirality(Chirality::Left);
  reg.setUseCoordinateConstraints(false);
  reg.setUseBetweenConstraints(false);
  reg.setKeepBestWhenUnsatisfiable(true);
  EXPECT_EQ(reg.getInputTree().vertices.size(), 3u);
  EXPECT_EQ(reg.getThreshold(), 1.5);
  EXPECT_EQ(reg.getUpDirection(), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(reg.getChirality(), Chirality::Left);
  EXPECT_FALSE(reg.getUseCoordinateConstraints());
  EXPECT_FALSE(reg.getUseBetweenConstraints());
  EXPECT_TRUE(reg.getKeepBestWhenUnsatisfiable());
  EXPECT_EQ(reg.getParameters().threshold, 1.5);
  EXPECT_EQ(reg.getParameters().chirality, Chirality::Left);
  EXPECT_FALSE(reg.getParameters().between_constraints);
}
