/** \file cloud_io.h
 * \brief Point clouds from `.pcd` (every encoding PCL reads: ascii, binary,
 * binary_compressed; any point type with x, y, z) and `.ply`, as
 * pcl::PointCloud<pcl::PointXYZ>. An organized cloud keeps its width x height
 * and NaNs, and every cloud keeps its sensor viewpoint (PCD VIEWPOINT), so a
 * single sensor's frame can be carved like a depth image.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace topopose::io {

/** \brief Reads one cloud. InputError naming the file when it is missing,
 * corrupt, of an unknown extension, without x/y/z fields, or without points. */
pcl::PointCloud<pcl::PointXYZ> readCloud(const std::string& path);

/** \brief Several clouds of one frame (already in one world frame), merged.
 * One path: the cloud as read (organized kept). Several: an unorganized
 * cloud of their finite points, with the first file's viewpoint. */
pcl::PointCloud<pcl::PointXYZ> readClouds(const std::vector<std::string>& paths);

}  // namespace topopose::io
