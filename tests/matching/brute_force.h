// Reference answer for the alignment distance, by exhaustive search:
// every deletion (contraction) set of both trees, the kernels (degree-2
// vertices suppressed) and every isomorphism between them. Exponential:
// for trees of up to ~8 vertices only. Options: the extremity rule (a model
// leaf kept as itself goes to a data leaf kept as itself; keep_all: no
// deletion set may touch a model leaf's edge) and the thickness term.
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

struct BruteOptions {
  bool on_endings = false;
  bool keep_all = false;
  double lambda = 0.0;  // thickness weight
};

// A merged kernel edge: length (finite part, + kInfTag when infinite) and
// its thickness weight (lambda x the share of length x thickness).
struct KEdge {
  int to = 0;
  double w = 0.0;
  double v = 0.0;
};

inline double mergedDiff(const KEdge& a, const KEdge& b) {
  if ((a.w >= kInfTag) != (b.w >= kInfTag)) return std::numeric_limits<double>::infinity();
  return std::abs(a.w - b.w) + std::abs(a.v - b.v);
}

struct Kernel {
  int n = 0;  // kernel vertices
  std::vector<std::vector<KEdge>> adj;
  std::vector<char> ending;  // an original leaf, alone in its component
  double deleted = 0.0;      // cost of the deletion set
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

inline std::vector<Kernel> allKernels(const matching::WeightedTree& t, bool normalize,
                                      bool keep_leaves, double lambda) {
  const std::vector<double> w = normalisedWeights(t, normalize);
  const int m = static_cast<int>(t.edges.size());
  std::vector<int> deg(static_cast<std::size_t>(t.vertex_count), 0);
  for (const auto& e : t.edges) {
    ++deg[static_cast<std::size_t>(e.a)];
    ++deg[static_cast<std::size_t>(e.b)];
  }
  double volume = 0;
  for (const auto& e : t.edges)
    if (!e.infinite) volume += e.weight * e.thickness;
  std::vector<double> v;
  for (const auto& e : t.edges)
    v.push_back(e.infinite || volume <= 0 ? 0.0 : lambda * e.weight * e.thickness / volume);
  std::vector<Kernel> out;
  for (int mask = 0; mask < (1 << m); ++mask) {
    Kernel k;
    bool finite = true;
    if (keep_leaves) {
      bool touches = false;
      for (int e = 0; e < m; ++e)
        if (mask >> e & 1)
          touches |= deg[static_cast<std::size_t>(t.edges[static_cast<std::size_t>(e)].a)] == 1 ||
                     deg[static_cast<std::size_t>(t.edges[static_cast<std::size_t>(e)].b)] == 1;
      if (touches) continue;
    }
    std::vector<int> comp(static_cast<std::size_t>(t.vertex_count));
    std::iota(comp.begin(), comp.end(), 0);
    auto find = [&](int x) {
      while (comp[static_cast<std::size_t>(x)] != x) x = comp[static_cast<std::size_t>(x)];
      return x;
    };
    for (int e = 0; e < m; ++e)
      if (mask >> e & 1) {
        if (std::isinf(w[static_cast<std::size_t>(e)])) finite = false;
        k.deleted += w[static_cast<std::size_t>(e)] + v[static_cast<std::size_t>(e)];
        comp[static_cast<std::size_t>(find(t.edges[static_cast<std::size_t>(e)].a))] =
            find(t.edges[static_cast<std::size_t>(e)].b);
      }
    if (!finite) continue;
    // Contracted tree over component representatives.
    std::vector<int> id(static_cast<std::size_t>(t.vertex_count), -1);
    std::vector<int> size(static_cast<std::size_t>(t.vertex_count), 0);
    for (int v = 0; v < t.vertex_count; ++v) ++size[static_cast<std::size_t>(find(v))];
    int nc = 0;
    std::vector<char> ending;
    for (int v = 0; v < t.vertex_count; ++v)
      if (find(v) == v) {
        id[static_cast<std::size_t>(v)] = nc++;
        ending.push_back(size[static_cast<std::size_t>(v)] == 1 && deg[static_cast<std::size_t>(v)] == 1);
      }
    // (neighbour, edge index) in the contracted tree.
    std::vector<std::vector<std::pair<int, int>>> adj(static_cast<std::size_t>(nc));
    for (int e = 0; e < m; ++e)
      if (!(mask >> e & 1)) {
        const int a = id[static_cast<std::size_t>(find(t.edges[static_cast<std::size_t>(e)].a))];
        const int b = id[static_cast<std::size_t>(find(t.edges[static_cast<std::size_t>(e)].b))];
        adj[static_cast<std::size_t>(a)].push_back({b, e});
        adj[static_cast<std::size_t>(b)].push_back({a, e});
      }
    auto add = [&](KEdge& ke, int e) {
      const double we = w[static_cast<std::size_t>(e)];
      if (std::isinf(we)) {
        if (ke.w < kInfTag) ke.w += kInfTag;
        return;
      }
      ke.w += we;
      ke.v += v[static_cast<std::size_t>(e)];
    };
    // Suppress degree-2 vertices.
    std::vector<int> kid(static_cast<std::size_t>(nc), -1);
    for (int v = 0; v < nc; ++v)
      if (adj[static_cast<std::size_t>(v)].size() != 2) {
        kid[static_cast<std::size_t>(v)] = k.n++;
        k.ending.push_back(ending[static_cast<std::size_t>(v)]);
      }
    k.adj.assign(static_cast<std::size_t>(k.n), {});
    for (int v = 0; v < nc; ++v) {
      if (kid[static_cast<std::size_t>(v)] < 0) continue;
      for (auto [y, ey] : adj[static_cast<std::size_t>(v)]) {
        int prev = v, cur = y;
        KEdge ke;
        add(ke, ey);
        while (kid[static_cast<std::size_t>(cur)] < 0) {
          const auto& a2 = adj[static_cast<std::size_t>(cur)];
          const auto nxt = a2[0].first == prev ? a2[1] : a2[0];
          prev = cur;
          cur = nxt.first;
          add(ke, nxt.second);
        }
        ke.to = kid[static_cast<std::size_t>(cur)];
        k.adj[static_cast<std::size_t>(kid[static_cast<std::size_t>(v)])].push_back(ke);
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

inline double rootedIsoCost(const Kernel& A, int x, int px, const Kernel& B, int y, int py,
                            const BruteOptions& o) {
  if (o.on_endings && A.ending[static_cast<std::size_t>(x)] && !B.ending[static_cast<std::size_t>(y)])
    return std::numeric_limits<double>::infinity();
  std::vector<KEdge> ca, cb;
  for (auto c : A.adj[static_cast<std::size_t>(x)])
    if (c.to != px) ca.push_back(c);
  for (auto c : B.adj[static_cast<std::size_t>(y)])
    if (c.to != py) cb.push_back(c);
  if (ca.size() != cb.size()) return std::numeric_limits<double>::infinity();
  const std::size_t k = ca.size();
  // cost[i][j]: child i of x paired with child j of y.
  std::vector<double> cost(k * k);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      cost[i * k + j] = mergedDiff(ca[i], cb[j]) +
                        rootedIsoCost(A, ca[i].to, x, B, cb[j].to, y, o);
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

inline double isoCost(const Kernel& A, const Kernel& B, const BruteOptions& o) {
  if (A.n != B.n || A.degree_signature != B.degree_signature)
    return std::numeric_limits<double>::infinity();
  if (A.n == 1)
    return o.on_endings && A.ending[0] && !B.ending[0] ? std::numeric_limits<double>::infinity() : 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int y = 0; y < B.n; ++y) best = std::min(best, rootedIsoCost(A, 0, -1, B, y, -1, o));
  return best;
}

/** \brief The alignment distance by exhaustive search. */
inline double bruteForceDistance(const matching::WeightedTree& model,
                                 const matching::WeightedTree& data, bool normalize,
                                 const BruteOptions& o = {}) {
  const double lambda = o.lambda > 0 && model.hasThickness() && data.hasThickness() ? o.lambda : 0.0;
  const auto K1 = allKernels(model, normalize, o.keep_all, lambda);
  const auto K2 = allKernels(data, normalize, false, lambda);
  double best = std::numeric_limits<double>::infinity();
  for (const Kernel& a : K1) {
    if (a.deleted >= best) break;
    for (const Kernel& b : K2) {
      if (a.deleted + b.deleted >= best) break;
      best = std::min(best, a.deleted + b.deleted + isoCost(a, b, o));
    }
  }
  return best;
}

}  // namespace topopose::test
