/** \file topology_check.h
 * \brief Independent topology routines for the thinning tests, written
 * apart from the module's code: components by BFS, the Euler characteristic
 * of the cubical complex, T26/T6b by BFS on the 3x3x3 cube, ends and
 * junction clusters of a curve skeleton.
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <ostream>
#include <vector>

namespace topopose::test {

// --- the 3x3x3 cube, point k = x + 3y + 9z with (x, y, z) in {0,1,2}^3 ---
inline int cubeX(int k) { return k % 3; }
inline int cubeY(int k) { return (k / 3) % 3; }
inline int cubeZ(int k) { return k / 9; }
inline int nonCentral(int k) { return (cubeX(k) != 1) + (cubeY(k) != 1) + (cubeZ(k) != 1); }

/** Labels the points `in` of the cube by components (26- or 6-adjacency);
 * returns the label per point (-1 when not in) and the count. */
inline std::array<int, 27> cubeLabels(const std::array<bool, 27>& in, bool adj26, int& count) {
  std::array<int, 27> lab;
  lab.fill(-1);
  count = 0;
  for (int s = 0; s < 27; ++s) {
    if (!in[s] || lab[s] >= 0) continue;
    std::array<int, 27> queue{};
    int head = 0, tail = 0;
    queue[tail++] = s;
    lab[s] = count;
    while (head < tail) {
      const int p = queue[head++];
      for (int q = 0; q < 27; ++q) {
        if (!in[q] || lab[q] >= 0) continue;
        const int dx = std::abs(cubeX(p) - cubeX(q)), dy = std::abs(cubeY(p) - cubeY(q)),
                  dz = std::abs(cubeZ(p) - cubeZ(q));
        if (adj26 ? std::max({dx, dy, dz}) == 1 : dx + dy + dz == 1) {
          lab[q] = count;
          queue[tail++] = q;
        }
      }
    }
    ++count;
  }
  return lab;
}

/** The cube around (x, y, z) of a grid (outside: empty), centre cleared. */
inline std::array<bool, 27> cubeOf(const VoxelGrid& g, int x, int y, int z) {
  std::array<bool, 27> c{};
  for (int k = 0; k < 27; ++k)
    if (k != 13) c[k] = g.get(x + cubeX(k) - 1, y + cubeY(k) - 1, z + cubeZ(k) - 1) != 0;
  return c;
}

inline int bfsT26(const std::array<bool, 27>& cube) {
  int n = 0;
  cubeLabels(cube, true, n);
  return n;
}

inline int bfsT6b(const std::array<bool, 27>& cube) {
  std::array<bool, 27> bg{};
  for (int k = 0; k < 27; ++k) bg[k] = k != 13 && nonCentral(k) <= 2 && !cube[k];
  int n = 0;
  const auto lab = cubeLabels(bg, false, n);
  std::array<bool, 27> seen{};
  int touching = 0;
  for (int k = 0; k < 27; ++k)
    if (nonCentral(k) == 1 && lab[k] >= 0 && !seen[lab[k]]) {
      seen[lab[k]] = true;
      ++touching;
    }
  return touching;
}

inline bool bfsSimple(const VoxelGrid& g, int x, int y, int z) {
  const auto c = cubeOf(g, x, y, z);
  return bfsT26(c) == 1 && bfsT6b(c) == 1;
}

// --- whole volumes ---

/** Number of 26-components of the occupied voxels. */
inline int objectComponents(const VoxelGrid& g) {
  std::vector<int> lab(g.size(), -1);
  int n = 0;
  std::vector<Eigen::Vector3i> stack;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!g[i] || lab[i] >= 0) continue;
    lab[i] = n;
    stack.assign(1, g.coords(i));
    while (!stack.empty()) {
      const Eigen::Vector3i p = stack.back();
      stack.pop_back();
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i q = p + Eigen::Vector3i(dx, dy, dz);
            if (!g.contains(q) || !g.at(q) || lab[g.index(q)] >= 0) continue;
            lab[g.index(q)] = n;
            stack.push_back(q);
          }
    }
    ++n;
  }
  return n;
}

/** Number of 6-components of the background, the outside of the grid
 * included (it joins every empty voxel of the border). */
inline int backgroundComponents(const VoxelGrid& g) {
  const VoxelGrid p = g.padded(1);
  std::vector<char> seen(p.size(), 0);
  int n = 0;
  std::vector<Eigen::Vector3i> stack;
  const Eigen::Vector3i face[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] || seen[i]) continue;
    seen[i] = 1;
    stack.assign(1, p.coords(i));
    while (!stack.empty()) {
      const Eigen::Vector3i a = stack.back();
      stack.pop_back();
      for (const auto& f : face) {
        const Eigen::Vector3i q = a + f;
        if (!p.contains(q) || p.at(q) || seen[p.index(q)]) continue;
        seen[p.index(q)] = 1;
        stack.push_back(q);
      }
    }
    ++n;
  }
  return n;
}

/** Euler characteristic of the union of the closed unit cubes of the
 * occupied voxels: vertices - edges + faces - cubes, counted on the doubled
 * lattice (a cell's dimension is its number of odd coordinates). */
inline long eulerCharacteristic(const VoxelGrid& g) {
  const long W = 2L * g.nx() + 1, H = 2L * g.ny() + 1, L = 2L * g.nz() + 1;
  std::vector<char> cell(static_cast<std::size_t>(W * H * L), 0);
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        if (!g.at(x, y, z)) continue;
        for (int k = 0; k <= 2; ++k)
          for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i)
              cell[static_cast<std::size_t>((2L * x + i) + W * ((2L * y + j) + H * (2L * z + k)))] = 1;
      }
  long chi = 0;
  for (long z = 0; z < L; ++z)
    for (long y = 0; y < H; ++y)
      for (long x = 0; x < W; ++x) {
        if (!cell[static_cast<std::size_t>(x + W * (y + H * z))]) continue;
        const int dim = static_cast<int>((x & 1) + (y & 1) + (z & 1));
        chi += (dim % 2 == 0) ? 1 : -1;
      }
  return chi;
}

struct Topology {
  int components = 0;
  int background = 0;
  long euler = 0;
  bool operator==(const Topology& o) const {
    return components == o.components && background == o.background && euler == o.euler;
  }
};

inline Topology topologyOf(const VoxelGrid& g) {
  return {objectComponents(g), backgroundComponents(g), eulerCharacteristic(g)};
}

inline std::ostream& operator<<(std::ostream& os, const Topology& t) {
  return os << "{components " << t.components << ", background " << t.background << ", euler "
            << t.euler << "}";
}

/** Number of 26-neighbours of (x, y, z) that are occupied. */
inline int neighbours26(const VoxelGrid& g, int x, int y, int z) {
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx || dy || dz) && g.get(x + dx, y + dy, z + dz)) ++n;
  return n;
}

/** Ending points (1 neighbour) and 26-connected clusters of intersection
 * points (more than 2 neighbours) of a skeleton. */
struct CurveCounts {
  int ends = 0;
  int junctions = 0;
  int isolated = 0;  // voxels with no neighbour
};

inline CurveCounts curveCounts(const VoxelGrid& g) {
  CurveCounts c;
  VoxelGrid inter(g.dims(), g.origin(), g.voxelSize());
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        if (!g.at(x, y, z)) continue;
        const int n = neighbours26(g, x, y, z);
        if (n == 0) ++c.isolated;
        if (n == 1) ++c.ends;
        if (n > 2) inter.set(x, y, z, 1);
      }
  c.junctions = objectComponents(inter);
  return c;
}

/** True when some 2x2 square of occupied voxels lies in an axis plane. */
inline bool hasSquare(const VoxelGrid& g) {
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        if (!g.at(x, y, z)) continue;
        if (g.get(x + 1, y, z) && g.get(x, y + 1, z) && g.get(x + 1, y + 1, z)) return true;
        if (g.get(x + 1, y, z) && g.get(x, y, z + 1) && g.get(x + 1, y, z + 1)) return true;
        if (g.get(x, y + 1, z) && g.get(x, y, z + 1) && g.get(x, y + 1, z + 1)) return true;
      }
  return false;
}

}  // namespace topopose::test
