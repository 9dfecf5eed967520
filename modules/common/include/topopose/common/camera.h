/** \file camera.h
 * \brief The pinhole camera of a rig (K, R, t, OpenCV's 5-coefficient
 * distortion, or a full 3x4 P) and the rig itself, with projection exactly
 * as FORMATS.md section 1 defines it: x_c = R X + t, [u v 1] ~ K x_c, u the
 * column, v the row, (0, 0) the centre of the top-left pixel.
 */
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace topopose {

/** \brief One calibrated camera. Either K/R/t (+ optional distortion) or P. */
struct Camera {
  std::string name;  ///< camera name (the rig file key, e.g. "cam00")
  int width = 0;   ///< image width in pixels
  int height = 0;  ///< image height in pixels

  bool has_P = false;                                      ///< P given instead of K/R/t
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();  ///< 3x4 projection matrix, used when has_P
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< intrinsics (pixels), used unless has_P
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();         ///< world -> camera rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();             ///< world -> camera translation
  bool has_dist = false;  ///< lens distortion `dist` applies
  Eigen::Matrix<double, 5, 1> dist = Eigen::Matrix<double, 5, 1>::Zero();  ///< k1 k2 p1 p2 k3

  std::string silhouettes;  ///< printf pattern of the silhouette files, relative to the rig file
  std::string images;       ///< optional: raw footage pattern (segmented against background)
  std::string background;   ///< optional: image or video of the empty scene

  /** \brief Projects a world point. Returns false when the point is behind
   * the camera (depth <= 0); uv is then untouched. */
  bool project(const Eigen::Vector3d& X, Eigen::Vector2d& uv) const;
  /** \brief Depth of a world point along the optical axis (z_c; for a P
   * camera the sign-corrected third homogeneous coordinate). */
  double depth(const Eigen::Vector3d& X) const;
  /** \brief The pixel (column, row) a world point falls in, or nothing when
   * it is behind the camera or outside the image. */
  std::optional<Eigen::Vector2i> pixel(const Eigen::Vector3d& X) const;
  /** \brief The 3x4 projection matrix (P, or K [R|t] without distortion). */
  Eigen::Matrix<double, 3, 4> projectionMatrix() const;
  /** \brief Optical centre in world coordinates. */
  Eigen::Vector3d center() const;
  /** \brief True when the projection is a linear P (no distortion), so that
   * projective shortcuts (per-camera look-up tables) are exact. */
  bool isLinear() const { return has_P || !has_dist || dist.isZero(); }
};

/** \brief A multi-view capture: cameras, acquisition volume, up direction. */
struct Rig {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< world up (unit vector; default +z)
  /** \brief Where the subject faces in the first frame (`front`), when the
   * rig says: the side a symmetric part is on (hand_l: the subject's left). */
  std::optional<Eigen::Vector3d> front;
  Eigen::Vector3d volume_min = Eigen::Vector3d::Zero();  ///< acquisition volume, minimum corner (world units, metres)
  Eigen::Vector3d volume_max = Eigen::Vector3d::Ones();  ///< acquisition volume, maximum corner (world units, metres)
  int silhouette_threshold = 127;  ///< foreground: gray > threshold
  std::optional<std::pair<int, int>> frames;  ///< inclusive range, when the file gives one
  std::vector<Camera> cameras;  ///< the calibrated cameras, in file order
  std::string base_dir;  ///< folder of the rig file: patterns are relative to it
};

/** \brief Rodrigues rotation vector -> rotation matrix. */
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& r);

/** \brief printf-style frame pattern ("cam00/%06d.png") applied to a frame. */
std::string formatFramePattern(const std::string& pattern, int frame);

}  // namespace topopose
