// Capsules and ellipsoids: inside tests, ray entry points and bounds.
#include "topopose/synth/subject.h"

#include <algorithm>
#include <cmath>

namespace topopose::synth {

namespace {

// Entry parameter t >= 0 of a ray into a ball, the origin being outside it.
std::optional<double> ballEntry(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d oc = o - c;
  const double A = d.squaredNorm();
  const double B = 2.0 * d.dot(oc);
  const double C = oc.squaredNorm() - r * r;
  if (C <= 0.0) return 0.0;
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0 || A <= 0.0) return std::nullopt;
  // Numerically stable smaller root (B < 0 when the ball is ahead).
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  double t0 = q / A, t1 = C / q;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 < 0.0) return std::nullopt;  // both roots share a sign (C > 0): the ball is behind
  return t0;
}

double segmentDistanceSq(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double L2 = ab.squaredNorm();
  double s = L2 > 0.0 ? (p - a).dot(ab) / L2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return (p - (a + s * ab)).squaredNorm();
}

}  // namespace

Primitive Primitive::capsule(const std::string& part, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, double radius) {
  Primitive p;
  p.type = Type::Capsule;
  p.part = part;
  p.a = a;
  p.b = b;
  p.radius = radius;
  return p;
}

Primitive Primitive::ellipsoid(const std::string& part, const Eigen::Vector3d& centre,
                               const Eigen::Matrix3d& rotation, const Eigen::Vector3d& radii) {
  Primitive p;
  p.type = Type::Ellipsoid;
  p.part = part;
  p.centre = centre;
  p.rotation = rotation;
  p.radii = radii;
  return p;
}

bool Primitive::contains(const Eigen::Vector3d& p) const {
  if (type == Type::Capsule) return segmentDistanceSq(p, a, b) <= radius * radius;
  const Eigen::Vector3d q = (rotation.transpose() * (p - centre)).cwiseQuotient(radii);
  return q.squaredNorm() <= 1.0;
}

std::optional<double> Primitive::intersect(const Eigen::Vector3d& o,
                                           const Eigen::Vector3d& d) const {
  if (type == Type::Ellipsoid) {
    // In the frame where the ellipsoid is the unit ball, t is unchanged.
    const Eigen::Vector3d ol = (rotation.transpose() * (o - centre)).cwiseQuotient(radii);
    const Eigen::Vector3d dl = (rotation.transpose() * d).cwiseQuotient(radii);
    return ballEntry(ol, dl, Eigen::Vector3d::Zero(), 1.0);
  }
  if (contains(o)) return 0.0;
  // A capsule is the union of two balls and a finite lateral cylinder: its
  // entry point is the earliest entry into any of them (an entry through a
  // cylinder cap lies inside the ball at that end).
  std::optional<double> best;
  auto keep = [&best](std::optional<double> t) {
    if (t && (!best || *t < *best)) best = t;
  };
  keep(ballEntry(o, d, a, radius));
  keep(ballEntry(o, d, b, radius));
  const Eigen::Vector3d ab = b - a;
  const double L = ab.norm();
  if (L > 0.0) {
    const Eigen::Vector3d w = ab / L;
    const Eigen::Vector3d oa = o - a;
    const Eigen::Vector3d dp = d - d.dot(w) * w;
    const Eigen::Vector3d op = oa - oa.dot(w) * w;
    const double A = dp.squaredNorm();
    const double B = 2.0 * dp.dot(op);
    const double C = op.squaredNorm() - radius * radius;
    const double disc = B * B - 4.0 * A * C;
    if (A > 1e-300 && disc >= 0.0) {
      const double t = (-B - std::sqrt(disc)) / (2.0 * A);
      const double s = (oa + t * d).dot(w);
      if (t >= 0.0 && s >= 0.0 && s <= L) keep(t);
    }
  }
  return best;
}

Eigen::AlignedBox3d Primitive::bounds() const {
  if (type == Type::Capsule) {
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius);
    return Eigen::AlignedBox3d(a.cwiseMin(b) - r, a.cwiseMax(b) + r);
  }
  Eigen::Vector3d half;
  for (int i = 0; i < 3; ++i)
    half[i] = (rotation.row(i).transpose().cwiseProduct(radii)).norm();
  return Eigen::AlignedBox3d(centre - half, centre + half);
}

Primitive Primitive::transformed(const Eigen::Affine3d& T) const {
  Primitive p = *this;
  if (type == Type::Capsule) {
    p.a = T * a;
    p.b = T * b;
  } else {
    p.centre = T * centre;
    p.rotation = T.linear() * rotation;
  }
  return p;
}

bool Subject::contains(const Eigen::Vector3d& p) const {
  for (const Primitive& q : primitives)
    if (q.contains(p)) return true;
  return false;
}

std::optional<double> Subject::intersect(const Eigen::Vector3d& o,
                                         const Eigen::Vector3d& d) const {
  std::optional<double> best;
  for (const Primitive& q : primitives) {
    const auto t = q.intersect(o, d);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

Eigen::AlignedBox3d Subject::bounds() const {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (const Primitive& q : primitives) box.extend(q.bounds());
  return box;
}

Subject Subject::transformed(const Eigen::Affine3d& T) const {
  Subject s;
  s.kind = kind;
  s.primitives.reserve(primitives.size());
  for (const Primitive& q : primitives) s.primitives.push_back(q.transformed(T));
  for (const auto& [name, p] : truth) s.truth[name] = T * p;
  return s;
}

}  // namespace topopose::synth
