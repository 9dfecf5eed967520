// Thinning benchmark: times ACK3a on a ball, a torus, a star and synthetic
// human hulls at grid 64, 100, 128 and 256 (1 and 2 threads), the look-up table
// generation, and writes the volumes (.npy, uint8, shape (nz, ny, nx)) with
// our timings and counts for the side-by-side run against scikit-image
// (compare_skimage.sh). A benchmark prints figures; it asserts nothing.
//
// Usage: bench_thinning [--write DIR] [--repeat N] [--only SHAPE]
#include "topopose/thinning/thinning.h"
#include "topopose/thinning/topology_tables.h"

#include "shapes.h"
#include "topology_check.h"

#if TOPOPOSE_BENCH_HAVE_SYNTH
#include "topopose/synth/subject.h"
#endif

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace topopose;

struct Shape {
  std::string name;
  VoxelGrid grid;
};

// NumPy .npy v1.0: magic, header length, a Python dict literal, raw data.
void writeNpy(const VoxelGrid& g, const std::string& path) {
  std::string header = "{'descr': '|u1', 'fortran_order': False, 'shape': (" +
                       std::to_string(g.nz()) + ", " + std::to_string(g.ny()) + ", " +
                       std::to_string(g.nx()) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const std::uint16_t len = static_cast<std::uint16_t>(header.size());
  out.put(static_cast<char>(len & 0xFF));
  out.put(static_cast<char>(len >> 8));
  out << header;
  out.write(reinterpret_cast<const char*>(g.data().data()), static_cast<std::streamsize>(g.size()));
}

#if TOPOPOSE_BENCH_HAVE_SYNTH
VoxelGrid humanHull(int n, unsigned seed, const std::string& preset) {
  synth::PoseOptions pose;
  pose.preset = preset;
  const synth::Subject s = synth::makeSubject(synth::SubjectKind::Human, pose, seed);
  const Eigen::AlignedBox3d box = synth::defaultVolume(synth::SubjectKind::Human);
  VoxelGrid g = VoxelGrid::fromBox(box.min(), box.max(), n);
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (s.contains(g.toWorld(Eigen::Vector3i(x, y, z)))) g.set(x, y, z, 1);
  return g;
}
#else
// A stick figure of capsules, in grid units of a grid n voxels tall.
VoxelGrid humanHull(int n, unsigned, const std::string&) {
  const double u = n / 100.0;
  const Eigen::Vector3i dims(n, static_cast<int>(0.6 * n), n);
  const double cx = dims.x() / 2.0, cy = dims.y() / 2.0;
  auto P = [&](double x, double y, double z) { return Eigen::Vector3d(cx + x * u, cy + y * u, z * u); };
  struct C { Eigen::Vector3d a, b; double r; };
  const std::vector<C> caps = {
      {P(0, 0, 48), P(0, 0, 70), 8.0 * u},     {P(0, 0, 79), P(0, 0, 84), 5.0 * u},
      {P(-6, 0, 70), P(-24, 0, 45), 2.5 * u},  {P(6, 0, 70), P(24, 0, 45), 2.5 * u},
      {P(-4, 0, 48), P(-10, 0, 5), 3.5 * u},   {P(4, 0, 48), P(10, 0, 5), 3.5 * u}};
  return test::voxelise(dims, [&](const Eigen::Vector3d& p) {
    for (const auto& c : caps)
      if (test::segmentDistance(p, c.a, c.b) <= c.r) return true;
    return false;
  });
}
#endif

double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Wall-clock time, and the CPU time of the process (on a machine shared
// with other work the CPU time of a 1-thread run is the steadier figure).
double timeOnce(const VoxelGrid& g, const thinning::ThinningOptions& o, VoxelGrid* out,
                double* cpu = nullptr) {
  VoxelGrid w = g;
  const double c0 = cpuMs();
  const auto t0 = std::chrono::steady_clock::now();
  thinning::thinACK3a(w, o);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (cpu) *cpu = cpuMs() - c0;
  if (out) *out = std::move(w);
  return ms;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  int repeat = 7;
  std::string only;  // one shape by name (for profiling); empty: all
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--write") && i + 1 < argc) {
      dir = argv[++i];
    } else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::cerr << "usage: bench_thinning [--write DIR] [--repeat N] [--only SHAPE]\n";
      return 1;
    }
  }

  {
    std::vector<double> gen;
    for (int t : {1, 2}) {
      const double c0 = cpuMs();
      const auto tables = thinning::TopologyTables::compute(t);
      std::printf("look-up tables (2 x 2^26 bits) computed with %d thread(s): %.0f ms wall, "
                  "%.0f ms cpu\n",
                  t, tables.milliseconds(), cpuMs() - c0);
    }
    const auto& inst = thinning::TopologyTables::instance();
    std::printf("look-up tables for this process: %s, %.0f ms\n\n", inst.source().c_str(),
                inst.milliseconds());
  }

  std::vector<Shape> shapes;
  shapes.push_back({"ball_r20", test::ballShape(20.0)});
  shapes.push_back({"torus_R20_r7", test::torusShape(20.0, 7.0)});
  shapes.push_back({"star5", test::starShape(5, 8.0, 3.5, 24.0)});
  for (int n : {64, 100, 128, 256}) shapes.push_back({"human_rest_" + std::to_string(n), humanHull(n, 1, "rest")});
  shapes.push_back({"human_random_100", humanHull(100, 7, "random")});

  std::ofstream tsv;
  if (!dir.empty()) tsv.open(dir + "/ours.tsv");
  std::printf("%-18s %-13s %7s %8s %8s %8s %8s %8s %8s %5s %5s\n", "shape", "dims", "voxels",
              "raster1", "cpu", "dist1", "cpu", "dist2", "dist2+p2", "ends", "junct");
  for (const auto& s : shapes) {
    if (!only.empty() && s.name != only) continue;
    thinning::ThinningOptions raster, dist1, dist2, pers;
    dist1.selection = dist2.selection = pers.selection = thinning::SelectionRule::MaxDistance;
    dist2.threads = pers.threads = 2;
    pers.persistence = 2;
    std::vector<double> t_r, t_d1, t_d2, t_p, c_r, c_d1;
    VoxelGrid skel;
    for (int k = 0; k < repeat; ++k) {
      double c = 0;
      t_r.push_back(timeOnce(s.grid, raster, nullptr, &c));
      c_r.push_back(c);
      t_d1.push_back(timeOnce(s.grid, dist1, &skel, &c));
      c_d1.push_back(c);
      t_d2.push_back(timeOnce(s.grid, dist2, nullptr));
      t_p.push_back(timeOnce(s.grid, pers, nullptr));
    }
    const test::CurveCounts c = test::curveCounts(skel);
    const std::string dims = std::to_string(s.grid.nx()) + "x" + std::to_string(s.grid.ny()) +
                             "x" + std::to_string(s.grid.nz());
    std::printf("%-18s %-13s %7zu %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %5d %5d\n",
                s.name.c_str(), dims.c_str(), s.grid.count(), median(t_r), median(c_r),
                median(t_d1), median(c_d1), median(t_d2), median(t_p), c.ends, c.junctions);
    if (tsv) {
      writeNpy(s.grid, dir + "/" + s.name + ".npy");
      writeNpy(skel, dir + "/" + s.name + ".ours.npy");
      tsv << s.name << '\t' << s.grid.count() << '\t' << median(t_d1) << '\t' << skel.count()
          << '\t' << c.ends << '\t' << c.junctions << '\n';
    }
  }
  std::printf("\ntimes: median of %d runs, ms (wall clock; cpu: CPU time of the same run); "
              "raster1/dist1: 1 thread, raster or distance selection; dist2: 2 threads; +p2: "
              "persistence 2. Counts: dist1 skeleton (the same as dist2: the result does not depend on the thread count).\n",
              repeat);
  return 0;
}
