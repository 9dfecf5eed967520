// Visual hull time per frame: the synthetic human (synth, "random" pose)
// seen by 8 ring cameras of 640x480, grids N = 40 .. 200, 1 and 2 threads.
// The silhouettes are in memory: the figure is the carving (summed-area
// tables + octree + voxel tests), not the PNG decoding. Run:
//   bench_hull --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "topopose/hull/postprocess.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/synth/synth.h"

#include <benchmark/benchmark.h>

#include <memory>

using namespace topopose;

namespace {

struct Scene {
  Rig rig;
  std::vector<cv::Mat> silhouettes;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    const Eigen::AlignedBox3d vol = synth::defaultVolume(synth::SubjectKind::Human);
    sc.rig = synth::makeRingRig(8, 640, 480, vol.min(), vol.max(), false);
    synth::PoseOptions pose;
    pose.preset = "random";
    const synth::Subject subject = synth::makeSubject(synth::SubjectKind::Human, pose, 1);
    for (const Camera& c : sc.rig.cameras)
      sc.silhouettes.push_back(synth::renderSilhouette(subject, c));
    return sc;
  }();
  return s;
}

void BM_VisualHull(benchmark::State& state) {
  const Scene& sc = scene();
  hull::VisualHullSource src;
  src.setRig(sc.rig);
  src.setGridSize(static_cast<int>(state.range(0)));
  src.setThreads(static_cast<int>(state.range(1)));
  src.setSilhouettes(sc.silhouettes);
  VoxelGrid g;
  src.compute(g);  // tables built once, as in a capture
  for (auto _ : state) {
    src.setSilhouettes(sc.silhouettes);
    src.compute(g);
    benchmark::DoNotOptimize(g.data().data());
  }
  state.counters["voxels"] = static_cast<double>(g.count());
  state.counters["grid"] = static_cast<double>(g.size());
}

void BM_VisualHullBruteForce(benchmark::State& state) {
  const Scene& sc = scene();
  hull::VisualHullSource src;
  src.setRig(sc.rig);
  src.setGridSize(static_cast<int>(state.range(0)));
  src.setAccelerated(false);
  src.setSilhouettes(sc.silhouettes);
  VoxelGrid g;
  for (auto _ : state) {
    src.compute(g);
    benchmark::DoNotOptimize(g.data().data());
  }
}

void BM_Postprocess(benchmark::State& state) {
  const Scene& sc = scene();
  hull::VisualHullSource src;
  src.setRig(sc.rig);
  src.setGridSize(static_cast<int>(state.range(0)));
  src.setSilhouettes(sc.silhouettes);
  VoxelGrid raw;
  src.compute(raw);
  for (auto _ : state) {
    VoxelGrid g = raw;
    const hull::HullReport r = hull::postprocessHull(g);
    benchmark::DoNotOptimize(r.empty);
  }
}

}  // namespace

BENCHMARK(BM_VisualHull)
    ->ArgsProduct({{40, 64, 100, 128, 200}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_VisualHullBruteForce)->Arg(64)->Arg(128)->ArgNames({"N"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Postprocess)->Arg(64)->Arg(128)->ArgNames({"N"})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
