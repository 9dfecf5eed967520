/** \file visual_hull.h
 * \brief VisualHullSource: the visual hull of one frame's silhouettes in a
 * grid of N voxels along the longest side of the rig's volume
 * (ALGORITHMS.md section 1): a voxel is occupied iff its centre projects
 * inside the silhouette of every camera.
 *
 * Fast, because it runs on every frame: per-camera projection tables built
 * once (setRig / setGridSize), summed-area tables of the silhouettes, an
 * octree descent that rejects or accepts whole blocks per camera from the
 * bounding rectangle of their projection, the per-voxel test only on the
 * blocks that straddle a silhouette edge (first rejecting camera exits), and
 * threads over blocks. The blocks are conservative, so the grid is exactly
 * the per-voxel definition, whatever the thread count.
 *
 * \code
 * topopose::hull::VisualHullSource src;
 * const topopose::Rig rig = topopose::io::readRig("rig.yaml");
 * src.setRig(rig);
 * src.setGridSize(100);
 * src.setFrameImages(topopose::io::readFrameImages(rig, 0));  // io/frame_io.h
 * topopose::VoxelGrid hull;
 * src.compute(hull);
 * auto report = topopose::hull::postprocessHull(hull);
 * \endcode
 */
#pragma once

#include "topopose/common/camera.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/hull/background.h"

#include <opencv2/core.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <string>
#include <vector>

namespace topopose::hull {

/** \brief Hull stage for silhouettes: the visual hull of one frame.
 *
 * Computes the voxels of the rig's acquisition volume whose centre projects
 * inside the silhouette of every camera (docs/ALGORITHMS.md section 1,
 * "Voxel hull"; rig file: docs/FORMATS.md section 1). The output is a dense
 * VoxelGrid (or its voxel centres as a point cloud) with no post-processing:
 * postprocessHull() keeps the largest shape and checks the border.
 *
 * Parameters (world units are the rig's, metres for the shipped models):
 * - setRig(): cameras and volume; required.
 * - setGridSize(): N voxels along the volume's longest side, cubic voxels
 *   (default 100; range VoxelGrid::kMinGridSize..kMaxGridSize).
 * - setThreshold(): foreground is gray > t, 0..255 (default: the rig's
 *   silhouette_threshold, 127 unless the rig says).
 * - setThreads(): worker threads (default 1; 0 = all); no effect on the result.
 * - setAccelerated(): block-wise octree test (default true) or the per-voxel
 *   reference; both give the same grid.
 * - setSegmentationOptions(): background subtraction for raw footage.
 *
 * \code
 * #include <topopose/hull/postprocess.h>
 * #include <topopose/hull/visual_hull.h>
 * #include <topopose/io/frame_io.h>
 * #include <topopose/io/rig_io.h>
 *
 * topopose::hull::VisualHullSource src;
 * const topopose::Rig rig = topopose::io::readRig("capture/rig.yaml");
 * src.setRig(rig);
 * src.setGridSize(100);
 * src.setBackgrounds(topopose::io::readBackgrounds(rig));  // raw footage only
 * // cam00/000000.png ... through the rig's patterns
 * src.setFrameImages(topopose::io::readFrameImages(rig, 0));
 * topopose::VoxelGrid hull;
 * src.compute(hull);
 * topopose::hull::HullReport report = topopose::hull::postprocessHull(hull);
 * \endcode
 */
class VisualHullSource {
 public:
  using Ptr = std::shared_ptr<VisualHullSource>;  ///< shared pointer, as PCL classes have
  using ConstPtr = std::shared_ptr<const VisualHullSource>;  ///< shared pointer to const

  VisualHullSource();
  ~VisualHullSource();
  VisualHullSource(const VisualHullSource&) = delete;
  VisualHullSource& operator=(const VisualHullSource&) = delete;

  /** \brief The cameras and the volume (at most 64 cameras). Throws
   * InputError at the next compute when a camera sees none of the volume. */
  void setRig(const Rig& rig);
  const Rig& getRig() const { return rig_; }  ///< the rig set by setRig()
  /** \brief N, voxels along the longest side of the volume (default 100). */
  void setGridSize(int n);
  int getGridSize() const { return grid_size_; }  ///< N (see setGridSize())
  /** \brief Worker threads (default 1; 0 = one per hardware thread). */
  void setThreads(int n) { threads_ = n; }
  int getThreads() const { return threads_; }  ///< see setThreads()
  /** \brief Foreground = gray > threshold; default: the rig's silhouette_threshold.
   * Applies from the next setSilhouettes / setFrameImages. */
  void setThreshold(int t) { threshold_override_ = t; }
  int getThreshold() const { return threshold_override_; }  ///< see setThreshold() (-1: the rig's)
  /** \brief false: test every voxel against every camera (the slow reference). */
  void setAccelerated(bool on) { accelerated_ = on; }
  bool getAccelerated() const { return accelerated_; }  ///< see setAccelerated()
  /** \brief Options of the background segmentation of raw footage. */
  void setSegmentationOptions(const SegmentationOptions& o) { seg_options_ = o; }
  const SegmentationOptions& getSegmentationOptions() const { return seg_options_; }  ///< see setSegmentationOptions()

  /** \brief One 8-bit gray (or colour: converted) image per camera, in rig
   * order. InputError when the count or a size disagrees with the rig. */
  void setSilhouettes(const std::vector<cv::Mat>& images);
  /** \brief Per camera, in rig order, the background frames of a camera with
   * raw `images:` (empty for a camera with silhouettes), before its first
   * frame: io::readBackgrounds() reads them. */
  void setBackgrounds(const std::vector<std::vector<cv::Mat>>& frames);
  /** \brief One frame's images, per camera in rig order: a silhouette for a
   * camera with `silhouettes:`, a raw image for one with `images:`, which is
   * segmented against its background (setBackgrounds(); InputError without
   * it). io::readFrameImages() reads them through the rig's patterns. */
  void setFrameImages(const std::vector<cv::Mat>& images);
  /** \brief The silhouettes in use (8-bit gray), for inspection. */
  const std::vector<cv::Mat>& getSilhouettes() const { return silhouettes_; }

  /** \brief The empty grid of the volume (dims, origin, voxel size). */
  VoxelGrid emptyGrid() const;
  /** \brief The visual hull (no post-processing: see postprocess.h). */
  void compute(VoxelGrid& output);
  /** \brief The visual hull as voxel centres. */
  void compute(pcl::PointCloud<pcl::PointXYZ>& output);

  const std::string& getClassName() const { return class_name_; }  ///< "VisualHullSource", for messages

 private:
  struct Tables;
  void prepare();

  Rig rig_;
  bool has_rig_ = false;
  int grid_size_ = 100;
  int threads_ = 1;
  int threshold_override_ = -1;
  bool accelerated_ = true;
  SegmentationOptions seg_options_;
  std::vector<cv::Mat> silhouettes_;
  std::vector<int> thresholds_;  ///< per camera (segmented cameras use a 0/255 mask)
  std::vector<std::vector<cv::Mat>> backgrounds_;  ///< until each segmenter is made
  std::vector<std::unique_ptr<BackgroundSegmenter>> segmenters_;  ///< raw-footage cameras
  std::unique_ptr<Tables> tables_;
  bool dirty_ = true;
  std::string class_name_ = "VisualHullSource";
};

}  // namespace topopose::hull
