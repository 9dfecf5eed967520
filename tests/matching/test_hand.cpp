// Synthetic right and left hands with partly flexed fingers: does the hand
// model put thumb..little on the right fingers (and not on the mirror)?
// The data tree is built from the synthetic hand's geometry (no hull, no
// thinning): a border anchor on the forearm, a junction where the thumb
// leaves the palm near the wrist, one or two junctions where the fingers
// leave it, and an ending near each fingertip; weights are the limb lengths
// with 10% noise, positions get 2 mm of noise.
#include "topopose/io/model_io.h"
#include "topopose/matching/tree_matching_registration.h"
#include "topopose/synth/subject.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <random>
#include <set>

using topopose::Chirality;
using topopose::FrameResult;
using topopose::SkeletonTree;
using topopose::TreeEdge;
using topopose::TreeVertex;
using topopose::VertexKind;
using topopose::matching::MatchingParameters;
using topopose::matching::TreeMatchingRegistration;
using V = Eigen::Vector3d;

namespace {

const char* kFingers[5] = {"thumb", "index", "middle", "ring", "little"};

struct HandCase {
  SkeletonTree tree;
  std::map<std::string, V> tips;
};

HandCase handTree(const std::string& side, unsigned seed, double flexion_max, bool thumb_junction) {
  topopose::synth::PoseOptions pose;
  pose.side = side;
  pose.flexion_min = 0.1;
  pose.flexion_max = flexion_max;
  const auto s = topopose::synth::makeSubject(topopose::synth::SubjectKind::Hand, pose, seed);
  std::mt19937 rng(seed * 7919u + (side == "left"));
  std::normal_distribution<double> noise(0.0, 1.0);
  auto jitter = [&](const V& p) { return V(p + 0.002 * V(noise(rng), noise(rng), noise(rng))); };
  HandCase hc;
  SkeletonTree& t = hc.tree;
  auto vertex = [&](const V& p, VertexKind k) {
    TreeVertex v;
    v.id = static_cast<int>(t.vertices.size());
    v.position = jitter(p);
    v.kind = k;
    t.vertices.push_back(v);
    return v.id;
  };
  auto edge = [&](int a, int b, double w, bool inf = false) {
    t.edges.push_back({a, b, w * std::max(0.5, 1.0 + 0.1 * noise(rng)), inf});
  };
  std::map<std::string, const topopose::synth::Primitive*> prim;
  for (const auto& p : s.primitives) prim[p.part] = &p;
  V wrist = prim.at("forearm")->b;
  const V palm = s.truth.at("palm");
  const V cmc = prim.at("thumb_1")->a;
  const int anchor = vertex(s.truth.at("forearm"), VertexKind::Ending);
  t.vertices.back().anchor = true;
  const V j1p = 0.5 * (wrist + cmc) + 0.3 * (palm - wrist);
  const int j1 = vertex(j1p, VertexKind::Junction);
  edge(anchor, j1, (j1p - s.truth.at("forearm")).norm(), true);
  // The fingers leave at one junction, or at two (index+middle, ring+little).
  const bool split = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
  std::vector<int> palm_junctions;
  std::vector<V> palm_pos;
  if (split) {
    const V a = 0.5 * (palm + 0.5 * (prim.at("index_1")->a + prim.at("middle_1")->a));
    const V b = 0.5 * (palm + 0.5 * (prim.at("ring_1")->a + prim.at("little_1")->a));
    palm_junctions = {vertex(a, VertexKind::Junction), vertex(b, VertexKind::Junction)};
    palm_pos = {a, b};
    edge(j1, palm_junctions[0], (a - j1p).norm());
    edge(palm_junctions[0], palm_junctions[1], (b - a).norm());
  } else {
    palm_junctions = {vertex(palm, VertexKind::Junction)};
    palm_pos = {palm};
    edge(j1, palm_junctions[0], (palm - j1p).norm());
  }
  for (int f = 0; f < 5; ++f) {
    const std::string name = kFingers[f];
    // Without its own junction the thumb leaves where the index does.
    const bool own = f == 0 && thumb_junction;
    int from = own ? j1 : palm_junctions[split && f >= 3 ? 1 : 0];
    const V from_pos = own ? j1p : palm_pos[split && f >= 3 ? 1 : 0];
    double len = (prim.at(name + "_1")->a - from_pos).norm();
    for (int k = 1; k <= 3; ++k)
      len += (prim.at(name + "_" + std::to_string(k))->b - prim.at(name + "_" + std::to_string(k))->a).norm();
    const int e = vertex(prim.at(name + "_3")->b, VertexKind::Ending);
    t.vertices.back().tip = s.truth.at(name);
    edge(from, e, len);
    hc.tips[name] = s.truth.at(name);
  }
  // Shuffle vertex ids so that the order of the data says nothing.
  std::vector<int> perm(t.vertices.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<TreeVertex> vs(t.vertices.size());
  for (std::size_t i = 0; i < perm.size(); ++i) {
    vs[static_cast<std::size_t>(perm[i])] = t.vertices[i];
    vs[static_cast<std::size_t>(perm[i])].id = perm[i];
  }
  t.vertices = vs;
  for (TreeEdge& e : t.edges) {
    e.a = perm[static_cast<std::size_t>(e.a)];
    e.b = perm[static_cast<std::size_t>(e.b)];
  }
  return hc;
}

// True when every finger label is on its own fingertip (within 1 cm).
bool allFingersRight(const FrameResult& r, const HandCase& hc) {
  if (!r.matched) return false;
  int ok = 0;
  for (const auto& p : r.parts)
    for (const char* f : kFingers)
      if (p.name == f && (p.position - hc.tips.at(f)).norm() < 0.01) ++ok;
  return ok == 5;
}

int countRight(const std::string& side, int poses, const MatchingParameters& params,
               bool model_chirality = true, double flexion_max = 0.6, bool thumb_junction = true) {
  int right = 0;
  for (int k = 0; k < poses; ++k) {
    const HandCase hc = handTree(side, 1000u + static_cast<unsigned>(k), flexion_max, thumb_junction);
    TreeMatchingRegistration reg;
    auto model = topopose::io::readModel("hand", {std::string(TOPOPOSE_DATA_DIR) + "/models"});
    if (!model_chirality) model.chirality = Chirality::None;
    reg.setModel(model);
    reg.setInputTree(hc.tree);
    reg.setParameters(params);
    FrameResult r;
    reg.align(r);
    right += allFingersRight(r, hc);
    if (std::getenv("TOPOPOSE_DEBUG_HANDS") && !allFingersRight(r, hc)) {
      std::cout << side << " pose " << k << ": " << (r.matched ? "matched" : "aborted") << " d="
                << (r.distance ? *r.distance : -1) << " " << r.message << "\n";
      for (const auto& p : r.parts) {
        std::string truth = "-";
        for (const char* f : kFingers)
          if ((p.position - hc.tips.at(f)).norm() < 0.01) truth = f;
        std::cout << "   " << p.name << " -> v" << p.vertex << " (" << truth << ")\n";
      }
      const auto& b = reg.getBetweenReport();
      std::cout << "   between: tried " << b.orders_tried << " kept " << b.orders_kept << " palm-rejected "
                << b.palm_side_rejected << " changed " << b.changed << "\n";
    }
  }
  return right;
}

}  // namespace

TEST(SyntheticHands, RightAndLeftHandsGetThumbToLittleInOrder) {
#if TOPOPOSE_SANITIZED
  const int poses = 12;
#else
  const int poses = 40;
#endif
  MatchingParameters right;
  right.chirality = Chirality::Right;
  MatchingParameters left;
  left.chirality = Chirality::Left;
  const int r = countRight("right", poses, right);
  const int l = countRight("left", poses, left);
  // What each ingredient buys, for the record (the figures in the report).
  MatchingParameters no_between = right;
  no_between.between_constraints = false;
  MatchingParameters at_ends = right;
  at_ends.base_fraction = 1.0;  // the chain evaluated a whole first edge out: the skeleton ends
  MatchingParameters none;
  const int r_nb = countRight("right", poses, no_between);
  const int r_ends = countRight("right", poses, at_ends);
  const int r_nc = countRight("right", poses, none, /*model_chirality=*/false);
  const int l_nc = countRight("left", poses, none, false);
  const int l_wrong = countRight("left", poses, right);
  const int r_fist = countRight("right", poses, right, true, 0.9);
  const int l_fist = countRight("left", poses, left, true, 0.9);
  // A skeleton where the thumb leaves at the fingers' junction (the paper's
  // one-junction palm): structure no longer tells thumb from little.
  const int r_one = countRight("right", poses, right, true, 0.6, false);
  const int l_one = countRight("left", poses, left, true, 0.6, false);
  const int r_one_nc = countRight("right", poses, none, false, 0.6, false);
  const int l_one_nc = countRight("left", poses, none, false, 0.6, false);
  std::cout << "[ hands    ] all five fingers on their own tips, out of " << poses
            << " poses (flexion 0.1-0.6 of a fist):\n"
            << "             right hand, declared right:       " << r << "\n"
            << "             left hand, declared left:         " << l << "\n"
            << "             right, no between step (DP only): " << r_nb << "\n"
            << "             right, chain at the skeleton ends:" << r_ends << "\n"
            << "             right, no chirality anywhere:     " << r_nc << "\n"
            << "             left, no chirality anywhere:      " << l_nc << "\n"
            << "             left hand declared right:         " << l_wrong << "\n"
            << "             flexion up to 0.9, right / left:  " << r_fist << " / " << l_fist << "\n"
            << "             thumb at the fingers' junction, declared, right / left: " << r_one
            << " / " << l_one << "\n"
            << "             thumb at the fingers' junction, no chirality, right / left: "
            << r_one_nc << " / " << l_one_nc << "\n";
  EXPECT_GE(r, poses * 8 / 10);
  EXPECT_GE(l, poses * 8 / 10);
}

TEST(SyntheticHands, DeclaringTheWrongHandGivesTheMirror) {
  // The same left hand declared right: the palm side now rejects the true
  // order, so the labels are not all right (most poses).
  MatchingParameters wrong;
  wrong.chirality = Chirality::Right;
  const int poses = 12;
  EXPECT_LE(countRight("left", poses, wrong), poses / 2);
}

namespace {

// The hull radii a skeleton would carry: 8 mm along every finger, 11 mm
// along the thumb (the synthetic hand's phalanges), 2 cm elsewhere.
void giveRadii(HandCase& hc) {
  for (TreeEdge& e : hc.tree.edges) {
    e.radius = 0.02;
    for (int x : {e.a, e.b}) {
      const TreeVertex& v = hc.tree.vertices[static_cast<std::size_t>(x)];
      if (v.kind != VertexKind::Ending || !v.tip) continue;
      e.radius = (*v.tip - hc.tips.at("thumb")).norm() < 1e-9 ? 0.011 : 0.008;
    }
  }
}

FrameResult alignHand(const HandCase& hc, topopose::ModelTree::BetweenRule rule,
                      const MatchingParameters& params = {}) {
  auto model = topopose::io::readModel("hand", {std::string(TOPOPOSE_DATA_DIR) + "/models"});
  model.between_rule = rule;
  TreeMatchingRegistration reg;
  reg.setModel(model);
  reg.setInputTree(hc.tree);
  reg.setParameters(params);
  FrameResult r;
  reg.align(r);
  return r;
}

}  // namespace

// The built-in hand uses the fan rule: the thumb is the branch whose base is
// nearest the wrist and the thickest, and the fingers follow from its side;
// neighbours too close across the palm are reported missing. With the thumb
// leaving where the fingers do (structure says nothing), it is seldom
// wrong; the ball rule, which never stays silent, labels more of these
// ideal trees (each finger one straight edge) but is wrong more often on
// skeletons of real hulls (docs/ALGORITHMS.md section 5).
TEST(SyntheticHands, TheFanRuleFindsTheThumbWhereTheFingersLeave) {
  const auto model = topopose::io::readModel("hand", {std::string(TOPOPOSE_DATA_DIR) + "/models"});
  EXPECT_EQ(model.between_rule, topopose::ModelTree::BetweenRule::Fan);
  const int poses = 40;
  int fan = 0, fan_wrong = 0, ball = 0, ball_wrong = 0;
  for (int k = 0; k < poses; ++k) {
    HandCase hc = handTree("right", 2000u + static_cast<unsigned>(k), 0.6, /*thumb_junction=*/false);
    giveRadii(hc);
    const FrameResult rf = alignHand(hc, topopose::ModelTree::BetweenRule::Fan);
    const FrameResult rb = alignHand(hc, topopose::ModelTree::BetweenRule::Ball);
    fan += allFingersRight(rf, hc);
    fan_wrong += rf.matched && !allFingersRight(rf, hc);
    ball += allFingersRight(rb, hc);
    ball_wrong += rb.matched && !allFingersRight(rb, hc);
  }
  std::cout << "[ hands    ] thumb at the fingers' junction, with radii, of " << poses
            << ": fan " << fan << " right, " << fan_wrong << " wrong; ball " << ball << " right, "
            << ball_wrong << " wrong\n";
  EXPECT_GE(fan, poses * 8 / 10);
  EXPECT_LE(fan_wrong, 2);
}

// Two fingers whose branches lie at one place across the palm cannot be
// ordered: both are missing, the frame partial. The other fingers' names
// come from an order with a gap in it: by default (fan_whole) they are
// missing too, and only the thumb, found by its own rule, is labelled;
// without fan_whole they keep their names.
TEST(SyntheticHands, FingersAtOnePlaceAcrossThePalmAreMissing) {
  HandCase hc = handTree("right", 2003u, 0.3, true);
  giveRadii(hc);
  const FrameResult intact = alignHand(hc, topopose::ModelTree::BetweenRule::Fan);
  ASSERT_TRUE(allFingersRight(intact, hc)) << intact.message;
  // The ring finger's ending moved next to the middle's (a finger curled
  // behind its neighbour).
  for (TreeVertex& v : hc.tree.vertices)
    if (v.tip && (*v.tip - hc.tips.at("ring")).norm() < 1e-9) {
      const V shift = hc.tips.at("middle") - hc.tips.at("ring");
      v.position += shift - 0.01 * shift.normalized();
      *v.tip += shift - 0.01 * shift.normalized();
    }
  auto labelled = [](const FrameResult& r) {
    std::map<std::string, V> at;
    for (const auto& p : r.parts) at[p.name] = p.position;
    return at;
  };
  MatchingParameters any_fan;
  any_fan.fan_whole = false;
  const FrameResult r = alignHand(hc, topopose::ModelTree::BetweenRule::Fan, any_fan);
  EXPECT_TRUE(r.partial) << r.message;
  EXPECT_NE(r.message.find("their order is not clear"), std::string::npos) << r.message;
  std::set<std::string> missing(r.missing.begin(), r.missing.end());
  EXPECT_EQ(missing, (std::set<std::string>{"middle", "ring"})) << r.message;
  const auto at = labelled(r);
  for (const char* f : {"thumb", "index", "little"}) {
    ASSERT_TRUE(at.count(f)) << f << ": " << r.message;
    EXPECT_LT((at.at(f) - hc.tips.at(f)).norm(), 0.01) << f;
  }
  const FrameResult whole = alignHand(hc, topopose::ModelTree::BetweenRule::Fan);
  EXPECT_TRUE(whole.partial) << whole.message;
  EXPECT_NE(whole.message.find("their order is not clear"), std::string::npos) << whole.message;
  EXPECT_NE(whole.message.find("index, little: not named, since the fan's names come from its "
                               "order across the palm from thumb and the fan lacks middle, ring"),
            std::string::npos)
      << whole.message;
  EXPECT_EQ(std::set<std::string>(whole.missing.begin(), whole.missing.end()),
            (std::set<std::string>{"index", "middle", "ring", "little"}));
  const auto at_whole = labelled(whole);
  ASSERT_TRUE(at_whole.count("thumb")) << whole.message;
  EXPECT_LT((at_whole.at("thumb") - hc.tips.at("thumb")).norm(), 0.01);
  // The frame's confidence is that of the extremities it still labels.
  if (whole.confidence)
    for (const auto& p : whole.parts)
      if (p.confidence && (p.name == "thumb" || p.name == "forearm")) {
        EXPECT_LE(*whole.confidence, *p.confidence + 1e-12) << p.name;
      }
}

// A hand whose fan has every finger keeps all their names; one finger
// fewer (its ending cut off the tree) and only the thumb is named.
TEST(SyntheticHands, AFanWithAGapNamesOnlyTheThumb) {
  int whole_right = 0, gap_thumb_right = 0, gap_fingers_named = 0;
  const int poses = 20;
  for (int k = 0; k < poses; ++k) {
    HandCase hc = handTree("right", 4000u + static_cast<unsigned>(k), 0.5, true);
    giveRadii(hc);
    const FrameResult r = alignHand(hc, topopose::ModelTree::BetweenRule::Fan);
    whole_right += allFingersRight(r, hc);
    // The middle finger's ending and its edge leave the tree.
    int gone = -1;
    for (const TreeVertex& v : hc.tree.vertices)
      if (v.tip && (*v.tip - hc.tips.at("middle")).norm() < 1e-9) gone = v.id;
    ASSERT_GE(gone, 0);
    HandCase cut = hc;
    cut.tree.edges.erase(std::remove_if(cut.tree.edges.begin(), cut.tree.edges.end(),
                                        [&](const TreeEdge& e) { return e.a == gone || e.b == gone; }),
                         cut.tree.edges.end());
    cut.tree.vertices.erase(cut.tree.vertices.begin() + gone);
    for (TreeVertex& v : cut.tree.vertices)
      if (v.id > gone) --v.id;
    for (TreeEdge& e : cut.tree.edges) {
      if (e.a > gone) --e.a;
      if (e.b > gone) --e.b;
    }
    const FrameResult g = alignHand(cut, topopose::ModelTree::BetweenRule::Fan);
    if (!g.partial) continue;
    for (const auto& p : g.parts) {
      if (p.name == "thumb") gap_thumb_right += (p.position - hc.tips.at("thumb")).norm() < 0.01;
      for (const char* f : {"index", "middle", "ring", "little"}) gap_fingers_named += p.name == f;
    }
  }
  std::cout << "[ hands    ] " << poses << " hands: " << whole_right
            << " whole fans right; with the middle finger cut off, the thumb right in "
            << gap_thumb_right << ", fingers named " << gap_fingers_named << "\n";
  EXPECT_GE(whole_right, poses * 8 / 10);
  EXPECT_GE(gap_thumb_right, poses * 8 / 10);
  EXPECT_EQ(gap_fingers_named, 0);
}

// The labellings a frame lists (FrameResult::labellings, which the
// sequence pass may report instead of its own) keep the order the between
// rules gave. Where the optimum's fingers were out of order and the
// settlement moved them, an alternative found by moving one part elsewhere
// could bring the optimum's order back, at less cost than the frame's own:
// the sequence pass then reported it, undoing the rule.
TEST(SyntheticHands, ListedLabellingsKeepTheOrderOfTheBetweenRules) {
  auto model = topopose::io::readModel("hand", {std::string(TOPOPOSE_DATA_DIR) + "/models"});
  int changed = 0, listed = 0;
  for (const char* side : {"right", "left"})
    for (int k = 0; k < 40; ++k) {
      HandCase hc = handTree(side, 3000u + static_cast<unsigned>(k), 0.9, k % 2 == 0);
      giveRadii(hc);
      TreeMatchingRegistration reg;
      reg.setModel(model);
      reg.setInputTree(hc.tree);
      reg.setChirality(std::string(side) == "left" ? Chirality::Left : Chirality::Right);
      FrameResult r;
      reg.align(r);
      if (r.labellings.empty() || !reg.getBetweenReport().changed) continue;
      ++changed;
      listed += static_cast<int>(r.labellings.size()) - 1;
      // The frame's own labelling is the cheapest it lists: the others
      // hold the rules' order too, and on these trees they lie on the
      // same finger branches, of which the settlement chose the cheapest
      // order (on a real skeleton an alternative may use other branches,
      // and then be cheaper).
      for (std::size_t l = 1; l < r.labellings.size(); ++l)
        EXPECT_GE(r.labellings[l].distance, r.labellings.front().distance - 1e-9)
            << side << " pose " << k << ": labelling " << l;
    }
  std::cout << "[ hands    ] " << changed << " frames whose finger order the rules changed, "
            << listed << " alternatives listed\n";
  EXPECT_GE(changed, 5);
  EXPECT_GE(listed, 5);
}

// Nor do they give one finger's branch another finger's name. To put a
// finger elsewhere, an alternative may take a spare ending (a knob of the
// hull) and settle the rest anew, naming the ring finger "little", say; the
// sequence pass, weighing motion, then reported that (the tool's own
// synthetic hands: frame 1 of `synth --model hand --poses 10`, default grid).
// The fan rule reads the order from the hand's geometry, so a listed
// labelling keeps every finger on its own branch or on a branch the frame's
// own labelling leaves unnamed.
TEST(SyntheticHands, ListedLabellingsNameNoFingerByAnother) {
  auto model = topopose::io::readModel("hand", {std::string(TOPOPOSE_DATA_DIR) + "/models"});
  int listed = 0, reordering = 0;
  for (int k = 0; k < 40; ++k) {
    HandCase hc = handTree("right", 5000u + static_cast<unsigned>(k), 0.6, k % 2 == 0);
    giveRadii(hc);
    // A knob: a short end branch off the busiest junction (the palm's),
    // across the palm from it.
    SkeletonTree& t = hc.tree;
    std::vector<int> degree(t.vertices.size(), 0);
    for (const TreeEdge& e : t.edges) ++degree[e.a], ++degree[e.b];
    const int palm = static_cast<int>(std::max_element(degree.begin(), degree.end()) - degree.begin());
    TreeVertex knob;
    knob.id = static_cast<int>(t.vertices.size());
    knob.kind = VertexKind::Ending;
    const double side = (k % 3 == 0 ? 1.0 : -1.0) * 0.02 * (1.0 + 0.1 * (k % 4));
    knob.position = t.vertices[static_cast<std::size_t>(palm)].position + V(0.0, side, 0.01);
    knob.tip = knob.position;
    t.vertices.push_back(knob);
    TreeEdge e{palm, knob.id, 0.02, false};
    e.radius = 0.008;
    t.edges.push_back(e);
    TreeMatchingRegistration reg;
    reg.setModel(model);
    reg.setInputTree(t);
    reg.setChirality(Chirality::Right);
    FrameResult r;
    reg.align(r);
    if (r.labellings.empty()) continue;
    // Which finger the frame's own labelling puts on each vertex.
    std::map<int, std::string> finger_at;
    for (const auto& p : r.labellings.front().parts)
      if (std::find(kFingers, kFingers + 5, p.name) != kFingers + 5) finger_at[p.vertex] = p.name;
    for (std::size_t l = 1; l < r.labellings.size(); ++l) {
      ++listed;
      bool moved = false;
      for (const auto& p : r.labellings[l].parts) {
        const auto it = finger_at.find(p.vertex);
        if (it != finger_at.end() && it->second != p.name &&
            std::find(kFingers, kFingers + 5, p.name) != kFingers + 5)
          moved = true;
      }
      reordering += moved;
      EXPECT_FALSE(moved) << "pose " << k << ": labelling " << l
                          << " names a finger's branch by another finger";
    }
  }
  std::cout << "[ hands    ] " << listed << " alternatives listed, " << reordering
            << " naming a finger by another\n";
  EXPECT_GE(listed, 10);
}
