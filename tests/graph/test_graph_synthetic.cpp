// End to end on synthetic subjects: voxelised solid or visual hull ->
// ACK3a skeleton -> data tree. The human gives 5 ends and a tree
// homeomorphic to the human model; a hand resting on the hip (a tunnel in
// the visual hull) gives, after tunnel closing or cycle breaking, the hand on
// the arm's end; limb tips are on the subject's true limb ends.
#include "topopose/common/distance_transform.h"
#include "topopose/graph/skeleton_graph.h"
#include "topopose/hull/postprocess.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/synth/render.h"
#include "topopose/synth/subject.h"
#include "topopose/synth/virtual_rig.h"
#include "topopose/thinning/thinning.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

using topopose::SkeletonTree;
using topopose::VertexKind;
using topopose::VoxelGrid;
using namespace topopose::graph;
namespace synth = topopose::synth;
namespace hull = topopose::hull;
namespace thinning = topopose::thinning;

const std::vector<std::string> kHumanEnds = {"head", "hand_l", "hand_r", "foot_l", "foot_r"};

// The exact solid: voxels whose centre is inside the subject, on the grid
// of N voxels along the longest side of the default volume.
VoxelGrid solidHull(const synth::Subject& s, int n) {
  const auto box = synth::defaultVolume(s.kind);
  VoxelGrid g = VoxelGrid::fromBox(box.min(), box.max(), n);
  const auto b = s.bounds();
  const Eigen::Vector3i lo = g.toVoxel(b.min()).cwiseMax(Eigen::Vector3i::Zero());
  const Eigen::Vector3i hi = g.toVoxel(b.max()).cwiseMin(g.dims() - Eigen::Vector3i::Ones());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        if (s.contains(g.toWorld(Eigen::Vector3i(x, y, z)))) g.set(x, y, z, 1);
  return g;
}

// The visual hull of 9 ring cameras (exact silhouettes).
VoxelGrid visualHull(const synth::Subject& s, int n) {
  const auto box = synth::defaultVolume(s.kind);
  const topopose::Rig rig = synth::makeRingRig(9, 640, 480, box.min(), box.max(), false);
  std::vector<cv::Mat> sil;
  for (const auto& cam : rig.cameras) sil.push_back(synth::renderSilhouette(s, cam));
  hull::VisualHullSource src;
  src.setRig(rig);
  src.setGridSize(n);
  src.setSilhouettes(sil);
  VoxelGrid g;
  src.compute(g);
  return g;
}

struct Stages {
  VoxelGrid hull;
  VoxelGrid skeleton;
};

Stages skeletonOf(VoxelGrid grid, int closing) {
  hull::PostprocessOptions po;
  po.closing = closing;
  const auto report = hull::postprocessHull(grid, po);
  EXPECT_FALSE(report.empty);
  thinning::ThinningOptions to;
  to.selection = thinning::SelectionRule::MaxDistance;
  Stages st;
  st.hull = grid;
  st.skeleton = thinning::skeletonize(grid, to);
  return st;
}

// Each ending vertex labelled by the nearest true extremity (by its tip);
// fails unless that is a bijection onto `names`.
std::map<std::string, int> labelEnds(const SkeletonTree& t, const synth::Subject& s,
                                     const std::vector<std::string>& names) {
  std::map<std::string, int> label;
  for (const auto& v : t.vertices) {
    if (v.kind != VertexKind::Ending) continue;
    const Eigen::Vector3d p = v.tip ? *v.tip : v.position;
    std::string best;
    double bd = std::numeric_limits<double>::infinity();
    for (const auto& n : names) {
      const double d = (s.truth.at(n) - p).norm();
      if (d < bd) {
        bd = d;
        best = n;
      }
    }
    EXPECT_EQ(label.count(best), 0u) << "two ends nearest to " << best;
    label[best] = v.id;
  }
  EXPECT_EQ(label.size(), names.size());
  return label;
}

// The leaves on each side of every edge: the first edge that separates
// exactly `side` from the other leaves (a split of the model tree), or -1.
int splitEdge(const SkeletonTree& t, const std::set<int>& side, const std::set<int>& leaves) {
  const auto inc = t.incidentEdges();
  for (std::size_t e = 0; e < t.edges.size(); ++e) {
    // Leaves reachable from edge e's end a without crossing e.
    std::set<int> reach;
    std::vector<int> stack{t.edges[e].a};
    std::vector<bool> seen(t.vertices.size(), false);
    seen[std::size_t(t.edges[e].a)] = true;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      if (leaves.count(v)) reach.insert(v);
      for (int f : inc[std::size_t(v)]) {
        if (f == int(e)) continue;
        const int w = t.edges[std::size_t(f)].a == v ? t.edges[std::size_t(f)].b : t.edges[std::size_t(f)].a;
        if (!seen[std::size_t(w)]) {
          seen[std::size_t(w)] = true;
          stack.push_back(w);
        }
      }
    }
    std::set<int> other;
    std::set_difference(leaves.begin(), leaves.end(), reach.begin(), reach.end(),
                        std::inserter(other, other.begin()));
    if (reach == side || other == side) return int(e);
  }
  return -1;
}

bool hasSplit(const SkeletonTree& t, const std::set<int>& side, const std::set<int>& leaves) {
  return splitEdge(t, side, leaves) >= 0;
}

// 5 ends, one per extremity, and an edge separating {head, hands} from
// {feet}: the human model's only split, so the data tree is homeomorphic to
// the model up to contracting internal edges (the data may split the neck).
void expectHumanTree(const SkeletonTree& t, const synth::Subject& s) {
  ASSERT_TRUE(t.isTree());
  int ends = 0;
  for (const auto& v : t.vertices) ends += v.kind == VertexKind::Ending ? 1 : 0;
  ASSERT_EQ(ends, 5);
  const auto label = labelEnds(t, s, kHumanEnds);
  if (label.size() != 5) return;
  std::set<int> leaves, feet;
  for (const auto& [n, id] : label) leaves.insert(id);
  feet = {label.at("foot_l"), label.at("foot_r")};
  EXPECT_TRUE(hasSplit(t, feet, leaves));
  for (const auto& v : t.vertices) {
    if (v.kind != VertexKind::Ending) {
      EXPECT_GE(t.incidentEdges()[std::size_t(v.id)].size(), 3u);
    }
  }
}

#ifdef TOPOPOSE_SANITIZED
const std::vector<int> kGrids = {64};
#else
const std::vector<int> kGrids = {64, 100};
#endif

TEST(GraphSynthetic, HumanSolidGivesFiveEndsAndTheHumanTree) {
  for (int n : kGrids)
    for (const std::string preset : {"rest", "random"}) {
      SCOPED_TRACE("grid " + std::to_string(n) + ", " + preset);
      synth::PoseOptions pose;
      pose.preset = preset;
      const synth::Subject s = synth::makeSubject(synth::SubjectKind::Human, pose, 3);
      const Stages st = skeletonOf(solidHull(s, n), 0);
      TreeOptions o;
      o.hull = &st.hull;
      const SkeletonTree t = buildTree(st.skeleton, o);
      EXPECT_EQ(t.cycles_broken, 0);
      expectHumanTree(t, s);
    }
}

// Edge radii on the human: the head's edge (with the neck) thicker than
// each arm's, the torso's edge (the one that separates the feet from the
// rest) thicker than every other edge. Measured at grids 64 and 100 on the
// poses below: the head 0.041-0.073 m, the arms 0.038-0.054, the torso
// 0.091-0.110 (the true radii: neck 0.055 and head 0.085-0.105, upper arm
// 0.048 and forearm 0.040, torso 0.11-0.27); the head's margin over an arm is smallest at grid 64, where
// the neck (1.5 voxels) and the upper arm (1.3) are both two voxels thick
// (0.0414 against 0.0410 in the rest pose).
void expectHumanRadii(const SkeletonTree& t, const synth::Subject& s) {
  expectHumanTree(t, s);
  const auto label = labelEnds(t, s, kHumanEnds);
  ASSERT_EQ(label.size(), 5u);
  std::set<int> leaves;
  for (const auto& [n, id] : label) leaves.insert(id);
  const int torso = splitEdge(t, {label.at("foot_l"), label.at("foot_r")}, leaves);
  ASSERT_GE(torso, 0);
  for (const auto& e : t.edges) {
    EXPECT_GT(e.radius, 0.0);
    EXPECT_GT(e.radius_a, 0.0);
    EXPECT_GT(e.radius_b, 0.0);
  }
  const auto inc = t.incidentEdges();
  auto limb = [&](const std::string& end) {
    return t.edges[std::size_t(inc[std::size_t(label.at(end))].front())].radius;
  };
  for (const std::string hand : {"hand_l", "hand_r"})
    EXPECT_GT(limb("head"), limb(hand)) << "head against " << hand;
  for (std::size_t e = 0; e < t.edges.size(); ++e)
    if (int(e) != torso) {
      EXPECT_GT(t.edges[std::size_t(torso)].radius, t.edges[e].radius) << "torso against edge " << e;
    }
}

// The rest pose and 11 random ones on the exact solid, 5 random ones on the
// visual hull of 9 cameras (closing 1). The poses left out give another
// tree than the human one at some grid (an extra end), which is not what
// this test is about.
TEST(GraphSynthetic, HumanHeadIsThickerThanTheArmsAndTheTorsoThickest) {
  for (int n : kGrids) {
    for (unsigned seed : {0u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u, 11u, 12u}) {
      SCOPED_TRACE("solid, grid " + std::to_string(n) + ", seed " + std::to_string(seed));
      synth::PoseOptions pose;
      pose.preset = seed == 0 ? "rest" : "random";
      const synth::Subject s = synth::makeSubject(synth::SubjectKind::Human, pose, seed);
      const Stages st = skeletonOf(solidHull(s, n), 0);
      TreeOptions o;
      o.hull = &st.hull;
      expectHumanRadii(buildTree(st.skeleton, o), s);
    }
    for (unsigned seed : {1u, 2u, 3u, 5u, 6u}) {
      SCOPED_TRACE("visual hull, grid " + std::to_string(n) + ", seed " + std::to_string(seed));
      synth::PoseOptions pose;
      pose.preset = "random";
      const synth::Subject s = synth::makeSubject(synth::SubjectKind::Human, pose, seed);
      const Stages st = skeletonOf(visualHull(s, n), 1);
      TreeOptions o;
      o.hull = &st.hull;
      expectHumanRadii(buildTree(st.skeleton, o), s);
    }
  }
}

// The tip of every extremity against the subject's true limb end (the top
// of the head, the tip of the hand or foot, the fingertip, snout, tail tip)
// on 24 poses of each subject at grids 64 and 100. Measured: 0.41 / 0.37 /
// 0.36 voxel on average for human / hand / quadruped; 1 of the 768 tips
// beyond one voxel (1.09, the top of a tilted, nearly round head, off across
// its axis); on 24 other poses 7 of 768, 1.27 at worst. Each is nearer than
// its skeleton end, which sits about a limb radius inside.
struct TipStats {
  double sum = 0.0, worst = 0.0;
  int count = 0, beyond_one = 0;
};

TipStats limbTipErrors(synth::SubjectKind kind, const std::vector<std::string>& names,
                       const std::vector<int>& grids, unsigned poses) {
  TipStats st;
  for (int n : grids)
    for (unsigned seed = 1; seed <= poses; ++seed) {
      SCOPED_TRACE(std::string(synth::toString(kind)) + ", grid " + std::to_string(n) +
                   ", seed " + std::to_string(seed));
      synth::PoseOptions pose;
      pose.preset = seed == 1 ? "rest" : "random";
      const synth::Subject s = synth::makeSubject(kind, pose, seed);
      VoxelGrid hull_grid = solidHull(s, n);
      hull::PostprocessOptions po;
      po.closing = 0;
      hull::postprocessHull(hull_grid, po);
      thinning::ThinningOptions to;
      to.selection = thinning::SelectionRule::MaxDistance;
      to.border_anchors = kind == synth::SubjectKind::Hand;  // the forearm leaves the volume
      const VoxelGrid skeleton = thinning::skeletonize(hull_grid, to);
      TreeOptions o;
      o.hull = &hull_grid;
      const SkeletonTree t = buildTree(skeleton, o);
      const double voxel = hull_grid.voxelSize();
      for (const auto& v : t.vertices) {
        if (v.kind != VertexKind::Ending || v.anchor) continue;
        EXPECT_TRUE(v.tip.has_value());
        if (!v.tip) continue;
        std::string name;
        double tip_err = std::numeric_limits<double>::infinity();
        for (const auto& nm : names) {
          const double d = (*v.tip - s.truth.at(nm)).norm() / voxel;
          if (d < tip_err) {
            tip_err = d;
            name = nm;
          }
        }
        const double end_err = (v.position - s.truth.at(name)).norm() / voxel;
        // A finger folded onto another has no branch of its own: its
        // nearest ending is another limb's, with nothing to compare.
        if (end_err > 10.0) continue;
        EXPECT_LT(tip_err, end_err) << name << ": tip " << tip_err << " voxels from the truth";
        st.sum += tip_err;
        st.worst = std::max(st.worst, tip_err);
        st.beyond_one += tip_err > 1.0 ? 1 : 0;
        ++st.count;
      }
    }
  return st;
}

TEST(GraphSynthetic, LimbTipsAreOnTheTrueLimbEnds) {
#ifdef TOPOPOSE_SANITIZED
  const unsigned poses = 4;
#else
  const unsigned poses = 24;
#endif
  const std::vector<std::pair<synth::SubjectKind, std::vector<std::string>>> subjects = {
      {synth::SubjectKind::Human, kHumanEnds},
      {synth::SubjectKind::Hand, {"thumb", "index", "middle", "ring", "little"}},
      {synth::SubjectKind::Quadruped, {"head", "foot_fl", "foot_fr", "foot_hl", "foot_hr", "tail"}}};
  for (const auto& [kind, names] : subjects) {
    SCOPED_TRACE(synth::toString(kind));
    const TipStats st = limbTipErrors(kind, names, kGrids, poses);
    const unsigned expected = static_cast<unsigned>(names.size() * kGrids.size()) * poses;
    ASSERT_GE(st.count, static_cast<int>(0.97 * expected)) << "extremities with a branch";
    EXPECT_LE(st.sum / st.count, 0.45) << "mean tip error, voxels";
    EXPECT_LE(st.beyond_one, static_cast<int>(0.02 * st.count) + 1) << "tips beyond one voxel";
    EXPECT_LE(st.worst, 1.35) << "worst tip error, voxels";
  }
}

// The hand-on-hip captures run at grid 100 (the measurements), also
// in the sanitizer build. The cut by thickness alone (buildTree) is right
// there; at other grids the arm is thin all along and the cut may land at
// the elbow or the shoulder: buildTreeAlternatives gives the other cuts and
// the pipeline lets the model pick (test_app: HandOnHipKeepsTheArmOnThe-
// ShouldersAtEveryGrid, grids 56 to 128).
constexpr int kHandOnHipGrid = 100;

// The hand on the hip through 9 ring cameras: the visual hull has a
// tunnel there. After the default tunnel closing (1 voxel) the arm's loop
// is still there: with --on-cycle abort it is reported.
TEST(GraphSynthetic, HandOnHipIsACycleWithAbort) {
  synth::PoseOptions pose;
  pose.preset = "hand_on_hip";
  const synth::Subject s = synth::makeSubject(synth::SubjectKind::Human, pose, 1);
  for (int closing : {0, 1}) {
    SCOPED_TRACE("closing " + std::to_string(closing));
    const Stages st = skeletonOf(visualHull(s, kHandOnHipGrid), closing);
    TreeOptions o;
    o.hull = &st.hull;
    o.on_cycle = CyclePolicy::Abort;
    const SkeletonTree t = buildTree(st.skeleton, o);
    EXPECT_TRUE(t.has_cycle);
    EXPECT_FALSE(t.isTree());
    EXPECT_EQ(t.cycles_broken, 0);
  }
}

// Default pipeline (closing, then cycle breaking): the human tree, with the
// left hand's end on the arm (its edge goes up to the shoulders' junction,
// not to the hip's) and near the true hand; no end left on the hip.
TEST(GraphSynthetic, HandOnHipGivesTheHandOnTheArmsEnd) {
  synth::PoseOptions pose;
  pose.preset = "hand_on_hip";
  const synth::Subject s = synth::makeSubject(synth::SubjectKind::Human, pose, 1);
  const Stages st = skeletonOf(visualHull(s, kHandOnHipGrid), 1);
  TreeOptions o;
  o.hull = &st.hull;
  const SkeletonTree t = buildTree(st.skeleton, o);
  EXPECT_GE(t.cycles_broken, 1);
  expectHumanTree(t, s);
  const auto label = labelEnds(t, s, kHumanEnds);
  ASSERT_EQ(label.count("hand_l"), 1u);
  const auto& hand = t.vertices[std::size_t(label.at("hand_l"))];
  // The visual hull merges the hand with the hip: its tip is at the wrist's
  // height at worst, within the evaluation's default tolerance (10% of the
  // body's height).
  EXPECT_LE((*hand.tip - s.truth.at("hand_l")).norm(), 0.18);
  // Its end was made by the cut, and its tip is at most two of its radii
  // (the distance to the background at the end) beyond it: the hull past a
  // cut is the body the hand rests on.
  EXPECT_TRUE(hand.cut);
  const auto dt = topopose::squaredDistanceToBackground(st.hull);
  const Eigen::Vector3i end = st.hull.toVoxel(hand.position);
  ASSERT_TRUE(st.hull.contains(end));
  const double radius = st.hull.voxelSize() * std::sqrt(double(dt[st.hull.index(end)]));
  EXPECT_LE((*hand.tip - hand.position).norm(), 2 * radius + 1e-9);
  const auto inc = t.incidentEdges();
  ASSERT_EQ(inc[std::size_t(hand.id)].size(), 1u);
  const auto& e = t.edges[std::size_t(inc[std::size_t(hand.id)][0])];
  const auto& up = t.vertices[std::size_t(e.a == hand.id ? e.b : e.a)];
  EXPECT_GT(up.position.z(), 0.5 * (s.truth.at("neck").z() + s.truth.at("pelvis").z()))
      << "the hand hangs from a junction at height " << up.position.z();
}

// Without tunnel closing the visual hull has more handles (arms against the
// torso): cycle breaking still gives a tree.
TEST(GraphSynthetic, HandOnHipWithoutClosingStillGivesATree) {
  synth::PoseOptions pose;
  pose.preset = "hand_on_hip";
  const synth::Subject s = synth::makeSubject(synth::SubjectKind::Human, pose, 1);
  const Stages st = skeletonOf(visualHull(s, kHandOnHipGrid), 0);
  TreeOptions o;
  o.hull = &st.hull;
  const SkeletonTree t = buildTree(st.skeleton, o);
  EXPECT_TRUE(t.isTree());
  EXPECT_FALSE(t.has_cycle);
  EXPECT_GE(t.cycles_broken, 1);
  EXPECT_EQ(std::size_t(t.cycles_broken), t.cycle_cuts.size());
}

// Bumps (skeleton_graph.h): a cylinder of radius 6 voxels with lumps on
// it, balls of radius 3 and 3.5 half out of its surface, thinned by ACK3a: the
// lumps grow side branches, and the rule leaves the axis alone.
TEST(GraphSynthetic, ABumpyCylinderIsOneEdge) {
  VoxelGrid g(Eigen::Vector3i(40, 40, 84), Eigen::Vector3d::Zero(), 0.01);
  const Eigen::Vector3d axis(20, 20, 0);
  struct Lump {
    double z, angle, r;
  };
  const std::vector<Lump> lumps = {{16, 0.0, 3.0}, {26, 2.1, 3.5}, {36, 4.2, 3.5},
                                   {46, 1.0, 3.5}, {56, 3.1, 3.0}, {66, 5.2, 3.5}};
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const Eigen::Vector3d p(x, y, z);
        bool in = z >= 8 && z <= 76 && (p - axis).head<2>().norm() <= 6.0;
        for (const Lump& l : lumps) {
          const double out = 6.0 + 0.5 * l.r;
          const Eigen::Vector3d c = axis + Eigen::Vector3d(out * std::cos(l.angle), out * std::sin(l.angle), l.z);
          in = in || (p - c).norm() <= l.r;
        }
        if (in) g.set(x, y, z, 1);
      }
  const Stages st = skeletonOf(g, 0);
  TreeOptions o;
  o.hull = &st.hull;
  o.bump_factor = 0.0;
  const SkeletonTree all = buildTree(st.skeleton, o);
  EXPECT_GE(all.edges.size(), 5u) << "the lumps grow branches";
  o.bump_factor = 2.0;
  const SkeletonTree t = buildTree(st.skeleton, o);
  EXPECT_EQ(t.edges.size(), 1u);
  EXPECT_EQ(t.vertices.size(), 2u);
  const auto ends = std::count_if(all.vertices.begin(), all.vertices.end(),
                                  [](const topopose::TreeVertex& v) { return v.kind == VertexKind::Ending; });
  EXPECT_EQ(t.bumps_pruned, int(ends) - 2) << "every branch but the axis's two ends";
  for (const auto& v : t.vertices) EXPECT_EQ(v.kind, VertexKind::Ending);
}

// Fingers are limbs, not bumps: on open and flexed hands (solid and visual
// hull, grids 64 and 100) a rule removes at most `max_lost` endings within
// two voxels of a fingertip, and an open hand that loses none keeps its five.
void handKeepsItsFingers(double kBumpFactor, double kSlenderness, int max_lost) {
  const std::vector<std::string> fingers = {"thumb", "index", "middle", "ring", "little"};
  int poses = 0, fingertips = 0, lost = 0;
  for (int n : kGrids)
    for (unsigned seed = 1; seed <= 8; ++seed) {
      SCOPED_TRACE("grid " + std::to_string(n) + ", seed " + std::to_string(seed));
      synth::PoseOptions pose;
      pose.preset = seed == 1 ? "rest" : "random";
      if (seed > 4) pose.flexion_min = 0.3, pose.flexion_max = 0.9;
      const synth::Subject s = synth::makeSubject(synth::SubjectKind::Hand, pose, seed);
      for (const bool visual : {false, true}) {
        VoxelGrid hull_grid = visual ? visualHull(s, n) : solidHull(s, n);
        hull::PostprocessOptions po;
        po.closing = visual ? 1 : 0;
        po.incomplete = true;
        const auto report = hull::postprocessHull(hull_grid, po);
        thinning::ThinningOptions to;
        to.selection = thinning::SelectionRule::MaxDistance;
        to.anchors = report.anchors;
        const VoxelGrid skeleton = thinning::skeletonize(hull_grid, to);
        TreeOptions o;
        o.hull = &hull_grid;
        o.anchors = report.anchors;
        o.bump_factor = kBumpFactor;
        o.end_slenderness = kSlenderness;
        std::vector<SkeletonTree> kept;
        const SkeletonTree t = buildTreeAlternatives(skeleton, o, 1, &kept).front();
        ASSERT_EQ(kept.size(), 1u);
        // Endings with a tip within two voxels of a fingertip, before and after.
        auto nearTips = [&](const SkeletonTree& tree) {
          std::set<std::string> near;
          for (const auto& v : tree.vertices)
            if (v.kind == VertexKind::Ending && v.tip)
              for (const auto& f : fingers)
                if ((*v.tip - s.truth.at(f)).norm() <= 2.0 * hull_grid.voxelSize()) near.insert(f);
          return near;
        };
        const std::set<std::string> before = nearTips(kept.front()), after = nearTips(t);
        for (const std::string& f : after) EXPECT_TRUE(before.count(f)) << f;
        const int lost_here = int(before.size()) - int(after.size());
        lost += lost_here;
        if (lost_here > 0) std::cout << "  lost " << lost_here << " fingertip(s): grid " << n << ", seed "
                                     << seed << (visual ? ", visual hull" : ", solid") << "\n";
        if (seed <= 4 && lost_here == 0) {
          EXPECT_EQ(after.size(), 5u) << (visual ? "visual hull" : "solid");
        }
        ++poses;
        fingertips += int(after.size());
      }
    }
  EXPECT_GE(fingertips, 4 * poses) << "fingertips found, on average at least 4 of 5";
  EXPECT_LE(lost, max_lost) << "fingertip endings the rule removed";
}

TEST(GraphSynthetic, AHandKeepsItsFingers) { handKeepsItsFingers(2.0, 0.0, 0); }

// The stubby-end rule at the hand model's slenderness (5): fingers are
// slender, but not always in voxels: at grid 64 the visual hull of one
// open hand (seed 3) loses its little finger and that of a flexed one
// (seed 7) a finger, both a few voxels long past the palm; the other 30 of
// the 32 hulls keep every fingertip. Hence a check in the frame pipeline,
// not a pruning: a frame whose label needs such a finger is partial.
TEST(GraphSynthetic, AHandKeepsMostFingersAsSlenderEnds) { handKeepsItsFingers(0.0, 5.0, 2); }

}  // namespace

