/** \file voxel_grid.h
 * \brief The dense occupancy grid every stage works on: dims, origin (the
 * world position of the centre of voxel (0,0,0)), cubic voxel size, one byte
 * of occupancy per voxel, and index <-> lattice <-> world conversions.
 * No PCL here: see voxel_grid_pcl.h for point-cloud conversions.
 */
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace topopose {

/** \brief Dense 3D occupancy grid on a cubic lattice.
 *
 * Voxel (x, y, z) has its centre at origin + voxel_size * (x, y, z); its
 * linear index is x + nx * (y + ny * z) (x fastest). Values are 0 (empty) or
 * non-zero (occupied); stages that need more than occupancy keep their own
 * arrays of the same size and index.
 */
class VoxelGrid {
 public:
  VoxelGrid() = default;
  /** \brief An empty grid of the given dims; throws std::invalid_argument on
   * non-positive dims or voxel size. */
  VoxelGrid(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin, double voxel_size);

  /** \brief The range of n, voxels along a volume's longest side, for every
   * hull source and command: fewer than 8 leaves no limb two voxels thick,
   * more than 1024 is gigabytes of voxels. */
  static constexpr int kMinGridSize = 8;
  static constexpr int kMaxGridSize = 1024;  ///< largest n (see kMinGridSize)
  /** \brief InputError unless kMinGridSize <= n <= kMaxGridSize; `what`
   * names the setting ("--grid", "grid size"). */
  static void checkGridSize(int n, const std::string& what);

  /** \brief The grid of the box [min, max] with n voxels along its longest
   * side, cubic voxels, the other sides rounded up (ALGORITHMS.md section 1).
   * Voxel centres start half a voxel inside min. */
  static VoxelGrid fromBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max, int n);

  const Eigen::Vector3i& dims() const { return dims_; }  ///< voxels along x, y, z
  int nx() const { return dims_.x(); }  ///< voxels along x
  int ny() const { return dims_.y(); }  ///< voxels along y
  int nz() const { return dims_.z(); }  ///< voxels along z
  std::size_t size() const { return data_.size(); }  ///< nx * ny * nz
  const Eigen::Vector3d& origin() const { return origin_; }  ///< world position of the centre of voxel (0,0,0)
  double voxelSize() const { return voxel_size_; }  ///< voxel edge (world units, metres)
  /** \brief World position of the minimum corner of the grid (half a voxel
   * before the centre of voxel (0,0,0)). */
  Eigen::Vector3d minCorner() const;
  /** \brief World position of the maximum corner of the grid. */
  Eigen::Vector3d maxCorner() const;

  /** \brief True when (x, y, z) lies inside the grid. */
  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims_.x() && y < dims_.y() && z < dims_.z();
  }
  bool contains(const Eigen::Vector3i& v) const { return contains(v.x(), v.y(), v.z()); }  ///< contains(x, y, z)
  /** \brief Linear index of a voxel (x fastest, then y, then z); no bounds
   * check. */
  std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(y) + static_cast<std::size_t>(dims_.y()) * z);
  }
  std::size_t index(const Eigen::Vector3i& v) const { return index(v.x(), v.y(), v.z()); }  ///< index(x, y, z)
  Eigen::Vector3i coords(std::size_t index) const;  ///< lattice coordinates of a linear index

  /** \brief World position of the centre of a voxel. */
  Eigen::Vector3d toWorld(const Eigen::Vector3i& v) const {
    return origin_ + voxel_size_ * v.cast<double>();
  }
  Eigen::Vector3d toWorld(std::size_t index) const { return toWorld(coords(index)); }  ///< world centre of a voxel by linear index
  /** \brief Lattice coordinates of the voxel whose centre is nearest to p
   * (may lie outside the grid: check with contains()). */
  Eigen::Vector3i toVoxel(const Eigen::Vector3d& p) const;

  std::uint8_t at(int x, int y, int z) const { return data_[index(x, y, z)]; }  ///< occupancy (0 empty, else occupied); no bounds check
  std::uint8_t at(const Eigen::Vector3i& v) const { return data_[index(v)]; }  ///< at(x, y, z)
  /** \brief Occupancy, 0 for coordinates outside the grid. */
  std::uint8_t get(int x, int y, int z) const { return contains(x, y, z) ? at(x, y, z) : 0; }
  void set(int x, int y, int z, std::uint8_t value) { data_[index(x, y, z)] = value; }  ///< sets a voxel; no bounds check
  void set(const Eigen::Vector3i& v, std::uint8_t value) { data_[index(v)] = value; }  ///< set(x, y, z, value)
  std::uint8_t operator[](std::size_t i) const { return data_[i]; }  ///< occupancy by linear index
  std::uint8_t& operator[](std::size_t i) { return data_[i]; }  ///< occupancy by linear index, writable

  std::vector<std::uint8_t>& data() { return data_; }  ///< the voxels in index order, writable
  const std::vector<std::uint8_t>& data() const { return data_; }  ///< the voxels in index order

  /** \brief Number of occupied voxels. */
  std::size_t count() const;
  bool empty() const { return count() == 0; }  ///< no occupied voxel
  void clear();  ///< empties every voxel (dims and lattice kept)
  /** \brief The same occupancy with k empty voxels added on every side (the
   * world positions of the voxels do not move). */
  VoxelGrid padded(int k) const;
  /** \brief The smallest box [lo, hi] (lattice coordinates, inclusive)
   * holding every occupied voxel; false (lo, hi untouched) on an empty grid.
   * Scans row by row with a byte search: cheap on a large, mostly empty grid. */
  bool occupiedBounds(Eigen::Vector3i& lo, Eigen::Vector3i& hi) const;
  /** \brief The box [lo, hi] of the lattice (inclusive; it may reach beyond
   * the grid, where voxels are empty) as a grid of its own, at the same world
   * positions. */
  VoxelGrid cropped(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) const;
  /** \brief True when any occupied voxel lies on the outer layer of the grid. */
  bool touchesBorder() const;

  bool operator==(const VoxelGrid& o) const;  ///< same dims, lattice and voxels
  bool operator!=(const VoxelGrid& o) const { return !(*this == o); }  ///< not operator==

 private:
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double voxel_size_ = 1.0;
  std::vector<std::uint8_t> data_;
};

}  // namespace topopose
