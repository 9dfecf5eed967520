// Reference answer for the alignment distance, by exhaustive search:
// every deletion (contraction) set of both trees, the kernels (degree-2
// vertices suppressed) and every isomorphism between them. Exponential:
// for trees of up to ~8 vertices only.
#pragma once

#include "topopose/matching/homeomorphic_alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace topopose::test {

// A merged path with an infinite edge is stored as its finite part + kInfTag
// (finite weights stay far below it), so that two such paths compare by
// their finite parts and an infinite and a finite path never match.
constexpr double kInfTag = 1e4;  // the test trees sum to far less

inline double mergedDiff(double a, double b) {
  if ((a >= kInfTag) != (b >= kInfTag)) return std::numeric_limits<double>::infinity();
  return std::abs(a - b);
}

struct Kernel {
  int n = 0;                                      // kernel vertices
  // (neighbour, merged weight: finite part, or finite part + kInfTag when infinite)
  std::vector<std::vector<std::pair<int, double>>> adj;
  double deleted = 0.0;                           // cost of the deletion set
  std::vector<int> degree_signature;
};

inline std::vector<double> normalisedWeights(const matching::WeightedTree& t, bool normalize) {
  double total = 0;
  for (const auto& e : t.edges)
    if (!e.infinite) total += e.weight;
  const double s = normalize && total > 0 ? 1.0 / total : 1.0;
  std::vector<double> w;
  for (const auto& e : t.edges)
    w.push_back(e.infinite ? std::numeric_limits<double>::infinity() : e.weight * s);
  return w;
}

inline std::vector<Kernel> allKernels(const matching::WeightedTree& t, bool normalize) {
  const std::vector<double> w = normalisedWeights(t, normalize);
  const int m = static_cast<int>(t.edges.size());
  std::vector<Kernel> out;
  for (int mask = 0; mask < (1 << m); ++mask) {
    Kernel k;
    bool finite = true;
    std::vector<int> comp(static_cast<std::size_t>(t.vertex_count));
    std::iota(comp.begin(), comp.end(), 0);
    auto find = [&](int x) {
      while (comp[static_cast<std::size_t>(x)] != x) x = comp[static_cast<std::size_t>(x)];
      return x;
    };
    for (int e = 0; e < m; ++e)
      if (mask >> e & 1) {
        if (std::isinf(w[static_cast<std::size_t>(e)])) finite = false;
        k.deleted += w[static_cast<std::size_t>(e)];
        comp[static_cast<std::size_t>(find(t.edges[static_cast<std::size_t>(e)].a))] =
            find(t.edges[static_cast<std::size_t>(e)].b);
      }
    if (!finite) continue;
    // Contracted tree over component representatives.
    std::vector<int> id(static_cast<std::size_t>(t.vertex_count), -1);
    int nc = 0;
    for (int v = 0; v < t.vertex_count; ++v)
      if (find(v) == v) id[static_cast<std::size_t>(v)] = nc++;
    std::vector<std::vector<std::pair<int, double>>> adj(static_cast<std::size_t>(nc));
    for (int e = 0; e < m; ++e)
      if (!(mask >> e & 1)) {
        const int a = id[static_cast<std::size_t>(find(t.edges[static_cast<std::size_t>(e)].a))];
        const int b = id[static_cast<std::size_t>(find(t.edges[static_cast<std::size_t>(e)].b))];
        adj[static_cast<std::size_t>(a)].push_back({b, w[static_cast<std::size_t>(e)]});
        adj[static_cast<std::size_t>(b)].push_back({a, w[static_cast<std::size_t>(e)]});
      }
    // Suppress degree-2 vertices.
    std::vector<int> kid(static_cast<std::size_t>(nc), -1);
    for (int v = 0; v < nc; ++v)
      if (adj[static_cast<std::size_t>(v)].size() != 2) kid[static_cast<std::size_t>(v)] = k.n++;
    k.adj.assign(static_cast<std::size_t>(k.n), {});
    for (int v = 0; v < nc; ++v) {
      if (kid[static_cast<std::size_t>(v)] < 0) continue;
      for (auto [y, wy] : adj[static_cast<std::size_t>(v)]) {
        int prev = v, cur = y;
        double sum = std::isinf(wy) ? kInfTag : wy;
        while (kid[static_cast<std::size_t>(cur)] < 0) {
          const auto& a2 = adj[static_cast<std::size_t>(cur)];
          const auto nxt = a2[0].first == prev ? a2[1] : a2[0];
          prev = cur;
          cur = nxt.first;
          if (!std::isinf(nxt.second))
            sum += nxt.second;
          else if (sum < kInfTag)
            sum += kInfTag;
        }
        k.adj[static_cast<std::size_t>(kid[static_cast<std::size_t>(v)])].push_back(
            {kid[static_cast<std::size_t>(cur)], sum});
      }
    }
    for (const auto& a : k.adj) k.degree_signature.push_back(static_cast<int>(a.size()));
    std::sort(k.degree_signature.begin(), k.degree_signature.end());
    out.push_back(std::move(k));
  }
  std::sort(out.begin(), out.end(),
            [](const Kernel& a, const Kernel& b) { return a.deleted < b.deleted; });
  return out;
}

inline double rootedIsoCost(const Kernel& A, int x, int px, const Kernel& B, int y, int py) {
  std::vector<std::pair<int, double>> ca, cb;
  for (auto c : A.adj[static_cast<std::size_t>(x)])
    if (c.first != px) ca.push_back(c);
  for (auto c : B.adj[static_cast<std::size_t>(y)])
    if (c.first != py) cb.push_back(c);
  if (ca.size() != cb.size()) return std::numeric_limits<double>::infinity();
  const std::size_t k = ca.size();
  // cost[i][j]: child i of x paired with child j of y.
  std::vector<double> cost(k * k);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      cost[i * k + j] = mergedDiff(ca[i].second, cb[j].second) +
                        rootedIsoCost(A, ca[i].first, x, B, cb[j].first, y);
  std::vector<std::size_t> perm(k);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double s = 0;
    for (std::size_t i = 0; i < k; ++i) s += cost[i * k + perm[i]];
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

inline double isoCost(const Kernel& A, const Kernel& B) {
  if (A.n != B.n || A.degree_signature != B.degree_signature)
    return std::numeric_limits<double>::infinity();
  if (A.n == 1) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int y = 0; y < B.n; ++y) best = std::min(best, rootedIsoCost(A, 0, -1, B, y, -1));
  return best;
}

/** \brief The alignment distance by exhaustive search. */
inline double bruteForceDistance(const matching::WeightedTree& model,
                                 const matching::WeightedTree& data, bool normalize) {
  const auto K1 = allKernels(model, normalize);
  const auto K2 = allKernels(data, normalize);
  double best = std::numeric_limits<double>::infinity();
  for (const Kernel& a : K1) {
    if (a.deleted >= best) break;
    for (const Kernel& b : K2) {
      if (a.deleted + b.deleted >= best) break;
      best = std::min(best, a.deleted + b.deleted + isoCost(a, b));
    }
  }
  return best;
}

}  // namespace topopose::test
