/** \file depth_rig.h
 * \brief The depth cameras of a capture (FORMATS.md section 2): pinhole
 * geometry, how raw 16-bit values become depths, and the acquisition volume.
 * Read and written by io (topopose/io/depth_rig_io.h); used by the depth
 * hull (topopose/hull/depth_hull.h).
 */
#pragma once

#include "topopose/common/camera.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace topopose {

/** \brief One depth camera: pinhole geometry (K, R, t, optional distortion)
 * plus how its raw 16-bit values become metres along the optical axis. */
struct DepthCamera {
  Camera camera;             ///< geometry (K/R/t; `silhouettes` unused)
  double depth_scale = 0.001;  ///< world units per raw unit of the PNG
  /** \brief Optional valid range in world units; depths outside are background. */
  std::optional<std::pair<double, double>> depth_range;
  /** \brief How far behind the measured surface a voxel still counts as
   * inside; nothing = the caller's default (set per model). */
  std::optional<double> thickness;
  std::string depth;  ///< printf pattern of the depth PNGs, relative to the yaml file
};

/** \brief A depth capture: cameras, volume (fixed box or auto), up direction. */
struct DepthRig {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< world up (unit vector; default +z)
  std::optional<Eigen::Vector3d> front;  ///< where the subject faces at first (Rig::front)
  bool auto_volume = false;  ///< `volume: {auto: nearest, size: S}`
  double auto_size = 0.0;    ///< S, the side of the auto cube
  Eigen::Vector3d volume_min = Eigen::Vector3d::Zero();  ///< fixed box (when !auto_volume)
  Eigen::Vector3d volume_max = Eigen::Vector3d::Ones();  ///< fixed box, maximum corner
  std::optional<std::pair<int, int>> frames;  ///< inclusive range, when the file gives one
  std::vector<DepthCamera> cameras;  ///< the depth cameras, in file order
  std::string base_dir;  ///< folder of the yaml file: patterns are relative to it
};

}  // namespace topopose
