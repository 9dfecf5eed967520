// Helpers shared by the hull tests: hand-made cameras and analytic shapes.
#pragma once

#include "topopose/common/camera.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cmath>
#include <string>

namespace topopose::test {

/** A pinhole camera at `c` looking at `target` (OpenCV axes: x right, y down, z forward). */
inline Camera lookAt(const std::string& name, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& target, const Eigen::Vector3d& up, int w, int h,
                     double f) {
  Camera cam;
  cam.name = name;
  cam.width = w;
  cam.height = h;
  const Eigen::Vector3d z = (target - c).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();  // right
  const Eigen::Vector3d y = z.cross(x);                // down
  cam.R.row(0) = x.transpose();
  cam.R.row(1) = y.transpose();
  cam.R.row(2) = z.transpose();
  cam.t = -cam.R * c;
  cam.K << f, 0, (w - 1) / 2.0, 0, f, (h - 1) / 2.0, 0, 0, 1;
  return cam;
}

/** `n` cameras on a horizontal ring of radius `r` at height `zc`, looking at (0, 0, zc). */
inline Rig ringRig(int n, double r, double zc, const Eigen::Vector3d& vmin,
                   const Eigen::Vector3d& vmax, int w = 640, int h = 480, double f = 500) {
  Rig rig;
  rig.volume_min = vmin;
  rig.volume_max = vmax;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    char name[16];
    std::snprintf(name, sizeof name, "cam%02d", i);
    rig.cameras.push_back(lookAt(name, Eigen::Vector3d(r * std::cos(a), r * std::sin(a), zc),
                                 Eigen::Vector3d(0, 0, zc), Eigen::Vector3d::UnitZ(), w, h, f));
    rig.cameras.back().silhouettes = std::string(name) + "/%06d.png";
  }
  return rig;
}

/** Ray through the centre of pixel (u, v) of a distortion-free K/R/t camera. */
inline void pixelRay(const Camera& cam, double u, double v, Eigen::Vector3d& o,
                     Eigen::Vector3d& d) {
  o = cam.center();
  d = (cam.R.transpose() * (cam.K.inverse() * Eigen::Vector3d(u, v, 1.0))).normalized();
}

/** Silhouette of a sphere: 255 where the ray through the pixel centre meets it. */
inline cv::Mat sphereSilhouette(const Camera& cam, const Eigen::Vector3d& s, double r) {
  cv::Mat img(cam.height, cam.width, CV_8U, cv::Scalar(0));
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      Eigen::Vector3d o, d;
      pixelRay(cam, u, v, o, d);
      const Eigen::Vector3d q = s - o;
      const double along = q.dot(d);
      if (along > 0 && (q - along * d).squaredNorm() <= r * r) img.at<std::uint8_t>(v, u) = 255;
    }
  return img;
}

}  // namespace topopose::test
