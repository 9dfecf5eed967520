/** \file cloud_voxelizer.h
 * \brief CloudVoxelizer: a point cloud (one frame; several files already
 * merged) to a solid volume (ALGORITHMS.md section 1). An unorganized cloud
 * (a merged scan, sparse samples of a surface) is voxelised, closed with a
 * radius that bridges the gaps between samples, and its inside filled; an
 * organized cloud (one sensor, width x height, NaNs) is carved like a depth
 * image from its VIEWPOINT (DepthHullSource). NaNs are dropped; an optional
 * crop box limits the points and is then the volume. Optionally the large
 * planes of a room (floor, walls, ceiling: each at least 5% of the
 * points, found by RANSAC within a voxel) are dropped first, so that they
 * do not join the subjects standing in it.
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace topopose::hull {

class CloudVoxelizer {
 public:
  using Ptr = std::shared_ptr<CloudVoxelizer>;
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;

  void setInputCloud(const Cloud::ConstPtr& cloud) { input_ = cloud; }
  /** \brief N, voxels along the longest side of the box (default 100). */
  void setGridSize(int n);
  /** \brief Only points inside [min, max]; the box is then the volume. */
  void setCropBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max);
  void clearCropBox() { crop_.reset(); }
  /** \brief Closing radius in voxels; -1 (default) = automatic, from the
   * spacing of the samples (at least 1). */
  void setClosing(int k) { closing_ = k; }
  /** \brief Fill the inside of the closed surface (default true). */
  void setFillInside(bool on) { fill_ = on; }
  /** \brief Carve an organized cloud as a depth image (default true). */
  void setOrganizedAsDepth(bool on) { organized_as_depth_ = on; }
  /** \brief Thickness behind the surface for organized clouds (default 0.3). */
  void setThickness(double t) { thickness_ = t; }
  /** \brief Drop the room's large planes before voxelising (default false). */
  void setDropPlanes(bool on) { drop_planes_ = on; }
  bool getDropPlanes() const { return drop_planes_; }

  /** \brief The closing radius used by the last compute (voxels). */
  int usedClosing() const { return used_closing_; }
  /** \brief True when the last compute carved the cloud as a depth image. */
  bool usedDepthCarving() const { return used_depth_; }
  /** \brief The planes and their points the last compute dropped. */
  int droppedPlanes() const { return dropped_planes_; }
  std::size_t droppedPlanePoints() const { return dropped_plane_points_; }

  /** \brief The solid volume. InputError when no finite point (in the box). */
  void compute(VoxelGrid& output);
  void compute(Cloud& output);

  const std::string& getClassName() const { return class_name_; }

 private:
  Cloud::ConstPtr input_;
  int grid_size_ = 100;
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> crop_;
  int closing_ = -1;
  bool fill_ = true;
  bool organized_as_depth_ = true;
  double thickness_ = 0.3;
  bool drop_planes_ = false;
  int used_closing_ = 0;
  bool used_depth_ = false;
  int dropped_planes_ = 0;
  std::size_t dropped_plane_points_ = 0;
  std::string class_name_ = "CloudVoxelizer";
};

/** \brief Which points lie on a large plane: RANSAC plane fits (PCL's,
 * deterministic), each kept while it holds at least `min_share` of the
 * points within `distance`, at most `max_planes` of them; returns the
 * number of planes found. */
int markLargePlanes(const pcl::PointCloud<pcl::PointXYZ>& cloud, double distance,
                    std::vector<char>& on_plane, double min_share = 0.05, int max_planes = 6);

/** \brief Median distance from a point to its nearest neighbour (over at
 * most `samples` points, evenly chosen); 0 with fewer than 2 points. */
double medianSpacing(const pcl::PointCloud<pcl::PointXYZ>& cloud, std::size_t samples = 2000);

}  // namespace topopose::hull
