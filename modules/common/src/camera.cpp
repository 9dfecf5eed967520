#include "topopose/common/camera.h"

#include "topopose/common/error.h"
#include "topopose/common/lens.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cctype>
#include <cmath>
#include <cstdio>

namespace topopose {

namespace {
// The tangential terms of the distortion at x (r2 = |x|^2).
Eigen::Vector2d tangential(const Camera& c, const Eigen::Vector2d& x, double r2) {
  const double p1 = c.dist[2], p2 = c.dist[3];
  return Eigen::Vector2d(2.0 * p1 * x.x() * x.y() + p2 * (r2 + 2.0 * x.x() * x.x()),
                         p1 * (r2 + 2.0 * x.y() * x.y()) + 2.0 * p2 * x.x() * x.y());
}

double radial(const Camera& c, double r2) {
  const double k1 = c.dist[0], k2 = c.dist[1], k3 = c.dist[4];
  return 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
}

Eigen::Vector2d applyIntrinsics(const Camera& c, const Eigen::Vector3d& xc) {
  const Eigen::Vector2d x = distortNormalized(c, xc.head<2>() / xc.z());
  const Eigen::Vector3d h = c.K * Eigen::Vector3d(x.x(), x.y(), 1.0);
  return h.head<2>() / h.z();
}
}  // namespace

Eigen::Vector2d distortNormalized(const Camera& c, const Eigen::Vector2d& x) {
  if (!c.has_dist) return x;
  // The tangential terms written out rather than tangential(): this order of
  // the sums is the projection's since its first version, and changing it
  // moves projected pixels by an ulp (and hull voxels on their edges).
  const double p1 = c.dist[2], p2 = c.dist[3];
  const double r2 = x.x() * x.x() + x.y() * x.y(), k = radial(c, r2);
  return Eigen::Vector2d(x.x() * k + 2.0 * p1 * x.x() * x.y() + p2 * (r2 + 2.0 * x.x() * x.x()),
                         x.y() * k + p1 * (r2 + 2.0 * x.y() * x.y()) + 2.0 * p2 * x.x() * x.y());
}

Eigen::Vector2d undistortNormalized(const Camera& c, const Eigen::Vector2d& xd) {
  if (!c.has_dist) return xd;
  Eigen::Vector2d x = xd;
  for (int it = 0; it < 30; ++it) {
    const double r2 = x.squaredNorm();
    x = (xd - tangential(c, x, r2)) / radial(c, r2);
  }
  return x;
}

double Camera::depth(const Eigen::Vector3d& X) const {
  if (has_P) {
    const double w = P.row(2).head<3>().dot(X) + P(2, 3);
    // The scale of P is arbitrary: orient it so that points in front have
    // positive depth (det of the left 3x3 block > 0 for K[R|t] with K33 > 0).
    const double s = P.leftCols<3>().determinant() >= 0.0 ? 1.0 : -1.0;
    return s * w;
  }
  return R.row(2).dot(X) + t.z();
}

bool Camera::project(const Eigen::Vector3d& X, Eigen::Vector2d& uv) const {
  if (has_P) {
    const Eigen::Vector3d h = P.leftCols<3>() * X + P.col(3);
    if (depth(X) <= 0.0) return false;
    uv = h.head<2>() / h.z();
    return true;
  }
  const Eigen::Vector3d xc = R * X + t;
  if (xc.z() <= 0.0) return false;
  uv = applyIntrinsics(*this, xc);
  return true;
}

std::optional<Eigen::Vector2i> Camera::pixel(const Eigen::Vector3d& X) const {
  Eigen::Vector2d uv;
  if (!project(X, uv)) return std::nullopt;
  // Pixel (i, j) covers [i - 0.5, i + 0.5) x [j - 0.5, j + 0.5).
  const double fu = std::floor(uv.x() + 0.5), fv = std::floor(uv.y() + 0.5);
  if (!(fu >= 0.0 && fv >= 0.0 && fu < width && fv < height)) return std::nullopt;
  return Eigen::Vector2i(static_cast<int>(fu), static_cast<int>(fv));
}

Eigen::Matrix<double, 3, 4> Camera::projectionMatrix() const {
  if (has_P) return P;
  Eigen::Matrix<double, 3, 4> Rt;
  Rt.leftCols<3>() = R;
  Rt.col(3) = t;
  return K * Rt;
}

Eigen::Vector3d Camera::center() const {
  if (has_P) {
    const Eigen::Matrix3d M = P.leftCols<3>();
    return -M.inverse() * P.col(3);
  }
  return -R.transpose() * t;
}

Eigen::Matrix3d rodrigues(const Eigen::Vector3d& r) {
  const double theta = r.norm();
  if (theta < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(theta, r / theta).toRotationMatrix();
}

std::string formatFramePattern(const std::string& pattern, int frame) {
  // Accept exactly one integer conversion (%d, %06d, %5i ...) and "%%".
  std::string out;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    std::string spec = "%";
    while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j])) ||
                                  pattern[j] == '0' || pattern[j] == '-'))
      spec += pattern[j++];
    if (j >= pattern.size() || (pattern[j] != 'd' && pattern[j] != 'i') || spec.size() > 4)
      throw InputError("frame pattern \"" + pattern +
                       "\": expected one integer conversion such as %d or %06d");
    spec += 'd';
    char buf[64];
    std::snprintf(buf, sizeof buf, spec.c_str(), frame);
    out += buf;
    ++conversions;
    i = j;
  }
  if (conversions != 1)
    throw InputError("frame pattern \"" + pattern +
                     "\": expected exactly one integer conversion such as %d or %06d");
  return out;
}

}  // namespace topopose
