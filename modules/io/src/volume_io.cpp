#include "topopose/io/volume_io.h"

#include "topopose/common/error.h"
#include "topopose/common/voxel_grid_pcl.h"
#include "topopose/io/files.h"
#include "topopose/io/size_checks.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <filesystem>

namespace topopose::io {

void writeVolume(const VoxelGrid& grid, const std::string& path, bool ascii) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  toPointCloud(grid, cloud);
  writeAtomicWith(path, [&](const std::string& tmp) {
    pcl::PCDWriter writer;
    // PCL refuses to write an empty cloud in binary; an empty volume is valid.
    const int rc = cloud.empty() || ascii ? writer.writeASCII(tmp, cloud, 8)
                                          : writer.writeBinary(tmp, cloud);
    if (rc != 0) throw InputError(path + ": cannot write the PCD file");
  });
}

VoxelGrid readVolume(const std::string& path, double voxel_size,
                     const std::optional<Eigen::Vector3d>& origin, int pad) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const std::string ext = std::filesystem::path(path).extension().string();
  int rc = -1;
  checkCloudSizes(path);  // before PCL allocates what the header declares
  try {
    if (ext == ".ply" || ext == ".PLY") {
      pcl::PLYReader reader;
      rc = reader.read(path, cloud);
    } else {
      pcl::PCDReader reader;
      rc = reader.read(path, cloud);
    }
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read the point cloud (" + e.what() + ")");
  }
  if (rc < 0) throw InputError(path + ": cannot read the point cloud (corrupt or not PCD/PLY)");
  try {
    return fromPointCloud(cloud, voxel_size, origin, pad);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace topopose::io
