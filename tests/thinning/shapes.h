/** \file shapes.h
 * \brief Voxelised test shapes with known skeletons (ball, torus, cylinders,
 * stars, hollow sphere), random volumes (unions of balls and capsules with
 * holes and cavities) and a noisy cylinder. Used by the thinning tests and
 * the thinning benchmark.
 */
#pragma once

#include "topopose/common/voxel_grid.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace topopose::test {

/** A grid of the given dims, origin 0, voxel size 1, filled where inside(p). */
inline VoxelGrid voxelise(const Eigen::Vector3i& dims,
                          const std::function<bool(const Eigen::Vector3d&)>& inside) {
  VoxelGrid g(dims, Eigen::Vector3d::Zero(), 1.0);
  for (int z = 0; z < dims.z(); ++z)
    for (int y = 0; y < dims.y(); ++y)
      for (int x = 0; x < dims.x(); ++x)
        if (inside(Eigen::Vector3d(x, y, z))) g.set(x, y, z, 1);
  return g;
}

/** Distance from p to the segment [a, b]. */
inline double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

inline VoxelGrid ballShape(double r) {
  const int n = static_cast<int>(std::ceil(2 * r)) + 5;
  const Eigen::Vector3d c = Eigen::Vector3d::Constant((n - 1) / 2.0 + 0.23);
  return voxelise(Eigen::Vector3i::Constant(n), [&](const Eigen::Vector3d& p) {
    return (p - c).norm() <= r;
  });
}

/** Solid torus around the z axis: major radius R, minor radius r. */
inline VoxelGrid torusShape(double R, double r) {
  const int n = static_cast<int>(std::ceil(2 * (R + r))) + 5;
  const int nz = static_cast<int>(std::ceil(2 * r)) + 5;
  const Eigen::Vector3d c((n - 1) / 2.0 + 0.13, (n - 1) / 2.0 + 0.31, (nz - 1) / 2.0 + 0.07);
  return voxelise(Eigen::Vector3i(n, n, nz), [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - c;
    const double d = std::hypot(q.x(), q.y()) - R;
    return d * d + q.z() * q.z() <= r * r;
  });
}

/** A capsule of radius r from a to b in a grid of the given dims. */
inline VoxelGrid capsuleShape(const Eigen::Vector3i& dims, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, double r) {
  return voxelise(dims, [&](const Eigen::Vector3d& p) { return segmentDistance(p, a, b) <= r; });
}

/** A flat-ended cylinder of radius r along x, length len. */
inline VoxelGrid cylinderShape(double len, double r) {
  const int n = static_cast<int>(std::ceil(2 * r)) + 5;
  const int nx = static_cast<int>(std::ceil(len)) + 5;
  const Eigen::Vector3d c((nx - 1) / 2.0, (n - 1) / 2.0 + 0.21, (n - 1) / 2.0 + 0.37);
  return voxelise(Eigen::Vector3i(nx, n, n), [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - c;
    return std::abs(q.x()) <= len / 2 && q.y() * q.y() + q.z() * q.z() <= r * r;
  });
}

/** A ball of radius rb with `arms` capsules of radius ra and length la
 * leaving it in directions spread over the sphere. */
inline VoxelGrid starShape(int arms, double rb = 5.5, double ra = 2.2, double la = 13.0) {
  const int n = static_cast<int>(std::ceil(2 * (la + ra))) + 5;
  const Eigen::Vector3d c = Eigen::Vector3d::Constant((n - 1) / 2.0 + 0.17);
  std::vector<Eigen::Vector3d> dirs;
  // Directions by a golden-angle spiral: well separated for any count.
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < arms; ++i) {
    const double zz = 1.0 - 2.0 * (i + 0.5) / arms;
    const double rr = std::sqrt(std::max(0.0, 1.0 - zz * zz));
    const double th = golden * i + 0.4;
    dirs.emplace_back(rr * std::cos(th), rr * std::sin(th), zz);
  }
  return voxelise(Eigen::Vector3i::Constant(n), [&](const Eigen::Vector3d& p) {
    if ((p - c).norm() <= rb) return true;
    for (const auto& d : dirs)
      if (segmentDistance(p, c, c + la * d) <= ra) return true;
    return false;
  });
}

/** A spherical shell: radii r_in < |p - c| <= r_out (a cavity inside). */
inline VoxelGrid hollowSphereShape(double r_out, double r_in) {
  const int n = static_cast<int>(std::ceil(2 * r_out)) + 5;
  const Eigen::Vector3d c = Eigen::Vector3d::Constant((n - 1) / 2.0 + 0.19);
  return voxelise(Eigen::Vector3i::Constant(n), [&](const Eigen::Vector3d& p) {
    const double d = (p - c).norm();
    return d <= r_out && d > r_in;
  });
}

/** A random volume, dims in [lo, hi]^3: a union of balls and capsules, with
 * capsules carved out (tunnels, splits) and small balls carved out
 * (cavities) when `holes`. */
inline VoxelGrid randomVolume(std::mt19937& rng, int lo, int hi, bool holes) {
  std::uniform_int_distribution<int> side(lo, hi);
  const Eigen::Vector3i dims(side(rng), side(rng), side(rng));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto point = [&] {
    return Eigen::Vector3d(2 + u(rng) * (dims.x() - 5), 2 + u(rng) * (dims.y() - 5),
                           2 + u(rng) * (dims.z() - 5));
  };
  const double scale = dims.minCoeff() / 20.0;
  struct Prim {
    Eigen::Vector3d a, b;
    double r;
  };
  std::vector<Prim> add, sub;
  const int n_add = 2 + static_cast<int>(u(rng) * 5);
  for (int i = 0; i < n_add; ++i) {
    const Eigen::Vector3d a = point();
    const bool ball = u(rng) < 0.4;
    add.push_back({a, ball ? a : point(), (1.2 + u(rng) * 3.5) * scale});
  }
  if (holes) {
    const int n_sub = 1 + static_cast<int>(u(rng) * 4);
    for (int i = 0; i < n_sub; ++i) {
      const Eigen::Vector3d a = point();
      const bool ball = u(rng) < 0.5;
      sub.push_back({a, ball ? a : point(), (0.8 + u(rng) * 1.5) * scale});
    }
  }
  return voxelise(dims, [&](const Eigen::Vector3d& p) {
    bool in = false;
    for (const auto& s : add)
      if (segmentDistance(p, s.a, s.b) <= s.r) {
        in = true;
        break;
      }
    if (!in) return false;
    for (const auto& s : sub)
      if (segmentDistance(p, s.a, s.b) <= s.r) return false;
    return true;
  });
}

/** Rotation by 90 degrees about z: (x, y, z) -> (ny - 1 - y, x, z). */
inline VoxelGrid rotateZ90(const VoxelGrid& g) {
  VoxelGrid r(Eigen::Vector3i(g.ny(), g.nx(), g.nz()), g.origin(), g.voxelSize());
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (g.at(x, y, z)) r.set(g.ny() - 1 - y, x, z, 1);
  return r;
}

/** Rotation by 90 degrees about x: (x, y, z) -> (x, nz - 1 - z, y). */
inline VoxelGrid rotateX90(const VoxelGrid& g) {
  VoxelGrid r(Eigen::Vector3i(g.nx(), g.nz(), g.ny()), g.origin(), g.voxelSize());
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (g.at(x, y, z)) r.set(x, g.nz() - 1 - z, y, 1);
  return r;
}

/** Adds `count` random voxels 6-adjacent to the surface of g (bumps). */
inline void addSurfaceNoise(VoxelGrid& g, std::mt19937& rng, int count) {
  std::vector<Eigen::Vector3i> outside;
  const Eigen::Vector3i face[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int z = 1; z + 1 < g.nz(); ++z)
    for (int y = 1; y + 1 < g.ny(); ++y)
      for (int x = 1; x + 1 < g.nx(); ++x) {
        if (g.at(x, y, z)) continue;
        for (const auto& f : face)
          if (g.get(x + f.x(), y + f.y(), z + f.z())) {
            outside.emplace_back(x, y, z);
            break;
          }
      }
  std::shuffle(outside.begin(), outside.end(), rng);
  for (int i = 0; i < count && i < static_cast<int>(outside.size()); ++i) g.set(outside[i], 1);
}

}  // namespace topopose::test
