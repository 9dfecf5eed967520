#include "topopose/io/volume_io.h"

#include "topopose/io/cloud_io.h"

#include "topopose/common/error.h"
#include "topopose/common/voxel_grid_pcl.h"
#include "topopose/io/files.h"
#include "topopose/io/size_checks.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace topopose::io {

namespace {

// The declaration: "topopose lattice voxel_size S origin X Y Z dims NX NY NZ".
constexpr const char* kLatticeTag = "topopose lattice";
// Header lines read at most (a PCD header has about 11, a PLY's a few more).
constexpr int kMaxHeaderLines = 200;
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
// The grid a header may declare (allocated before any point is read): a
// side of at most 2048 voxels, 2^28 voxels (256 MB) in all; topopose's own
// grids have at most VoxelGrid::kMaxGridSize (1024) along their longest
// side. A volume read on a voxel
// size given has the same bound in all (fuzz_volume: three points 1500 apart
// on voxels of 0.05 asked for 1.5e9 voxels).
constexpr int kMaxLatticeSide = 2048;
constexpr double kMaxLatticeVoxels = 268435456.0;
// How far from a lattice node a voxel centre may be, in voxels: PCD stores
// float32 coordinates (7 digits), far finer than this.
constexpr double kOffLattice = 0.1;

std::string latticeLine(const VoxelGrid& g) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s voxel_size %.17g origin %.17g %.17g %.17g dims %d %d %d",
                kLatticeTag, g.voxelSize(), g.origin().x(), g.origin().y(), g.origin().z(),
                g.nx(), g.ny(), g.nz());
  return buf;
}

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(6);  // float32 coordinates: more digits would be noise
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace

void writeVolume(const VoxelGrid& grid, const std::string& path, bool ascii) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  toPointCloud(grid, cloud);
  writeAtomicWith(path, [&](const std::string& tmp) {
    pcl::PCDWriter writer;
    // PCL refuses to write an empty cloud in binary; an empty volume is valid.
    const int rc = cloud.empty() || ascii ? writer.writeASCII(tmp, cloud, 8)
                                          : writer.writeBinary(tmp, cloud);
    if (rc != 0) throw InputError(path + ": cannot write the PCD file");
    // The lattice goes after PCL's first comment line; PCL skips comments.
    std::string bytes;
    {
      std::ifstream in(tmp, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::size_t eol = bytes.find('\n');
    if (bytes.rfind("#", 0) != 0 || eol == std::string::npos)
      throw InputError(path + ": unexpected PCD header from PCL");
    bytes.insert(eol + 1, "# " + latticeLine(grid) + "\n");
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw InputError(path + ": cannot write the PCD file");
  });
}

std::optional<VolumeLattice> readVolumeLattice(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  // The header only, in bounded memory whatever the file holds.
  std::string head(kMaxHeaderBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::istringstream lines(head);
  std::string line;
  for (int n = 0; n < kMaxHeaderLines && std::getline(lines, line); ++n) {
    if (line.rfind("DATA", 0) == 0 || line.rfind("end_header", 0) == 0) break;
    const std::size_t at = line.find(kLatticeTag);
    const bool comment = line.rfind("#", 0) == 0 || line.rfind("comment", 0) == 0;
    if (!comment || at == std::string::npos) continue;
    std::istringstream s(line.substr(at + std::string(kLatticeTag).size()));
    std::string k1, k2, k3;
    VolumeLattice l;
    s >> k1 >> l.voxel_size >> k2 >> l.origin.x() >> l.origin.y() >> l.origin.z() >> k3 >>
        l.dims.x() >> l.dims.y() >> l.dims.z();
    if (!s || k1 != "voxel_size" || k2 != "origin" || k3 != "dims" || !(l.voxel_size > 0) ||
        !std::isfinite(l.voxel_size) || !l.origin.allFinite() || l.dims.minCoeff() < 1 ||
        l.dims.maxCoeff() > kMaxLatticeSide ||
        static_cast<double>(l.dims.x()) * l.dims.y() * l.dims.z() > kMaxLatticeVoxels)
      throw InputError(path + ": malformed lattice in its header (expected \"" + kLatticeTag +
                       " voxel_size S origin X Y Z dims NX NY NZ\", S > 0, each N 1 to " +
                       std::to_string(kMaxLatticeSide) + ", at most " +
                       std::to_string(static_cast<long long>(kMaxLatticeVoxels)) +
                       " voxels), got \"" + line + "\"");
    return l;
  }
  return std::nullopt;
}

VoxelGrid readVolume(const std::string& path, std::optional<double> voxel_size,
                     const std::optional<Eigen::Vector3d>& origin, int pad) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  checkCloudSizes(path);  // before PCL allocates what the header declares
  const std::optional<VolumeLattice> lattice = readVolumeLattice(path);
  if (voxel_size && (!(*voxel_size > 0) || !std::isfinite(*voxel_size)))
    throw InputError(path + ": the voxel size must be a positive number, got " + num(*voxel_size));
  if (lattice) {
    // Within 1e-5: a size printed with six digits (as the commands print it) agrees.
    if (voxel_size && std::abs(*voxel_size - lattice->voxel_size) > 1e-5 * lattice->voxel_size)
      throw InputError(path + ": its lattice (from its header) has voxel size " +
                       num(lattice->voxel_size) + ", not " + num(*voxel_size) + " as asked");
    if (origin) {
      const Eigen::Vector3d q = (*origin - lattice->origin) / lattice->voxel_size;
      if ((q - q.array().round().matrix()).cwiseAbs().maxCoeff() > 1e-3)
        throw InputError(path + ": its lattice (from its header) goes through " +
                         vec(lattice->origin) + ", not through " + vec(*origin) + " as asked");
    }
  } else if (!voxel_size) {
    throw InputError(path + ": the file does not declare its lattice (no \"" + kLatticeTag +
                     "\" header line, so not written by topopose): give its voxel size");
  }
  // The points as every cloud is read: PCL's reader into its blob, whose
  // data is checked against the header before the conversion (PCL's
  // templated read converts an ASCII body shorter than its header past the
  // end of its data: fuzz_volume, heap-buffer-overflow).
  const pcl::PointCloud<pcl::PointXYZ> cloud = readCloud(path);

  VoxelGrid grid;
  try {
    grid = lattice ? VoxelGrid(lattice->dims, lattice->origin, lattice->voxel_size)
                   : fromPointCloud(cloud, *voxel_size, origin, pad, kMaxLatticeVoxels);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  // Every point on a node of the lattice, inside the grid.
  const double s = grid.voxelSize();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = (p - grid.origin()) / s;
    if (q.cwiseAbs().maxCoeff() > 1e8)
      throw InputError(path + ": point " + std::to_string(i) + " " + vec(p) + " is far outside its grid");
    const Eigen::Vector3d r = q.array().round().matrix();
    const double off = (q - r).cwiseAbs().maxCoeff();
    if (off > kOffLattice)
      throw InputError(path + ": point " + std::to_string(i) + " " + vec(p) + " is " + num(off) +
                       " voxel off the lattice of voxel size " + num(s) + " through " +
                       vec(grid.origin()) +
                       ": not a voxel centre (a wrong voxel size or origin, or not a volume)");
    const Eigen::Vector3i v = r.cast<int>();
    if (!grid.contains(v))
      throw InputError(path + ": point " + std::to_string(i) + " " + vec(p) +
                       " is outside the grid its header declares");
    grid.set(v, 1);
  }
  if (grid.count() == 0) throw InputError(path + ": the point cloud has no finite point");
  return grid;
}

}  // namespace topopose::io
