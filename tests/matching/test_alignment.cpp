// The alignment distance against an exhaustive search, and its properties.
#include "brute_force.h"

#include "topopose/matching/homeomorphic_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

using topopose::matching::Alignment;
using topopose::matching::HomeomorphicAlignment;
using topopose::matching::WeightedTree;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Weights { Integer, Real, WithInfinite };

WeightedTree randomTree(std::mt19937& rng, int n, Weights kind) {
  WeightedTree t;
  t.vertex_count = n;
  std::uniform_int_distribution<int> wi(1, 5);
  std::uniform_real_distribution<double> wr(0.0, 1.0);
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (int v = 1; v < n; ++v) {
    std::uniform_int_distribution<int> pick(0, v - 1);
    int parent = pick(rng);
    while (degree[static_cast<std::size_t>(parent)] >= 5) parent = pick(rng);  // degree <= 6
    ++degree[static_cast<std::size_t>(parent)];
    ++degree[static_cast<std::size_t>(v)];
    WeightedTree::Edge e{parent, v, 0.0, false, 0.0};
    e.weight = kind == Weights::Integer ? wi(rng) : wr(rng);
    if (kind == Weights::WithInfinite && std::uniform_int_distribution<int>(0, 5)(rng) == 0)
      e.infinite = true;
    t.edges.push_back(e);
  }
  // Shuffle vertex labels so that vertex 0 is not always a root-like vertex.
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  for (auto& e : t.edges) {
    e.a = perm[static_cast<std::size_t>(e.a)];
    e.b = perm[static_cast<std::size_t>(e.b)];
  }
  return t;
}

Alignment align(const WeightedTree& model, const WeightedTree& data, bool normalize = true) {
  HomeomorphicAlignment ha;
  ha.setModel(model);
  ha.setData(data);
  ha.setNormalize(normalize);
  Alignment a;
  EXPECT_EQ(ha.compute(a), HomeomorphicAlignment::Status::Ok) << ha.message();
  return a;
}

// The trace-back is a consistent alignment whose operations cost the distance.
void checkTrace(const Alignment& a, const WeightedTree& model, const WeightedTree& data) {
  if (!std::isfinite(a.distance)) return;
  EXPECT_NEAR(a.deletion_cost + a.resize_cost, a.distance, 1e-9);
  std::set<int> dm(a.deleted_model_edges.begin(), a.deleted_model_edges.end());
  std::set<int> dd(a.deleted_data_edges.begin(), a.deleted_data_edges.end());
  EXPECT_EQ(dm.size(), a.deleted_model_edges.size()) << "a model edge deleted twice";
  EXPECT_EQ(dd.size(), a.deleted_data_edges.size()) << "a data edge deleted twice";
  // Every edge is deleted or on exactly one merged path.
  std::size_t model_path_edges = 0, data_path_edges = 0;
  for (const auto& m : a.merged) {
    model_path_edges += m.model_path.size() - 1;
    data_path_edges += m.data_path.size() - 1;
  }
  EXPECT_EQ(dm.size() + model_path_edges, model.edges.size());
  EXPECT_EQ(dd.size() + data_path_edges, data.edges.size());
  EXPECT_EQ(a.matched.size(), a.merged.size() + 1);
}

}  // namespace

TEST(HomeomorphicAlignment, EqualsBruteForceOnRandomTrees) {
  std::mt19937 rng(20090527);
#if TOPOPOSE_SANITIZED
  const int pairs = 600;
#else
  const int pairs = 3000;
#endif
  int checked_finite = 0;
  for (int k = 0; k < pairs; ++k) {
    const Weights kind = static_cast<Weights>(k % 3);
    const int max_n = k % 10 == 0 ? 8 : 7;
    const int n1 = std::uniform_int_distribution<int>(1, max_n)(rng);
    const int n2 = std::uniform_int_distribution<int>(1, max_n)(rng);
    const WeightedTree t1 = randomTree(rng, n1, kind);
    const WeightedTree t2 = randomTree(rng, n2, kind);
    const bool normalize = kind != Weights::Integer;
    const double brute = topopose::test::bruteForceDistance(t1, t2, normalize);
    const Alignment a = align(t1, t2, normalize);
    if (std::isinf(brute)) {
      EXPECT_TRUE(std::isinf(a.distance)) << "pair " << k;
    } else {
      ++checked_finite;
      ASSERT_NEAR(a.distance, brute, 1e-9) << "pair " << k << " n1=" << n1 << " n2=" << n2;
      checkTrace(a, t1, t2);
    }
  }
  EXPECT_GT(checked_finite, pairs / 2);
}

// The extremity rule (model leaves on data leaves, with or without keeping
// every model branch) and the thickness term keep the programme exact.
TEST(HomeomorphicAlignment, EqualsBruteForceWithExtremityRuleAndThickness) {
  std::mt19937 rng(20261217);
#if TOPOPOSE_SANITIZED
  const int pairs = 400;
#else
  const int pairs = 2400;
#endif
  int finite = 0, infinite = 0, inexact = 0;
  std::uniform_real_distribution<double> thick(0.2, 2.0);
  for (int k = 0; k < pairs; ++k) {
    const Weights kind = static_cast<Weights>(k % 3);
    // Models have a junction (with two vertices, "every leaf deleted" leaves
    // a kernel vertex that is a merged pair of leaves, which the rule refuses).
    const int n1 = std::uniform_int_distribution<int>(3, 7)(rng);
    const int n2 = std::uniform_int_distribution<int>(1, 7)(rng);
    WeightedTree t1 = randomTree(rng, n1, kind);
    WeightedTree t2 = randomTree(rng, n2, kind);
    topopose::test::BruteOptions o;
    o.on_endings = k % 4 != 3;
    o.keep_all = k % 2 == 0;
    o.lambda = k % 3 == 0 ? 0.0 : 0.7;
    for (WeightedTree* t : {&t1, &t2})
      for (auto& e : t->edges)
        if (k % 5 != 0 || std::uniform_int_distribution<int>(0, 1)(rng) > 0) e.thickness = thick(rng);
    const bool normalize = kind != Weights::Integer;
    const double brute = topopose::test::bruteForceDistance(t1, t2, normalize, o);
    HomeomorphicAlignment ha;
    ha.setModel(t1);
    ha.setData(t2);
    ha.setNormalize(normalize);
    ha.setExtremityRule(o.on_endings, o.keep_all);
    ha.setThicknessWeight(o.lambda);
    Alignment a;
    ASSERT_EQ(ha.compute(a), HomeomorphicAlignment::Status::Ok);
    if (std::isinf(brute)) {
      ++infinite;
      EXPECT_TRUE(std::isinf(a.distance)) << "pair " << k;
      continue;
    }
    ++finite;
    // The programme never beats the exhaustive search. It can lose to it
    // only with the extremity rule: when no model branch may be deleted, a
    // split junction contracted on both sides with the branches crossing
    // (model u-s and data v-r both contracted, s's branches going to v's
    // and r's) is an alignment the recurrence does not enumerate.
    ASSERT_GE(a.distance, brute - 1e-9) << "pair " << k;
    if (a.distance > brute + 1e-9) {
      ++inexact;
      EXPECT_TRUE(o.keep_all) << "pair " << k << ": inexact without keep_all";
    }
    checkTrace(a, t1, t2);
    if (!o.on_endings) continue;
    // Every model leaf that is labelled sits on a data leaf.
    std::vector<int> d1(static_cast<std::size_t>(n1)), d2(static_cast<std::size_t>(n2));
    for (const auto& e : t1.edges) {
      ++d1[static_cast<std::size_t>(e.a)];
      ++d1[static_cast<std::size_t>(e.b)];
    }
    for (const auto& e : t2.edges) {
      ++d2[static_cast<std::size_t>(e.a)];
      ++d2[static_cast<std::size_t>(e.b)];
    }
    for (int m = 0; m < n1; ++m) {
      if (d1[static_cast<std::size_t>(m)] != 1) continue;
      const int d = a.model_to_data[static_cast<std::size_t>(m)];
      if (o.keep_all) {
        EXPECT_GE(d, 0) << "pair " << k << ": model leaf " << m << " deleted";
      }
      if (d >= 0) {
        EXPECT_EQ(d2[static_cast<std::size_t>(d)], 1) << "pair " << k << ": leaf on a junction";
      }
    }
  }
  EXPECT_GT(finite, pairs / 3);
  EXPECT_GT(infinite, pairs / 20);
  EXPECT_LE(inexact, finite / 100) << inexact << " of " << finite << " pairs above the exhaustive search";
  std::printf("extremity rule: %d finite pairs, %d above the exhaustive search\n", finite, inexact);
}

TEST(HomeomorphicAlignment, SelfDistanceIsZero) {
  std::mt19937 rng(7);
  for (int k = 0; k < 200; ++k) {
    const WeightedTree t = randomTree(rng, 1 + k % 15, static_cast<Weights>(k % 3));
    const Alignment a = align(t, t);
    EXPECT_NEAR(a.distance, 0.0, 1e-12);
    checkTrace(a, t, t);
  }
}

TEST(HomeomorphicAlignment, SubdividedEdgeCostsNothing) {
  std::mt19937 rng(11);
  for (int k = 0; k < 200; ++k) {
    WeightedTree t = randomTree(rng, 2 + k % 14, k % 2 ? Weights::Real : Weights::Integer);
    WeightedTree s = t;
    // Split edge e by a new degree-2 vertex at a random fraction.
    const std::size_t e = static_cast<std::size_t>(k) % s.edges.size();
    const double f = std::uniform_real_distribution<double>(0.1, 0.9)(rng);
    const int mid = s.vertex_count++;
    const auto old = s.edges[e];
    s.edges[e] = {old.a, mid, old.weight * f, false};
    s.edges.push_back({mid, old.b, old.weight * (1 - f), false});
    EXPECT_NEAR(align(t, s).distance, 0.0, 1e-12);
    EXPECT_NEAR(align(s, t).distance, 0.0, 1e-12);
  }
}

TEST(HomeomorphicAlignment, Symmetric) {
  std::mt19937 rng(13);
  for (int k = 0; k < 300; ++k) {
    const WeightedTree t1 = randomTree(rng, 1 + k % 12, Weights::Real);
    const WeightedTree t2 = randomTree(rng, 1 + (k * 7) % 12, Weights::Real);
    const double d12 = align(t1, t2).distance, d21 = align(t2, t1).distance;
    EXPECT_NEAR(d12, d21, 1e-12);
    EXPECT_GE(d12, 0.0);
    EXPECT_LE(d12, 2.0 + 1e-12);
  }
}

namespace {

// A star: centre 0 and leaves 1..k with the given weights.
WeightedTree star(const std::vector<double>& w) {
  WeightedTree t;
  t.vertex_count = static_cast<int>(w.size()) + 1;
  for (std::size_t i = 0; i < w.size(); ++i) t.edges.push_back({0, static_cast<int>(i) + 1, w[i], false});
  return t;
}

}  // namespace

TEST(HomeomorphicAlignment, SpuriousShortBranchCostsAboutItsWeight) {
  const WeightedTree model = star({1.0, 1.0, 1.0});
  for (double eps : {0.01, 0.03, 0.05}) {
    // Data: the same star plus a short spur on the first limb (a new junction).
    WeightedTree data;
    data.vertex_count = 6;
    data.edges = {{0, 1, 0.5, false}, {1, 2, 0.5, false}, {0, 3, 1.0, false},
                  {0, 4, 1.0, false}, {1, 5, eps, false}};
    const Alignment a = align(model, data, /*normalize=*/false);
    EXPECT_NEAR(a.distance, eps, 1e-12);
    ASSERT_EQ(a.deleted_data_edges.size(), 1u);
    EXPECT_EQ(a.deleted_data_edges[0], 4);
    EXPECT_TRUE(a.deleted_model_edges.empty());
    checkTrace(a, model, data);
  }
}

TEST(HomeomorphicAlignment, SplitJunctionMatchesDegreeFourVertex) {
  // Model: a degree-4 vertex (like a neck with head, two arms, torso).
  const WeightedTree model = star({0.2, 0.8, 0.8, 0.55});
  // Data: two junctions 0.02 apart, two limbs on each.
  WeightedTree data;
  data.vertex_count = 6;
  data.edges = {{0, 1, 0.02, false}, {0, 2, 0.2, false}, {0, 3, 0.8, false},
                {1, 4, 0.8, false},  {1, 5, 0.55, false}};
  const Alignment a = align(model, data, /*normalize=*/false);
  EXPECT_NEAR(a.distance, 0.02, 1e-12);
  // The centre is matched to one of the two junctions and the other is merged in.
  EXPECT_TRUE(a.model_to_data[0] == 0 || a.model_to_data[0] == 1);
  EXPECT_EQ(a.deleted_data_edges, std::vector<int>{0});
  EXPECT_EQ(a.model_to_data[1], 2);
  EXPECT_EQ(a.model_to_data[4], 5);
  checkTrace(a, model, data);
}

TEST(HomeomorphicAlignment, InfiniteLimbs) {
  // An infinite limb matches an infinite limb for free, never a finite one.
  WeightedTree model = star({1.0, 1.0});
  model.edges[1].infinite = true;
  WeightedTree data = star({1.2, 7.0});
  data.edges[1].infinite = true;
  const Alignment a = align(model, data, false);
  EXPECT_NEAR(a.distance, 0.2, 1e-12);
  WeightedTree finite = star({1.0, 1.0});
  EXPECT_TRUE(std::isinf(align(model, finite, false).distance));
}

TEST(HomeomorphicAlignment, RefusesTooLargeTrees) {
  std::mt19937 rng(3);
  HomeomorphicAlignment ha;
  ha.setModel(randomTree(rng, 7, Weights::Real));
  ha.setData(randomTree(rng, 41, Weights::Real));
  Alignment a;
  EXPECT_EQ(ha.compute(a), HomeomorphicAlignment::Status::TooLarge);
  EXPECT_NE(ha.message().find("41"), std::string::npos);
  ha.setData(star(std::vector<double>(7, 1.0)));  // degree 7 > 6
  EXPECT_EQ(ha.compute(a), HomeomorphicAlignment::Status::TooLarge);
  ha.setData(star(std::vector<double>(6, 1.0)));
  EXPECT_EQ(ha.compute(a), HomeomorphicAlignment::Status::Ok);
}
