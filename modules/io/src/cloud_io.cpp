#include "topopose/io/cloud_io.h"

#include "topopose/common/error.h"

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

// PCL's PCD reader trusts the header and reads past the end of a truncated
// binary file: check the sizes against the file before letting it read.
void checkPcdSizes(const std::string& path) {
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  pcl::PCDReader reader;
  if (reader.readHeader(path, header, origin, orientation, version, data_type, data_idx) < 0)
    throw InputError(path + ": corrupt PCD header");
  if (header.fields.empty() || data_idx == 0)
    throw InputError(path + ": not a PCD file (no FIELDS / DATA header)");
  if (data_type < 0 || data_type > 2) throw InputError(path + ": corrupt PCD header (DATA)");
  std::size_t point_step = 0;
  for (const auto& f : header.fields)
    point_step += static_cast<std::size_t>(pcl::getFieldSize(f.datatype)) * std::max(1u, f.count);
  const std::size_t expected = static_cast<std::size_t>(header.width) * header.height * point_step;
  const std::uintmax_t file_size = std::filesystem::file_size(path);
  if (data_type == 1 && file_size < data_idx + expected)
    throw InputError(path + ": corrupt PCD file (binary data shorter than its header says: " +
                     std::to_string(file_size - std::min<std::uintmax_t>(file_size, data_idx)) +
                     " bytes for " + std::to_string(expected) + ")");
  if (data_type == 2) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(data_idx);
    std::uint32_t sizes[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
    if (!in || file_size < data_idx + 8 + static_cast<std::uintmax_t>(sizes[0]) ||
        sizes[1] != expected)
      throw InputError(path + ": corrupt PCD file (compressed data does not match its header)");
  }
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
      if (ext == ".pcd") {
        checkPcdSizes(path);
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
