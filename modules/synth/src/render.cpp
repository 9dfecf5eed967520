// Silhouettes and depth images by one exact ray test per pixel centre,
// restricted to the image rectangle each primitive's bounds project to.
#include "topopose/synth/render.h"

#include "topopose/common/lens.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace topopose::synth {

namespace {

// The pixel rectangle [u0, u1] x [v0, v1] (inclusive) that can see the box;
// false when none. For a linear camera with the whole box in front, the
// projected corners bound the projection; otherwise the whole image.
bool pixelRect(const Camera& cam, const Eigen::AlignedBox3d& box, int& u0, int& u1, int& v0,
               int& v1) {
  u0 = 0;
  v0 = 0;
  u1 = cam.width - 1;
  v1 = cam.height - 1;
  if (!cam.isLinear()) return true;
  double umin = std::numeric_limits<double>::infinity(), vmin = umin, umax = -umin, vmax = -umin;
  int behind = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d X = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    Eigen::Vector2d uv;
    if (cam.depth(X) <= 1e-9 || !cam.project(X, uv)) {
      ++behind;
      continue;
    }
    umin = std::min(umin, uv.x());
    umax = std::max(umax, uv.x());
    vmin = std::min(vmin, uv.y());
    vmax = std::max(vmax, uv.y());
  }
  if (behind == 8) return false;
  if (behind > 0) return true;
  u0 = std::max(0, static_cast<int>(std::floor(umin)));
  v0 = std::max(0, static_cast<int>(std::floor(vmin)));
  u1 = std::min(cam.width - 1, static_cast<int>(std::ceil(umax)));
  v1 = std::min(cam.height - 1, static_cast<int>(std::ceil(vmax)));
  return u0 <= u1 && v0 <= v1;
}

// Per-camera ray generator: origin and direction through pixel centres.
struct RayGen {
  explicit RayGen(const Camera& c) : cam(c) {
    origin = cam.center();
    if (cam.has_P) {
      Minv = cam.P.leftCols<3>().inverse();
      // Orient directions towards positive depth.
      if (cam.depth(origin + Minv * Eigen::Vector3d(cam.width / 2.0, cam.height / 2.0, 1.0)) < 0)
        Minv = -Minv;
    } else {
      Kinv = cam.K.inverse();
      Rt = cam.R.transpose();
      Minv = Rt * Kinv;
    }
  }
  Eigen::Vector3d dir(double u, double v) const {
    if (cam.has_P || !cam.has_dist) return Minv * Eigen::Vector3d(u, v, 1.0);
    const Eigen::Vector3d xd = Kinv * Eigen::Vector3d(u, v, 1.0);
    const Eigen::Vector2d x = undistortNormalized(cam, xd.head<2>() / xd.z());
    return Rt * Eigen::Vector3d(x.x(), x.y(), 1.0);
  }
  const Camera& cam;
  Eigen::Vector3d origin;
  Eigen::Matrix3d Minv, Kinv, Rt;
};

}  // namespace

void pixelRay(const Camera& cam, double u, double v, Eigen::Vector3d& origin,
              Eigen::Vector3d& dir) {
  const RayGen g(cam);
  origin = g.origin;
  dir = g.dir(u, v);
}

cv::Mat renderSilhouette(const Subject& s, const Camera& cam) {
  cv::Mat img(cam.height, cam.width, CV_8U, cv::Scalar(0));
  const RayGen g(cam);
  for (const Primitive& p : s.primitives) {
    int u0, u1, v0, v1;
    if (!pixelRect(cam, p.bounds(), u0, u1, v0, v1)) continue;
    for (int v = v0; v <= v1; ++v) {
      unsigned char* row = img.ptr<unsigned char>(v);
      for (int u = u0; u <= u1; ++u) {
        if (row[u]) continue;
        if (p.intersect(g.origin, g.dir(u, v))) row[u] = 255;
      }
    }
  }
  return img;
}

cv::Mat renderDepth(const Subject& s, const Camera& cam, double depth_scale) {
  cv::Mat best(cam.height, cam.width, CV_64F, cv::Scalar(std::numeric_limits<double>::infinity()));
  const RayGen g(cam);
  for (const Primitive& p : s.primitives) {
    int u0, u1, v0, v1;
    if (!pixelRect(cam, p.bounds(), u0, u1, v0, v1)) continue;
    for (int v = v0; v <= v1; ++v) {
      double* row = best.ptr<double>(v);
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector3d d = g.dir(u, v);
        const auto t = p.intersect(g.origin, d);
        if (!t) continue;
        const double z = cam.depth(g.origin + *t * d);
        if (z > 0 && z < row[u]) row[u] = z;
      }
    }
  }
  cv::Mat out(cam.height, cam.width, CV_16U, cv::Scalar(0));
  for (int v = 0; v < cam.height; ++v) {
    const double* in = best.ptr<double>(v);
    unsigned short* o = out.ptr<unsigned short>(v);
    for (int u = 0; u < cam.width; ++u) {
      if (!std::isfinite(in[u])) continue;
      const double raw = std::round(in[u] / depth_scale);
      o[u] = static_cast<unsigned short>(std::clamp(raw, 1.0, 65535.0));
    }
  }
  return out;
}

}  // namespace topopose::synth
