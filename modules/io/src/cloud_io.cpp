#include "topopose/io/cloud_io.h"

#include "topopose/common/error.h"
#include "topopose/io/size_checks.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace topopose::io {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// PCL prints its own diagnostics on stderr; ours name the file instead.
struct QuietPcl {
  pcl::console::VERBOSITY_LEVEL old = pcl::console::getVerbosityLevel();
  QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(old); }
};

bool hasField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  return std::any_of(blob.fields.begin(), blob.fields.end(),
                     [&](const pcl::PCLPointField& f) { return f.name == name; });
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> readCloud(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such point cloud file");
  if (!std::ifstream(path).good()) throw InputError(path + ": cannot open for reading");
  const std::string ext = lowerExtension(path);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int rc = -1;
  {
    QuietPcl quiet;
    try {
      // PCL's readers trust the header: a few bytes declaring billions of
      // points make them allocate gigabytes, or read past the file's end.
      checkCloudSizes(path);
      if (ext == ".pcd") {
        pcl::PCDReader reader;
        int version = 0;
        rc = reader.read(path, blob, origin, orientation, version);
      } else if (ext == ".ply") {
        pcl::PLYReader reader;
        int version = 0;
        rc = reader.read(path, blob, origin, orientation, version);
      } else {
        throw InputError(path + ": unknown point cloud extension \"" + ext +
                         "\" (expected .pcd or .ply)");
      }
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(path + ": corrupt point cloud (" + e.what() + ")");
    }
  }
  if (rc < 0) throw InputError(path + ": corrupt or unreadable " + ext.substr(1) + " file");
  if (!hasField(blob, "x") || !hasField(blob, "y") || !hasField(blob, "z"))
    throw InputError(path + ": the point cloud has no x, y, z fields");
  const std::size_t expected =
      static_cast<std::size_t>(blob.width) * blob.height * blob.point_step;
  if (blob.data.size() < expected)
    throw InputError(path + ": corrupt point cloud (data shorter than its header says)");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  if (cloud.empty()) throw InputError(path + ": the point cloud has no points");
  cloud.sensor_origin_ = origin;
  cloud.sensor_orientation_ = orientation;
  return cloud;
}

pcl::PointCloud<pcl::PointXYZ> readClouds(const std::vector<std::string>& paths) {
  if (paths.empty()) throw InputError("no point cloud file given");
  if (paths.size() == 1) return readCloud(paths.front());
  pcl::PointCloud<pcl::PointXYZ> merged;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const pcl::PointCloud<pcl::PointXYZ> c = readCloud(paths[i]);
    if (i == 0) {
      merged.sensor_origin_ = c.sensor_origin_;
      merged.sensor_orientation_ = c.sensor_orientation_;
    }
    for (const auto& p : c.points)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) merged.push_back(p);
  }
  if (merged.empty()) throw InputError(paths.front() + " ...: no finite point in the clouds");
  merged.width = static_cast<std::uint32_t>(merged.size());
  merged.height = 1;
  merged.is_dense = true;
  return merged;
}

}  // namespace topopose::io
