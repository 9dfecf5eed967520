#include "topopose/common/distance_transform.h"

#include <algorithm>
#include <limits>

namespace topopose {
namespace {

// Lower envelope of the parabolas (q - p)^2 + f[p], p = 0..n-1 (all f
// finite), evaluated at every q into d (Felzenszwalb and Huttenlocher 2012,
// algorithm DT(f)). v, z: scratch of n and n + 1 entries.
void envelope1d(const std::int64_t* f, int n, std::int64_t* d, int* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    const std::int64_t fq = f[q] + std::int64_t(q) * q;
    auto meet = [&](int p) { return double(fq - (f[p] + std::int64_t(p) * p)) / (2.0 * (q - p)); };
    double s = meet(v[k]);
    while (s <= z[k]) s = meet(v[--k]);  // z[0] = -inf ends the loop
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const std::int64_t dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

// One pass along an axis of `len` samples `stride` apart, for each of the
// lines starting at `bases`. In a line, only the span from the first to the
// last non-zero sample changes, and only the background samples just
// outside it (real, or outside the box) matter to it: every farther
// background sample is farther from every voxel of the span.
void axisPass(std::vector<std::uint32_t>& g, int len, std::size_t stride, int n1, std::size_t s1,
              int n2, std::size_t s2) {
  std::vector<std::int64_t> f(static_cast<std::size_t>(len) + 2), d(f.size());
  std::vector<int> v(f.size());
  std::vector<double> z(f.size() + 1);
  for (int j = 0; j < n2; ++j)
    for (int i = 0; i < n1; ++i) {
      const std::size_t base = static_cast<std::size_t>(i) * s1 + static_cast<std::size_t>(j) * s2;
      int a = 0;
      while (a < len && !g[base + static_cast<std::size_t>(a) * stride]) ++a;
      if (a == len) continue;
      int b = len - 1;
      while (!g[base + static_cast<std::size_t>(b) * stride]) --b;
      // Samples a-1 .. b+1, the two ends background.
      const int n = b - a + 3;
      f[0] = 0;
      f[static_cast<std::size_t>(n) - 1] = 0;
      for (int q = a; q <= b; ++q) f[static_cast<std::size_t>(q - a + 1)] = g[base + static_cast<std::size_t>(q) * stride];
      envelope1d(f.data(), n, d.data(), v.data(), z.data());
      for (int q = a; q <= b; ++q)
        g[base + static_cast<std::size_t>(q) * stride] =
            static_cast<std::uint32_t>(d[static_cast<std::size_t>(q - a + 1)]);
    }
}

}  // namespace

std::vector<std::uint32_t> squaredDistanceTransform(const std::uint8_t* object, int w, int h,
                                                    int l) {
  const std::size_t sy = static_cast<std::size_t>(w), sz = sy * static_cast<std::size_t>(h);
  std::vector<std::uint32_t> g(sz * static_cast<std::size_t>(std::max(l, 0)), 0);
  if (g.empty()) return g;
  // Along x: the distance to the nearest background voxel of the row, by a
  // scan each way (outside the row is background), squared.
  for (std::size_t r = 0; r < static_cast<std::size_t>(h) * static_cast<std::size_t>(l); ++r) {
    const std::uint8_t* row = object + r * sy;
    std::uint32_t* out = g.data() + r * sy;
    std::uint32_t run = 0;
    for (int x = 0; x < w; ++x) out[x] = run = row[x] ? run + 1 : 0;
    run = 0;
    for (int x = w - 1; x >= 0; --x) {
      run = row[x] ? run + 1 : 0;
      const std::uint32_t dx = std::min(run, out[x]);
      out[x] = dx * dx;
    }
  }
  axisPass(g, h, sy, w, 1, l, sz);
  axisPass(g, l, sz, w, 1, h, sy);
  return g;
}

std::vector<std::uint32_t> squaredDistanceToBackground(const VoxelGrid& grid) {
  std::vector<std::uint32_t> out(grid.size(), 0);
  Eigen::Vector3i lo, hi;
  if (!grid.occupiedBounds(lo, hi)) return out;
  const Eigen::Vector3i box = hi - lo + Eigen::Vector3i::Ones();
  std::vector<std::uint8_t> obj(static_cast<std::size_t>(box.prod()));
  std::size_t k = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      const std::uint8_t* row = grid.data().data() + grid.index(lo.x(), y, z);
      for (int x = 0; x < box.x(); ++x) obj[k++] = row[x] ? 1 : 0;
    }
  const std::vector<std::uint32_t> d = squaredDistanceTransform(obj.data(), box.x(), box.y(), box.z());
  k = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      std::uint32_t* row = out.data() + grid.index(lo.x(), y, z);
      for (int x = 0; x < box.x(); ++x) row[x] = d[k++];
    }
  return out;
}

}  // namespace topopose
