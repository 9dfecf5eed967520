// Alignment time of the human and hand models against random data trees of
// 5-40 vertices and maximal degree 3-6 (the DP alone, and the whole matching
// stage with constraints). Targets: under 1 ms for a human-sized data tree
// (up to 15 vertices), under 10 ms for the hand.
#include "topopose/io/model_io.h"
#include "topopose/matching/homeomorphic_alignment.h"
#include "topopose/matching/tree_matching_registration.h"

#include <benchmark/benchmark.h>

#include <random>

namespace {

using topopose::SkeletonTree;
using topopose::matching::WeightedTree;

// A random tree: every new vertex hangs from a random earlier one whose
// degree is still below max_degree; weights uniform in [0.05, 1].
SkeletonTree randomTree(int n, int max_degree, unsigned seed) {
  std::mt19937 rng(seed);
  SkeletonTree t;
  std::vector<int> deg(static_cast<std::size_t>(n), 0);
  std::uniform_real_distribution<double> w(0.05, 1.0), c(-1.0, 1.0);
  for (int v = 0; v < n; ++v) {
    topopose::TreeVertex tv;
    tv.id = v;
    tv.position = Eigen::Vector3d(c(rng), c(rng), c(rng));
    t.vertices.push_back(tv);
    if (v == 0) continue;
    int p;
    do {
      p = std::uniform_int_distribution<int>(0, v - 1)(rng);
    } while (deg[static_cast<std::size_t>(p)] >= max_degree);
    ++deg[static_cast<std::size_t>(p)];
    ++deg[static_cast<std::size_t>(v)];
    t.edges.push_back({p, v, w(rng), false});
  }
  for (auto& v : t.vertices)
    v.kind = deg[static_cast<std::size_t>(v.id)] == 1 ? topopose::VertexKind::Ending
                                                       : topopose::VertexKind::Junction;
  return t;
}

// A hand-like data tree needs one infinite edge (the forearm anchor): the
// last leaf's edge.
SkeletonTree withAnchor(SkeletonTree t) {
  for (auto it = t.edges.rbegin(); it != t.edges.rend(); ++it) {
    const auto inc = t.incidentEdges();
    if (inc[static_cast<std::size_t>(it->b)].size() == 1) {
      it->infinite = true;
      t.vertices[static_cast<std::size_t>(it->b)].anchor = true;
      break;
    }
  }
  return t;
}

const topopose::ModelTree& model(const std::string& name) {
  static std::map<std::string, topopose::ModelTree> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, topopose::io::readModel(name, {std::string(TOPOPOSE_DATA_DIR) + "/models"})).first;
  return it->second;
}

void alignDP(benchmark::State& state, const std::string& name) {
  const int n = static_cast<int>(state.range(0)), d = static_cast<int>(state.range(1));
  SkeletonTree t = randomTree(n, d, static_cast<unsigned>(n * 100 + d));
  if (name == "hand") t = withAnchor(t);
  topopose::matching::HomeomorphicAlignment ha;
  ha.setModel(WeightedTree::fromModel(model(name)));
  ha.setData(WeightedTree::fromSkeleton(t));
  topopose::matching::Alignment a;
  for (auto _ : state) {
    ha.compute(a);
    benchmark::DoNotOptimize(a.distance);
  }
  state.counters["memo"] = static_cast<double>(ha.memoEntries());
}

void matchStage(benchmark::State& state, const std::string& name) {
  const int n = static_cast<int>(state.range(0)), d = static_cast<int>(state.range(1));
  SkeletonTree t = randomTree(n, d, static_cast<unsigned>(n * 100 + d));
  if (name == "hand") t = withAnchor(t);
  topopose::matching::TreeMatchingRegistration reg;
  reg.setModel(model(name));
  reg.setInputTree(t);
  topopose::FrameResult r;
  for (auto _ : state) {
    reg.align(r);
    benchmark::DoNotOptimize(r.distance);
  }
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int d : {3, 4, 6})
    for (int n : {5, 10, 15, 20, 30, 40}) b->Args({n, d});
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK_CAPTURE(alignDP, human, std::string("human"))->Apply(sizes);
BENCHMARK_CAPTURE(alignDP, hand, std::string("hand"))->Apply(sizes);
BENCHMARK_CAPTURE(matchStage, human, std::string("human"))->Apply(sizes);
BENCHMARK_CAPTURE(matchStage, hand, std::string("hand"))->Apply(sizes);
BENCHMARK_MAIN();
