/** \file depth_rig_io.h
 * \brief Depth cameras and `depth_rig.yaml` (FORMATS.md section 2): one or
 * more calibrated depth cameras (16-bit PNG frames, a depth scale, an
 * optional valid range and thickness), an acquisition volume that is either
 * a fixed box or `{auto: nearest, size: S}`. Errors name the file, the
 * camera and the key.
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

namespace io {

/** \brief Reads a depth_rig.yaml. InputError naming the file, camera and key. */
DepthRig readDepthRig(const std::string& path);

/** \brief Writes a depth_rig.yaml (atomically). */
void writeDepthRig(const DepthRig& rig, const std::string& path);

/** \brief The frames of a depth rig: its `frames` range when given, else the
 * frame numbers from 0 up for which every camera has a depth file (the search
 * stops after 1000 missing numbers in a row). */
std::vector<int> depthRigFrames(const DepthRig& rig);

/** \brief The depth file of a camera for a frame (absolute patterns allowed). */
std::string depthFramePath(const DepthRig& rig, const DepthCamera& cam, int frame);

}  // namespace io
}  // namespace topopose
