#include "topopose/common/components.h"

#include <Eigen/Core>

namespace topopose {

int label26(const VoxelGrid& grid, std::vector<int>& labels, std::vector<std::size_t>& sizes) {
  labels.assign(grid.size(), 0);
  sizes.assign(1, 0);
  int n = 0;
  std::vector<std::size_t> stack;
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  for (std::size_t seed = 0; seed < grid.size(); ++seed) {
    if (!grid[seed] || labels[seed]) continue;
    ++n;
    std::size_t count = 0;
    labels[seed] = n;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++count;
      const Eigen::Vector3i c = grid.coords(i);
      for (int dz = -1; dz <= 1; ++dz) {
        const int z = c.z() + dz;
        if (z < 0 || z >= nz) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y = c.y() + dy;
          if (y < 0 || y >= ny) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = c.x() + dx;
            if (x < 0 || x >= nx) continue;
            const std::size_t j = grid.index(x, y, z);
            if (grid[j] && !labels[j]) {
              labels[j] = n;
              stack.push_back(j);
            }
          }
        }
      }
    }
    sizes.push_back(count);
  }
  return n;
}

int largestLabel(const std::vector<std::size_t>& sizes) {
  int best = 0;
  for (std::size_t l = 1; l < sizes.size(); ++l)
    if (best == 0 || sizes[l] > sizes[static_cast<std::size_t>(best)]) best = static_cast<int>(l);
  return best;
}

}  // namespace topopose
