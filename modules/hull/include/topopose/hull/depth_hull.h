/** \file depth_hull.h
 * \brief DepthHullSource: the depth analogue of the visual hull
 * (ALGORITHMS.md section 1). A voxel is occupied iff, for every depth
 * camera, its centre projects onto a foreground pixel (a valid depth inside
 * `depth_range`) and lies behind the measured surface by at most the
 * thickness: d - s/2 <= z <= d + thickness, z the voxel's depth along the
 * optical axis, d the measured depth, s the voxel size (a voxel the surface
 * passes through counts as inside even when its centre is just in front).
 *
 * The volume is the rig's box, or `{auto: nearest, size: S}`: per frame a
 * cube of side S centred on the nearest compact foreground blob (see
 * autoVolume). An organized point cloud becomes a depth camera and a depth
 * map with depthFromOrganizedCloud, and is carved the same way.
 */
#pragma once

#include "topopose/common/voxel_grid.h"
#include "topopose/common/depth_rig.h"

#include <opencv2/core.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace topopose::hull {

/** \brief Hull stage for depth cameras: a solid volume carved from depth maps.
 *
 * A voxel is occupied when, for every depth camera, its centre projects
 * onto a foreground depth pixel and lies behind the measured surface by at
 * most a thickness: the depth analogue of the visual hull
 * (docs/ALGORITHMS.md section 1, "Voxel hull"; depth_rig.yaml: docs/FORMATS.md
 * section 2). Output: a VoxelGrid of the rig's volume, or of the auto cube
 * around the nearest foreground.
 *
 * Parameters (world units: metres):
 * - setDepthRig(): depth cameras (intrinsics, pose, depth scale) and volume; required.
 * - setGridSize(): N voxels along the volume's longest side (default 100).
 * - setThickness(): metres behind the surface still inside, for cameras
 *   whose rig entry gives none (default 0.3, a body; about 0.03-0.05 for a hand).
 * - setShapedThickness(): each pixel's thickness from the silhouette of its
 *   surface, capped by the thickness (default true).
 * - setFilterDepth(): filterDepth() on the depth images as they are set (default true).
 * - setThreads(): worker threads (default 1; 0 = all).
 *
 * \code
 * #include <topopose/hull/depth_hull.h>
 * #include <topopose/io/depth_rig_io.h>
 * #include <topopose/io/frame_io.h>
 *
 * topopose::hull::DepthHullSource src;
 * const topopose::DepthRig rig = topopose::io::readDepthRig("hand/depth_rig.yaml");
 * src.setDepthRig(rig);
 * src.setGridSize(64);
 * src.setThickness(0.04);  // a hand
 * // d00/000000.png ... (16-bit depth), read by io
 * src.setDepthImages(topopose::io::readDepthFrame(rig, 0));
 * topopose::VoxelGrid hull;
 * src.compute(hull);
 * \endcode
 */
class DepthHullSource {
 public:
  using Ptr = std::shared_ptr<DepthHullSource>;  ///< shared pointer, as PCL classes have
  using ConstPtr = std::shared_ptr<const DepthHullSource>;  ///< shared pointer to const

  /** \brief The depth cameras and the volume (fixed or auto). */
  void setDepthRig(const DepthRig& rig);
  const DepthRig& getDepthRig() const { return rig_; }  ///< the rig set by setDepthRig()
  /** \brief N, voxels along the longest side of the volume (default 100). */
  void setGridSize(int n);
  int getGridSize() const { return grid_size_; }  ///< N (see setGridSize())
  /** \brief Thickness for the cameras whose rig entry gives none (default
   * 0.3, a body; ~0.03-0.05 for a hand). World units. */
  void setThickness(double t);
  double getThickness() const { return thickness_; }  ///< see setThickness()
  /** \brief Each pixel's thickness from the silhouette of its surface,
   * capped by the thickness (default true); false: the thickness everywhere. */
  void setShapedThickness(bool on) { shaped_ = on; }
  bool getShapedThickness() const { return shaped_; }  ///< see setShapedThickness()
  /** \brief Filter the depth images (filterDepth) as they are set (default true). */
  void setFilterDepth(bool on) { filter_ = on; }
  bool getFilterDepth() const { return filter_; }  ///< see setFilterDepth()
  /** \brief Worker threads (default 1; 0 = one per hardware thread). */
  void setThreads(int n) { threads_ = n; }
  int getThreads() const { return threads_; }  ///< see setThreads()

  /** \brief Raw 16-bit depth frames (CV_16U), one per camera, in rig order;
   * InputError when the count or a size disagrees with the rig. */
  void setDepthImages(const std::vector<cv::Mat>& raw);
  /** \brief Depth maps in world units along the optical axis (CV_32F; 0 or
   * NaN = no return), one per camera. */
  void setDepthMaps(const std::vector<cv::Mat>& depth);

  /** \brief The box of the current frame (the rig's box, or the auto cube
   * of the current depth maps). InputError when auto finds no foreground. */
  std::pair<Eigen::Vector3d, Eigen::Vector3d> volume() const;
  /** \brief The empty grid of the current frame's volume. */
  VoxelGrid emptyGrid() const;
  /** \brief The hull of the current frame; std::logic_error without a rig
   * or depth images (a misuse), InputError when an auto volume finds no
   * foreground. */
  void compute(VoxelGrid& output);
  /** \brief The hull as voxel centres. */
  void compute(pcl::PointCloud<pcl::PointXYZ>& output);

  const std::string& getClassName() const { return class_name_; }  ///< "DepthHullSource", for messages

 private:
  DepthRig rig_;
  bool has_rig_ = false;
  int grid_size_ = 100;
  double thickness_ = 0.3;
  int threads_ = 1;
  bool shaped_ = true;
  bool filter_ = true;
  std::vector<cv::Mat> depth_;  ///< CV_32F, world units, 0 = invalid (range applied)
  mutable std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> volume_cache_;
  std::string class_name_ = "DepthHullSource";
};

/** \brief `{auto: nearest, size}`: the cube of side `size` (world, axis
 * aligned) centred on the nearest compact foreground blob of the depth maps:
 * the foreground is split into depth-continuous blobs (neighbour depths
 * within 2 cm or 3%), blobs under 0.1% of the image are ignored, and from
 * the blob nearest the sensor (its 2nd-percentile depth) the centre is found
 * by box mean-shift from its nearest points. Nothing when no blob is found. */
std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> autoVolume(
    const DepthRig& rig, const std::vector<cv::Mat>& depth, double size);

/** \brief A depth map (CV_32F, 0 = no return) cleaned as a sensor's needs:
 * a pixel with no return among at least 5 measured neighbours of one
 * surface gets their median (a hole); each measured pixel becomes the
 * median of itself and its 8-neighbours on its surface; a pixel with fewer
 * than 2 such neighbours (a flying pixel between two surfaces, or a lone
 * one) is dropped. Two depths are on one surface when they differ by at
 * most 2 cm or 3% of the nearer. */
cv::Mat filterDepth(const cv::Mat& depth);

/** \brief Each measured pixel's thickness (CV_32F, world units), from the
 * silhouette of its surface (measured pixels, cut along depth edges): a
 * pixel e pixels from its edge, in a limb whose largest inscribed disc
 * through it has radius R, gets the chord 2 sqrt(2Re - e^2) of a round limb
 * of that radius, converted at its depth (x depth / focal length), at most
 * `cap`. Exact for a cylinder seen side on; a limb seen from the front is
 * about as thick as it is wide. */
cv::Mat shapedThickness(const cv::Mat& depth, const Camera& cam, double cap);

/** \brief An organized cloud (width x height > 1, NaNs for no return, sensor
 * pose from its sensor_origin_ / sensor_orientation_) as a pinhole depth
 * camera (intrinsics fitted to the points) and a CV_32F depth map. Returns
 * false when the cloud is not organized or does not fit a pinhole (then it
 * should be voxelised as an unorganized cloud). */
bool depthFromOrganizedCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, DepthCamera& camera,
                             cv::Mat& depth);

}  // namespace topopose::hull
