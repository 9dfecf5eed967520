// Virtual rigs: look-at cameras on a ring around the acquisition volume.
#include "topopose/synth/virtual_rig.h"

#include "topopose/common/error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

namespace topopose::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string cameraName(int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "cam%02d", i);
  return buf;
}

// True when the 8 corners of the box project inside the image, `margin`
// pixels away from its border (the box is then in view: a box's projection
// lies inside the convex hull of its projected corners).
bool boxInView(const Camera& cam, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
               double margin) {
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d X((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                            (c & 4) ? hi.z() : lo.z());
    Eigen::Vector2d uv;
    if (cam.depth(X) <= 1e-6 || !cam.project(X, uv)) return false;
    if (uv.x() < margin || uv.y() < margin || uv.x() > cam.width - 1 - margin ||
        uv.y() > cam.height - 1 - margin)
      return false;
  }
  return true;
}

}  // namespace

Camera lookAtCamera(const std::string& name, const Eigen::Vector3d& centre,
                    const Eigen::Vector3d& target, const Eigen::Vector3d& up, int width,
                    int height, double focal) {
  Camera cam;
  cam.name = name;
  cam.width = width;
  cam.height = height;
  const Eigen::Vector3d z = (target - centre).normalized();
  Eigen::Vector3d y = -(up - up.dot(z) * z);
  if (y.norm() < 1e-9) y = -(Eigen::Vector3d::UnitY() - z.y() * z);
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  cam.R.row(0) = x.transpose();
  cam.R.row(1) = y.transpose();
  cam.R.row(2) = z.transpose();
  cam.t = -cam.R * centre;
  cam.K << focal, 0, (width - 1) / 2.0, 0, focal, (height - 1) / 2.0, 0, 0, 1;
  return cam;
}

Rig makeRingRig(int cameras, int width, int height, const Eigen::Vector3d& volume_min,
                const Eigen::Vector3d& volume_max, bool overhead) {
  if (cameras < 1) throw InputError("cameras: expected at least 1, got " + std::to_string(cameras));
  if (width < 16 || height < 16)
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected at least 16x16");
  if (!((volume_max - volume_min).minCoeff() > 0))
    throw InputError("volume: max must be greater than min on every axis");
  Rig rig;
  rig.up = Eigen::Vector3d::UnitZ();
  rig.volume_min = volume_min;
  rig.volume_max = volume_max;
  const Eigen::Vector3d c = 0.5 * (volume_min + volume_max);
  const Eigen::Vector3d size = volume_max - volume_min;
  // About a 50 degree field of view across the smaller image side.
  const double focal = 0.5 * std::min(width, height) / std::tan(25.0 * kPi / 180.0);
  const double margin = std::max(2.0, 0.02 * std::min(width, height));
  // Two heights, alternating, so that no horizontal limb (arms in a T-pose,
  // a flat hand) is seen edge-on by every camera: such a plane would carve
  // into a flat ghost slab joining everything in it.
  auto raise = [&](int i) { return cameras < 2 ? 0.15 * size.z() : (i % 2 == 0 ? 0.30 : 0.0) * size.z(); };
  auto ringCamera = [&](int i, double dist) {
    // cam00 in front of a human (who faces -y), then counter-clockwise seen from above.
    const double a = -0.5 * kPi + 2.0 * kPi * i / cameras;
    const Eigen::Vector3d pos = c + Eigen::Vector3d(dist * std::cos(a), dist * std::sin(a), raise(i));
    Camera cam = lookAtCamera(cameraName(i), pos, c, rig.up, width, height, focal);
    cam.silhouettes = cam.name + "/%06d.png";
    return cam;
  };
  // The smallest common distance (2% steps) at which every camera sees the
  // whole volume.
  double dist = 0.5 * size.norm() + 0.01;
  for (;; dist *= 1.02) {
    bool all = true;
    for (int i = 0; i < cameras && all; ++i)
      all = boxInView(ringCamera(i, dist), volume_min, volume_max, margin);
    if (all) break;
  }
  for (int i = 0; i < cameras; ++i) rig.cameras.push_back(ringCamera(i, dist));
  if (overhead) {
    double h = 0.5 * size.z() + 0.01;
    auto top = [&](double hh) {
      Camera cam = lookAtCamera(cameraName(cameras), c + Eigen::Vector3d(0, 0, hh), c,
                                Eigen::Vector3d::UnitY(), width, height, focal);
      cam.silhouettes = cam.name + "/%06d.png";
      return cam;
    };
    while (!boxInView(top(h), volume_min, volume_max, margin)) h *= 1.02;
    rig.cameras.push_back(top(h));
  }
  return rig;
}

}  // namespace topopose::synth
