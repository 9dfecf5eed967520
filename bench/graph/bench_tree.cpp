// Data-tree time per frame: buildTree with the hull (limb tips, cycle
// breaking) on the ACK3a skeleton of the visual hull of the synthetic human
// ("random" pose, seed 1, and the hand on the hip) seen by 8 ring cameras of
// 640x480, post-processed as `topopose run` does (closing 1), grids 64, 100,
// 128. Run:
//   bench_tree --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "topopose/graph/skeleton_graph.h"
#include "topopose/hull/postprocess.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/synth/synth.h"
#include "topopose/thinning/thinning.h"

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <utility>

using namespace topopose;

namespace {

struct Stages {
  VoxelGrid hull, skeleton;
};

const Stages& stages(int grid, bool hand_on_hip) {
  static std::map<std::pair<int, bool>, Stages> cache;
  auto it = cache.find({grid, hand_on_hip});
  if (it != cache.end()) return it->second;
  const Eigen::AlignedBox3d vol = synth::defaultVolume(synth::SubjectKind::Human);
  const Rig rig = synth::makeRingRig(8, 640, 480, vol.min(), vol.max(), false);
  synth::PoseOptions pose;
  pose.preset = hand_on_hip ? "hand_on_hip" : "random";
  const synth::Subject subject = synth::makeSubject(synth::SubjectKind::Human, pose, 1);
  std::vector<cv::Mat> sil;
  for (const Camera& c : rig.cameras) sil.push_back(synth::renderSilhouette(subject, c));
  hull::VisualHullSource src;
  src.setRig(rig);
  src.setGridSize(grid);
  src.setSilhouettes(sil);
  Stages st;
  src.compute(st.hull);
  hull::PostprocessOptions post;
  post.closing = 1;
  hull::postprocessHull(st.hull, post);
  thinning::ThinningOptions thin;
  thin.selection = thinning::SelectionRule::MaxDistance;
  st.skeleton = thinning::skeletonize(st.hull, thin);
  return cache.emplace(std::make_pair(grid, hand_on_hip), std::move(st)).first->second;
}

void BM_BuildTree(benchmark::State& state) {
  const Stages& st = stages(static_cast<int>(state.range(0)), state.range(1) != 0);
  graph::TreeOptions o;
  o.hull = &st.hull;
  SkeletonTree t;
  for (auto _ : state) {
    t = graph::buildTree(st.skeleton, o);
    benchmark::DoNotOptimize(t.vertices.data());
  }
  state.counters["vertices"] = static_cast<double>(t.vertices.size());
  state.counters["cuts"] = t.cycles_broken;
  state.counters["skeleton"] = static_cast<double>(st.skeleton.count());
}

// The other cuts too (what `topopose run` builds on a frame with a loop):
// the crop and the hull's distance transform are shared by all the trees.
void BM_BuildTreeAlternatives(benchmark::State& state) {
  const Stages& st = stages(static_cast<int>(state.range(0)), true);
  graph::TreeOptions o;
  o.hull = &st.hull;
  std::vector<SkeletonTree> trees;
  for (auto _ : state) {
    trees = graph::buildTreeAlternatives(st.skeleton, o);
    benchmark::DoNotOptimize(trees.data());
  }
  state.counters["trees"] = static_cast<double>(trees.size());
}

}  // namespace

BENCHMARK(BM_BuildTreeAlternatives)->Arg(64)->Arg(100)->Arg(128)->Unit(benchmark::kMillisecond)->UseRealTime();

// Args: grid, hand on the hip (0/1).
BENCHMARK(BM_BuildTree)
    ->ArgsProduct({{64, 100, 128}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
