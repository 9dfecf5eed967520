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

/** \brief Hull stage for point clouds: one frame's points to a solid volume.
 *
 * An unorganized cloud is voxelised at N voxels along its box's longest
 * side, closed with a radius that bridges the spacing of its samples and
 * filled inside; an organized cloud (one sensor) is carved as a depth image
 * from its VIEWPOINT, as DepthHullSource does (docs/ALGORITHMS.md section 1;
 * `run --cloud` and PCD/PLY input: docs/FORMATS.md section 6).
 *
 * Parameters (world units: the cloud's, metres for sensors):
 * - setInputCloud(): the points (NaNs dropped); required.
 * - setGridSize(): N voxels along the longest side of the box (default 100).
 * - setCropBox(): keep the points in [min, max], which is then the volume (default: none).
 * - setClosing(): closing radius in voxels (default -1: from the sample spacing, at least 1).
 * - setFillInside(): fill the closed surface (default true).
 * - setOrganizedAsDepth(): carve organized clouds as depth (default true).
 * - setThickness(): metres behind the surface for organized clouds (default 0.3).
 * - setShapedThickness(): per-pixel thickness from the silhouette (default true).
 * - setDropPlanes(): drop floor, walls and ceiling first (default false).
 * - setFocusOnSubject(): re-voxelise the largest uncut shape at the full grid (default false).
 *
 * \code
 * #include <pcl/io/pcd_io.h>
 * #include <topopose/hull/cloud_voxelizer.h>
 *
 * pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
 * pcl::io::loadPCDFile("scan.pcd", *cloud);
 * topopose::hull::CloudVoxelizer vox;
 * vox.setInputCloud(cloud);
 * vox.setGridSize(100);
 * vox.setDropPlanes(true);  // a room scan: floor and walls away
 * topopose::VoxelGrid hull;
 * vox.compute(hull);        // vox.usedClosing(): the radius it chose
 * \endcode
 */
class CloudVoxelizer {
 public:
  using Ptr = std::shared_ptr<CloudVoxelizer>;  ///< shared pointer, as PCL classes have
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;  ///< the input and output cloud type

  /** \brief The points of one frame (several files merged beforehand);
   * required. */
  void setInputCloud(const Cloud::ConstPtr& cloud) { input_ = cloud; }
  const Cloud::ConstPtr& getInputCloud() const { return input_; }  ///< see setInputCloud()
  /** \brief N, voxels along the longest side of the box (default 100). */
  void setGridSize(int n);
  int getGridSize() const { return grid_size_; }  ///< N (see setGridSize())
  /** \brief Only points inside [min, max]; the box is then the volume. */
  void setCropBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max);
  const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& getCropBox() const { return crop_; }  ///< see setCropBox() (none: no crop)
  void clearCropBox() { crop_.reset(); }  ///< no crop box (the default)
  /** \brief Closing radius in voxels; -1 (default) = automatic, from the
   * spacing of the samples (at least 1). */
  void setClosing(int k) { closing_ = k; }
  int getClosing() const { return closing_; }  ///< see setClosing() (-1: automatic)
  /** \brief Fill the inside of the closed surface (default true). */
  void setFillInside(bool on) { fill_ = on; }
  bool getFillInside() const { return fill_; }  ///< see setFillInside()
  /** \brief Carve an organized cloud as a depth image (default true). */
  void setOrganizedAsDepth(bool on) { organized_as_depth_ = on; }
  bool getOrganizedAsDepth() const { return organized_as_depth_; }  ///< see setOrganizedAsDepth()
  /** \brief Thickness behind the surface for organized clouds (default 0.3). */
  void setThickness(double t) { thickness_ = t; }
  double getThickness() const { return thickness_; }  ///< see setThickness()
  /** \brief Organized clouds: each pixel's thickness from the silhouette,
   * capped by the thickness (default true; DepthHullSource::setShapedThickness). */
  void setShapedThickness(bool on) { shaped_ = on; }
  bool getShapedThickness() const { return shaped_; }  ///< see setShapedThickness()
  /** \brief Drop the room's large planes before voxelising (default false). */
  void setDropPlanes(bool on) { drop_planes_ = on; }
  bool getDropPlanes() const { return drop_planes_; }  ///< see setDropPlanes()
  /** \brief Scenes (default false): voxelise the scene at the grid, take
   * its largest 26-connected shape that the edge of the view does not cut
   * (an organized cloud: no point of it within 1% of the image size of the
   * image's measured edge; that is a wall, a table, a person half in view),
   * and voxelise again at the grid in that shape's box grown by two of the
   * scene's voxels, so that the subject gets the grid's resolution. An
   * unorganized cloud has no view: its largest shape is taken. Ignored with
   * a crop box (the box is then the volume). */
  void setFocusOnSubject(bool on) { focus_ = on; }
  bool getFocusOnSubject() const { return focus_; }  ///< see setFocusOnSubject()

  /** \brief The closing radius used by the last compute (voxels). */
  int usedClosing() const { return used_closing_; }
  /** \brief True when the last compute carved the cloud as a depth image. */
  bool usedDepthCarving() const { return used_depth_; }
  /** \brief The planes and their points the last compute dropped. */
  int droppedPlanes() const { return dropped_planes_; }
  std::size_t droppedPlanePoints() const { return dropped_plane_points_; }  ///< points on the dropped planes
  /** \brief Focus on the subject: the shapes the last compute found away
   * from the scene's edge with at least a tenth of the largest one's
   * voxels (0 when none, or without focus). */
  int subjects() const { return subjects_; }
  /** \brief Focus on the subject: the box the last compute voxelised the
   * largest of them in (none: no shape stayed off the edge, and the
   * scene's volume was kept). */
  const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& subjectBox() const {
    return subject_box_;
  }

  /** \brief With setDropPlanes(), what the last compute did to the scene,
   * for a person to read: the planes dropped and the subject taken, or that
   * every shape reached the edge of the view ("" without setDropPlanes()). */
  std::string sceneSummary() const;

  /** \brief The solid volume. InputError when no finite point (in the box). */
  void compute(VoxelGrid& output);
  void compute(Cloud& output);  ///< the solid volume as voxel centres

  const std::string& getClassName() const { return class_name_; }  ///< "CloudVoxelizer", for messages

 private:
  struct Prepared;
  using Box = std::pair<Eigen::Vector3d, Eigen::Vector3d>;
  Prepared prepare();
  // Voxelises in `box` (none: the points' box grown by `margin` voxels and
  // what the closing needs).
  void voxelize(const Prepared& prep, const std::optional<Box>& box, int margin, VoxelGrid& output);

  Cloud::ConstPtr input_;
  int grid_size_ = 100;
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> crop_;
  int closing_ = -1;
  bool fill_ = true;
  bool organized_as_depth_ = true;
  double thickness_ = 0.3;
  bool drop_planes_ = false;
  bool focus_ = false;
  bool shaped_ = true;
  int subjects_ = 0;
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> subject_box_;
  int used_closing_ = 0;
  bool used_depth_ = false;
  int dropped_planes_ = 0;
  std::size_t dropped_plane_points_ = 0;
  std::string class_name_ = "CloudVoxelizer";
};

/** \brief Which points lie on a large plane of a room: RANSAC plane fits
 * (PCL's, deterministic), each kept while it holds at least `min_share` of
 * the points within `distance` and has the rest of the scene on one side
 * (at most 2% of the other points beyond it: a floor, a wall; a plane
 * through the fronts of people in a row is set aside and the search goes
 * on), at most `max_planes` of them in 2 x `max_planes` fits; returns the
 * number of planes found. */
int markLargePlanes(const pcl::PointCloud<pcl::PointXYZ>& cloud, double distance,
                    std::vector<char>& on_plane, double min_share = 0.05, int max_planes = 6);

/** \brief The largest 26-connected shape of `scene` that is not cut by the
 * edge of the view: no voxel of it lies within one voxel of an `edge` point
 * (a depth sensor's points at the edge of its image). Returned as a world
 * box around its voxels grown by `margin` voxels; none when every shape is
 * cut. `subjects`, when given, receives the number of uncut shapes with at
 * least a tenth of its voxels. */
std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> subjectBox(
    const VoxelGrid& scene, const std::vector<Eigen::Vector3d>& edge = {},
    int* subjects = nullptr, int margin = 2);

/** \brief Median distance from a point to its nearest neighbour (over at
 * most `samples` points, evenly chosen); 0 with fewer than 2 points. */
double medianSpacing(const pcl::PointCloud<pcl::PointXYZ>& cloud, std::size_t samples = 2000);

}  // namespace topopose::hull
