#include "topopose/hull/postprocess.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace topopose::hull {

namespace {

// 1D max (dilate) or min (erode) filter of radius k along one axis, outside
// the grid counting as empty. Separable: a cube is the product of 1D segments.
void filterAxis(VoxelGrid& grid, int axis, int k, bool dilation) {
  const Eigen::Vector3i d = grid.dims();
  const int n = d[axis];
  const std::size_t stride =
      axis == 0 ? 1 : axis == 1 ? static_cast<std::size_t>(d.x())
                                : static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(d.y());
  const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
  std::vector<std::uint8_t> line(static_cast<std::size_t>(n));
  std::vector<int> prefix(static_cast<std::size_t>(n) + 1);
  auto& data = grid.data();
  for (int j = 0; j < d[a2]; ++j)
    for (int i = 0; i < d[a1]; ++i) {
      Eigen::Vector3i start(0, 0, 0);
      start[a1] = i;
      start[a2] = j;
      const std::size_t base = grid.index(start);
      prefix[0] = 0;
      for (int t = 0; t < n; ++t) {
        line[static_cast<std::size_t>(t)] = data[base + stride * static_cast<std::size_t>(t)] ? 1 : 0;
        prefix[static_cast<std::size_t>(t) + 1] = prefix[static_cast<std::size_t>(t)] + line[static_cast<std::size_t>(t)];
      }
      for (int t = 0; t < n; ++t) {
        const int lo = std::max(0, t - k), hi = std::min(n - 1, t + k);
        const int ones = prefix[static_cast<std::size_t>(hi) + 1] - prefix[static_cast<std::size_t>(lo)];
        bool v;
        if (dilation)
          v = ones > 0;
        else
          v = ones == 2 * k + 1;  // a window reaching outside the grid has fewer
        data[base + stride * static_cast<std::size_t>(t)] = v ? 1 : 0;
      }
    }
}

std::size_t closeWhole(VoxelGrid& grid, int k);
std::pair<std::size_t, std::size_t> keepLargestWhole(VoxelGrid& grid);
std::pair<std::size_t, std::size_t> fillWhole(VoxelGrid& grid);

// The part [lo, hi] of a grid (same lattice), and its way back.
VoxelGrid extract(const VoxelGrid& g, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  VoxelGrid sub(hi - lo + Eigen::Vector3i::Ones(), g.toWorld(lo), g.voxelSize());
  for (int z = 0; z < sub.nz(); ++z)
    for (int y = 0; y < sub.ny(); ++y) {
      const std::uint8_t* src = g.data().data() + g.index(lo.x(), lo.y() + y, lo.z() + z);
      std::copy(src, src + sub.nx(), sub.data().data() + sub.index(0, y, z));
    }
  return sub;
}

void paste(VoxelGrid& g, const VoxelGrid& sub, const Eigen::Vector3i& lo) {
  for (int z = 0; z < sub.nz(); ++z)
    for (int y = 0; y < sub.ny(); ++y) {
      const std::uint8_t* src = sub.data().data() + sub.index(0, y, z);
      std::copy(src, src + sub.nx(), g.data().data() + g.index(lo.x(), lo.y() + y, lo.z() + z));
    }
}

// Runs `op` on the part of the grid around its object (the bounding box
// grown by `margin`, clipped): everything outside is empty and stays so for
// the operations here, which then cost the object's size, not the grid's.
template <typename Op>
auto onObjectBox(VoxelGrid& g, int margin, Op op) -> decltype(op(g)) {
  Eigen::Vector3i lo, hi;
  if (!g.occupiedBounds(lo, hi)) return op(g);
  lo = (lo - Eigen::Vector3i::Constant(margin)).cwiseMax(Eigen::Vector3i::Zero());
  hi = (hi + Eigen::Vector3i::Constant(margin)).cwiseMin(g.dims() - Eigen::Vector3i::Ones());
  if (lo == Eigen::Vector3i::Zero() && hi == g.dims() - Eigen::Vector3i::Ones()) return op(g);
  VoxelGrid sub = extract(g, lo, hi);
  auto result = op(sub);
  paste(g, sub, lo);
  return result;
}

}  // namespace

void dilate(VoxelGrid& grid, int k) {
  if (k <= 0) return;
  for (int a = 0; a < 3; ++a) filterAxis(grid, a, k, true);
}

void erode(VoxelGrid& grid, int k) {
  if (k <= 0) return;
  for (int a = 0; a < 3; ++a) filterAxis(grid, a, k, false);
}

std::size_t closeHull(VoxelGrid& grid, int k) {
  if (k <= 0 || grid.size() == 0) return 0;
  // A closing stays inside the object's bounding box.
  return onObjectBox(grid, 1, [k](VoxelGrid& g) { return closeWhole(g, k); });
}

namespace {
std::size_t closeWhole(VoxelGrid& grid, int k) {
  const std::size_t before = grid.count();
  VoxelGrid work(grid.dims() + Eigen::Vector3i::Constant(2 * k), grid.origin(), grid.voxelSize());
  paste(work, grid, Eigen::Vector3i::Constant(k));
  dilate(work, k);
  erode(work, k);
  for (int z = 0; z < grid.nz(); ++z)
    for (int y = 0; y < grid.ny(); ++y)
      for (int x = 0; x < grid.nx(); ++x) grid.set(x, y, z, work.at(x + k, y + k, z + k) ? 1 : 0);
  return grid.count() - before;
}
}  // namespace

std::size_t closeAndFill(VoxelGrid& grid, int k) {
  if (grid.size() == 0) return 0;
  const std::size_t before = grid.count();
  if (k <= 0) {
    fillCavities(grid);
    return grid.count() - before;
  }
  VoxelGrid work(grid.dims() + Eigen::Vector3i::Constant(2 * k + 2), grid.origin(),
                 grid.voxelSize());
  paste(work, grid, Eigen::Vector3i::Constant(k + 1));
  dilate(work, k);
  fillCavities(work);
  erode(work, k);
  for (int z = 0; z < grid.nz(); ++z)
    for (int y = 0; y < grid.ny(); ++y)
      for (int x = 0; x < grid.nx(); ++x)
        if (work.at(x + k + 1, y + k + 1, z + k + 1)) grid.set(x, y, z, 1);
  return grid.count() - before;
}

std::pair<std::size_t, std::size_t> keepLargestComponent(VoxelGrid& grid) {
  return onObjectBox(grid, 0, [](VoxelGrid& g) { return keepLargestWhole(g); });
}

namespace {
std::pair<std::size_t, std::size_t> keepLargestWhole(VoxelGrid& grid) {
  std::vector<int> labels;
  std::vector<std::size_t> sizes;
  const int n = label26(grid, labels, sizes);
  if (n <= 1) return {0, 0};
  const int best = largestLabel(sizes);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (labels[i] && labels[i] != best) {
      grid[i] = 0;
      ++dropped;
    }
  return {static_cast<std::size_t>(n - 1), dropped};
}
}  // namespace

std::pair<std::size_t, std::size_t> fillCavities(VoxelGrid& grid) {
  // Background outside the bounding box (grown by one) is connected to the
  // grid border, so the flood can start at the border of that box.
  return onObjectBox(grid, 1, [](VoxelGrid& g) { return fillWhole(g); });
}

namespace {
std::pair<std::size_t, std::size_t> fillWhole(VoxelGrid& grid) {
  // 0 = background not yet reached, 1 = object, 2 = background reached from outside.
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  std::vector<std::uint8_t> state(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) state[i] = grid[i] ? 1 : 0;
  std::vector<std::size_t> stack;
  auto push = [&](int x, int y, int z) {
    const std::size_t j = grid.index(x, y, z);
    if (state[j] == 0) {
      state[j] = 2;
      stack.push_back(j);
    }
  };
  auto flood = [&](std::uint8_t mark) {
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const Eigen::Vector3i c = grid.coords(i);
      const int nb[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
      for (const auto& o : nb) {
        const int x = c.x() + o[0], y = c.y() + o[1], z = c.z() + o[2];
        if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) continue;
        const std::size_t j = grid.index(x, y, z);
        if (state[j] == 0) {
          state[j] = mark;
          stack.push_back(j);
        }
      }
    }
  };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (x == 0 || y == 0 || z == 0 || x == nx - 1 || y == ny - 1 || z == nz - 1) push(x, y, z);
  flood(2);
  std::size_t pockets = 0, voxels = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (state[i] != 0) continue;
    ++pockets;
    state[i] = 3;
    stack.push_back(i);
    flood(3);
  }
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (state[i] == 3) {
      grid[i] = 1;
      ++voxels;
    }
  return {pockets, voxels};
}
}  // namespace

HullReport postprocessHull(VoxelGrid& grid, const PostprocessOptions& options) {
  HullReport report;
  if (options.closing > 0) report.closing_voxels = closeHull(grid, options.closing);
  if (options.keep_largest) {
    const auto [components, voxels] = keepLargestComponent(grid);
    report.dropped_components = components;
    report.dropped_voxels = voxels;
  }
  if (options.fill_cavities) {
    const auto [pockets, voxels] = fillCavities(grid);
    report.cavities_filled = pockets;
    report.cavity_voxels = voxels;
  }
  report.empty = grid.empty();
  report.touches_border = !report.empty && grid.touchesBorder();
  if (options.incomplete && report.touches_border) {
    report.anchors = borderAnchors(grid);
    for (auto& a : report.anchors) a += Eigen::Vector3i::Constant(std::max(0, options.pad));
  }
  if (options.pad > 0) {
    // VoxelGrid::padded, row by row.
    const int k = options.pad;
    VoxelGrid out(grid.dims() + Eigen::Vector3i::Constant(2 * k),
                  grid.origin() - Eigen::Vector3d::Constant(k * grid.voxelSize()), grid.voxelSize());
    paste(out, grid, Eigen::Vector3i::Constant(k));
    grid = std::move(out);
  }
  return report;
}

}  // namespace topopose::hull
