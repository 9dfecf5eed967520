#include "topopose/common/border_anchors.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace topopose {

std::vector<Eigen::Vector3i> borderAnchors(const VoxelGrid& grid) {
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  auto onBorder = [&](int x, int y, int z) {
    return x == 0 || y == 0 || z == 0 || x == nx - 1 || y == ny - 1 || z == nz - 1;
  };
  std::vector<std::uint8_t> seen(grid.size(), 0);
  std::vector<Eigen::Vector3i> anchors;
  std::vector<std::size_t> stack, members;
  for (std::size_t seed = 0; seed < grid.size(); ++seed) {
    if (!grid[seed] || seen[seed]) continue;
    const Eigen::Vector3i s = grid.coords(seed);
    if (!onBorder(s.x(), s.y(), s.z())) continue;
    members.clear();
    seen[seed] = 1;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const Eigen::Vector3i c = grid.coords(i);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = c.x() + dx, y = c.y() + dy, z = c.z() + dz;
            if (!grid.contains(x, y, z) || !onBorder(x, y, z)) continue;
            const std::size_t j = grid.index(x, y, z);
            if (grid[j] && !seen[j]) {
              seen[j] = 1;
              stack.push_back(j);
            }
          }
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t i : members) centroid += grid.coords(i).cast<double>();
    centroid /= static_cast<double>(members.size());
    std::sort(members.begin(), members.end());
    std::size_t best = members.front();
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i : members) {
      const double dd = (grid.coords(i).cast<double>() - centroid).squaredNorm();
      if (dd < best_d) {
        best_d = dd;
        best = i;
      }
    }
    anchors.push_back(grid.coords(best));
  }
  std::sort(anchors.begin(), anchors.end(), [&](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return grid.index(a) < grid.index(b);
  });
  return anchors;
}

}  // namespace topopose
