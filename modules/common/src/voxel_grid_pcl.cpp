#include "topopose/common/voxel_grid_pcl.h"

#include "topopose/common/error.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace topopose {

void toPointCloud(const VoxelGrid& grid, pcl::PointCloud<pcl::PointXYZ>& cloud) {
  cloud.clear();
  cloud.reserve(grid.count());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!grid[i]) continue;
    const Eigen::Vector3d p = grid.toWorld(i);
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z())));
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
}

pcl::PointCloud<pcl::PointXYZ> toPointCloud(const VoxelGrid& grid) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  toPointCloud(grid, cloud);
  return cloud;
}

VoxelGrid fromPointCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, double voxel_size,
                         const std::optional<Eigen::Vector3d>& origin, int pad,
                         double max_voxels) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    std::ostringstream msg;
    msg << "voxel size must be a positive number, got " << voxel_size;
    throw InputError(msg.str());
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  bool any = false;
  for (const auto& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    lo = lo.cwiseMin(p.getVector3fMap().cast<double>());
    any = true;
  }
  if (!any) throw InputError("the point cloud has no finite point");
  const Eigen::Vector3d o = origin ? *origin : lo;
  // Snap every point to the lattice and find the index range.
  std::vector<Eigen::Vector3i> idx;
  idx.reserve(cloud.size());
  Eigen::Vector3i imin = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i imax = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (const auto& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3d q = (p.getVector3fMap().cast<double>() - o) / voxel_size;
    if (q.cwiseAbs().maxCoeff() > 1e8) throw InputError("the point cloud is too large for the voxel size");
    const Eigen::Vector3i v(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())),
                            static_cast<int>(std::lround(q.z())));
    imin = imin.cwiseMin(v);
    imax = imax.cwiseMax(v);
    idx.push_back(v);
  }
  const Eigen::Vector3i dims = imax - imin + Eigen::Vector3i::Constant(1 + 2 * pad);
  if (static_cast<double>(dims.x()) * dims.y() * dims.z() > max_voxels) {
    std::ostringstream msg;
    msg << "the point cloud spans " << dims.x() << " x " << dims.y() << " x " << dims.z()
        << " voxels of size " << voxel_size << ", more than the " << std::fixed
        << std::setprecision(0) << max_voxels
        << " allowed (a wrong voxel size, or points far from the others)";
    throw InputError(msg.str());
  }
  const Eigen::Vector3i start = imin - Eigen::Vector3i::Constant(pad);
  VoxelGrid grid(dims, o + voxel_size * start.cast<double>(), voxel_size);
  for (const auto& v : idx) grid.set(v - start, 1);
  return grid;
}

}  // namespace topopose
