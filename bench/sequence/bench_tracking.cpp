// Time of the sequence pass (sequence::trackIdentities) per frame: a take of
// N frames of the human (two symmetric pairs, feet as facing parts) whose
// frames label the sides at random, with gaps, and L labellings each (the
// frame's own, and L - 1 that put one part 0.3 m elsewhere; at most 8 in a
// result): 4 x L states per frame. Target: well under 1 ms per
// frame (issue "Sequences"), so that a run keeps >= 30 frames/s.
#include "topopose/sequence/identity_tracking.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace {

using topopose::FrameResult;
using topopose::LabelledPart;

topopose::ModelTree human() {
  topopose::ModelTree m;
  m.name = "human";
  m.parts = {"head", "neck", "pelvis", "hand_l", "hand_r", "foot_l", "foot_r"};
  m.symmetric = {{3, 4}, {5, 6}};
  m.facing = {5, 6};
  return m;
}

std::vector<FrameResult> take(int n, int labellings) {
  std::mt19937 rng(1);
  std::bernoulli_distribution coin(0.5), gap(0.05);
  std::vector<FrameResult> out;
  for (int f = 0; f < n; ++f) {
    FrameResult r;
    r.frame = f;
    r.matched = true;
    if (gap(rng)) {  // an aborted frame
      out.push_back(r);
      continue;
    }
    const double x = 0.05 * f, s = 0.15 * std::sin(0.5 * f);
    const bool sh = coin(rng), sf = coin(rng);
    auto add = [&](const char* name, Eigen::Vector3d p, Eigen::Vector3d toe) {
      LabelledPart lp;
      lp.name = name;
      lp.position = p;
      lp.skeleton_position = p - toe;
      r.parts.push_back(lp);
    };
    const Eigen::Vector3d none = Eigen::Vector3d::Zero(), toe(0.1, 0, 0);
    add("head", {x, 0, 1.7}, none);
    add("neck", {x, 0, 1.45}, none);
    add("pelvis", {x, 0, 0.95}, none);
    add(sh ? "hand_r" : "hand_l", {x + s, 0.2, 0.9}, none);
    add(sh ? "hand_l" : "hand_r", {x - s, -0.2, 0.9}, none);
    add(sf ? "foot_r" : "foot_l", {x - s, 0.1, 0.05}, toe);
    add(sf ? "foot_l" : "foot_r", {x + s, -0.1, 0.05}, toe);
    r.labellings.push_back({0.3, r.parts});
    for (int k = 1; k < labellings; ++k) {
      r.labellings.push_back({0.3 + 0.01 * k, r.parts});
      r.labellings.back().parts[static_cast<std::size_t>(k) % r.parts.size()].position.z() += 0.3;
    }
    out.push_back(r);
  }
  return out;
}

void BM_TrackIdentities(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<FrameResult> frames = take(n, static_cast<int>(state.range(1)));
  const topopose::ModelTree model = human();
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<FrameResult> copy = frames;
    state.ResumeTiming();
    benchmark::DoNotOptimize(topopose::sequence::trackIdentities(copy, model));
  }
  state.SetItemsProcessed(state.iterations() * n);  // items: frames
}
BENCHMARK(BM_TrackIdentities)
    ->Args({100, 1})
    ->Args({1000, 1})
    ->Args({1000, 8})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
