#include "topopose/common/voxel_grid.h"

#include "topopose/common/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace topopose {

VoxelGrid::VoxelGrid(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin,
                     double voxel_size)
    : dims_(dims), origin_(origin), voxel_size_(voxel_size) {
  if (dims.minCoeff() <= 0 || !(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    std::ostringstream msg;
    msg << "VoxelGrid: invalid dims " << dims.transpose() << " or voxel size " << voxel_size;
    throw std::invalid_argument(msg.str());
  }
  data_.assign(static_cast<std::size_t>(dims.x()) * dims.y() * dims.z(), 0);
}

VoxelGrid VoxelGrid::fromBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max, int n) {
  const Eigen::Vector3d extent = max - min;
  if (n <= 0 || !(extent.minCoeff() > 0.0)) {
    std::ostringstream msg;
    msg << "VoxelGrid: invalid box min " << min.transpose() << " max " << max.transpose()
        << " or grid size " << n;
    throw std::invalid_argument(msg.str());
  }
  const double s = extent.maxCoeff() / n;
  Eigen::Vector3i dims;
  for (int i = 0; i < 3; ++i) {
    // Round up, but forgive floating-point noise on the longest side.
    dims[i] = std::max(1, static_cast<int>(std::ceil(extent[i] / s - 1e-9)));
  }
  return VoxelGrid(dims, min + Eigen::Vector3d::Constant(0.5 * s), s);
}

Eigen::Vector3d VoxelGrid::minCorner() const {
  return origin_ - Eigen::Vector3d::Constant(0.5 * voxel_size_);
}

Eigen::Vector3d VoxelGrid::maxCorner() const {
  return minCorner() + voxel_size_ * dims_.cast<double>();
}

Eigen::Vector3i VoxelGrid::coords(std::size_t i) const {
  const std::size_t nx = static_cast<std::size_t>(dims_.x());
  const std::size_t nxy = nx * static_cast<std::size_t>(dims_.y());
  return Eigen::Vector3i(static_cast<int>(i % nx), static_cast<int>((i / nx) % dims_.y()),
                         static_cast<int>(i / nxy));
}

Eigen::Vector3i VoxelGrid::toVoxel(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin_) / voxel_size_;
  return Eigen::Vector3i(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())),
                         static_cast<int>(std::lround(q.z())));
}

std::size_t VoxelGrid::count() const {
  return static_cast<std::size_t>(
      std::count_if(data_.begin(), data_.end(), [](std::uint8_t v) { return v != 0; }));
}

namespace {

// The first non-zero byte of [begin, end), or end: eight bytes at a time.
const std::uint8_t* firstOccupied(const std::uint8_t* begin, const std::uint8_t* end) {
  const std::uint8_t* p = begin;
  for (; end - p >= 8; p += 8) {
    std::uint64_t w;
    std::memcpy(&w, p, 8);
    if (w) break;
  }
  while (p < end && !*p) ++p;
  return p;
}

}  // namespace

bool VoxelGrid::occupiedBounds(Eigen::Vector3i& lo, Eigen::Vector3i& hi) const {
  Eigen::Vector3i l = dims_, h = Eigen::Vector3i::Constant(-1);
  for (int z = 0; z < nz(); ++z)
    for (int y = 0; y < ny(); ++y) {
      const std::uint8_t* row = data_.data() + index(0, y, z);
      const std::uint8_t* end = row + nx();
      const std::uint8_t* first = firstOccupied(row, end);
      if (first == end) continue;
      const std::uint8_t* last = end - 1;
      while (!*last) --last;
      l = l.cwiseMin(Eigen::Vector3i(static_cast<int>(first - row), y, z));
      h = h.cwiseMax(Eigen::Vector3i(static_cast<int>(last - row), y, z));
    }
  if (h.x() < 0) return false;
  lo = l;
  hi = h;
  return true;
}

void VoxelGrid::clear() { std::fill(data_.begin(), data_.end(), 0); }

VoxelGrid VoxelGrid::padded(int k) const {
  VoxelGrid out(dims_ + Eigen::Vector3i::Constant(2 * k),
                origin_ - Eigen::Vector3d::Constant(k * voxel_size_), voxel_size_);
  for (int z = 0; z < nz(); ++z)
    for (int y = 0; y < ny(); ++y)
      for (int x = 0; x < nx(); ++x)
        if (at(x, y, z)) out.set(x + k, y + k, z + k, 1);
  return out;
}

VoxelGrid VoxelGrid::cropped(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) const {
  VoxelGrid out(hi - lo + Eigen::Vector3i::Ones(), toWorld(lo), voxel_size_);
  const Eigen::Vector3i a = lo.cwiseMax(Eigen::Vector3i::Zero());
  const Eigen::Vector3i b = hi.cwiseMin(dims_ - Eigen::Vector3i::Ones());
  if ((b - a).minCoeff() < 0) return out;
  const std::ptrdiff_t len = b.x() - a.x() + 1;
  for (int z = a.z(); z <= b.z(); ++z)
    for (int y = a.y(); y <= b.y(); ++y) {
      const auto src = data_.begin() + static_cast<std::ptrdiff_t>(index(a.x(), y, z));
      std::copy(src, src + len,
                out.data_.begin() + static_cast<std::ptrdiff_t>(out.index(a.x() - lo.x(), y - lo.y(), z - lo.z())));
    }
  return out;
}

bool VoxelGrid::touchesBorder() const {
  for (int z = 0; z < nz(); ++z)
    for (int y = 0; y < ny(); ++y) {
      const bool border_row = y == 0 || z == 0 || y == ny() - 1 || z == nz() - 1;
      if (border_row) {
        for (int x = 0; x < nx(); ++x)
          if (at(x, y, z)) return true;
      } else if (at(0, y, z) || at(nx() - 1, y, z)) {
        return true;
      }
    }
  return false;
}

bool VoxelGrid::operator==(const VoxelGrid& o) const {
  return dims_ == o.dims_ && origin_.isApprox(o.origin_, 1e-12) &&
         std::abs(voxel_size_ - o.voxel_size_) <= 1e-12 * voxel_size_ && data_ == o.data_;
}

void VoxelGrid::checkGridSize(int n, const std::string& what) {
  if (n < kMinGridSize || n > kMaxGridSize)
    throw InputError(what + ": expected " + std::to_string(kMinGridSize) + ".." +
                     std::to_string(kMaxGridSize) + " voxels along the longest side, got " +
                     std::to_string(n));
}

}  // namespace topopose
