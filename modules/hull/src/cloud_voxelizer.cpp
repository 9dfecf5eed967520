#include "topopose/hull/cloud_voxelizer.h"

#include "topopose/common/error.h"
#include "topopose/common/voxel_grid_pcl.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/postprocess.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>
#include <sstream>

namespace topopose::hull {

namespace {
bool finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
}  // namespace

void CloudVoxelizer::setGridSize(int n) {
  VoxelGrid::checkGridSize(n, "grid size");
  grid_size_ = n;
}

void CloudVoxelizer::setCropBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  if (!((max - min).minCoeff() > 0)) {
    std::ostringstream m;
    m << "crop box [" << min.transpose() << "] .. [" << max.transpose()
      << "]: max must be greater than min on every axis";
    throw InputError(m.str());
  }
  crop_ = std::make_pair(min, max);
}

int markLargePlanes(const pcl::PointCloud<pcl::PointXYZ>& cloud, double distance,
                    std::vector<char>& on_plane, double min_share, int max_planes) {
  on_plane.assign(cloud.size(), 0);
  auto shared = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(cloud);
  pcl::Indices left(cloud.size());
  std::iota(left.begin(), left.end(), 0);
  const double need = min_share * static_cast<double>(cloud.size());
  int planes = 0;
  while (planes < max_planes && left.size() >= 3 && static_cast<double>(left.size()) >= need) {
    // The plane is found on at most 20000 of the points left (evenly
    // chosen), its inliers among all of them. random = false: PCL seeds its
    // sampler with a constant.
    pcl::Indices sample;
    const std::size_t step = std::max<std::size_t>(1, left.size() / 20000);
    for (std::size_t i = 0; i < left.size(); i += step) sample.push_back(left[i]);
    auto model = std::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(shared, sample, false);
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, distance);
    ransac.setMaxIterations(500);
    if (!ransac.computeModel()) break;
    Eigen::VectorXf coefficients;
    ransac.getModelCoefficients(coefficients);
    model->setIndices(left);
    pcl::Indices inliers;
    model->selectWithinDistance(coefficients, distance, inliers);
    if (static_cast<double>(inliers.size()) < need) break;
    for (int i : inliers) on_plane[static_cast<std::size_t>(i)] = 1;
    pcl::Indices rest;
    for (int i : left)
      if (!on_plane[static_cast<std::size_t>(i)]) rest.push_back(i);
    left.swap(rest);
    ++planes;
  }
  return planes;
}

double medianSpacing(const pcl::PointCloud<pcl::PointXYZ>& cloud, std::size_t samples) {
  // Each position once: overlapping sensors, or a file merged with itself,
  // repeat points, and a repeat's nearest neighbour (itself, at 0) would
  // shrink the spacing, the closing and the hull.
  std::vector<std::array<float, 3>> unique;
  unique.reserve(cloud.size());
  for (const auto& p : cloud.points)
    if (finite(p)) unique.push_back({p.x, p.y, p.z});
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  auto pts = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pts->reserve(unique.size());
  for (const auto& p : unique) pts->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  if (pts->size() < 2) return 0.0;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(pts);
  const std::size_t n = pts->size();
  const std::size_t m = std::min(n, std::max<std::size_t>(1, samples));
  std::vector<double> d;
  std::vector<int> idx(2);
  std::vector<float> sq(2);
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = i * n / m;
    if (tree.nearestKSearch((*pts)[j], 2, idx, sq) == 2) d.push_back(std::sqrt(sq[1]));
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

namespace {

// How far from a plane a point is on it: a voxel of the grid the points
// span (the sensor's noise on a wall is of that order, and a subject's foot
// loses no more).
double planeDistance(const Eigen::Vector3d& span, int grid_size) {
  return std::max(span.maxCoeff() / grid_size, 1e-9);
}

// Marks the pixels of an organized cloud's depth image that lie on a large
// plane as unmeasured; returns the planes and the pixels.
template <class InCrop>
std::pair<int, std::size_t> dropPlanePixels(const pcl::PointCloud<pcl::PointXYZ>& input,
                                            cv::Mat& depth, const InCrop& inCrop,
                                            int grid_size) {
  pcl::PointCloud<pcl::PointXYZ> pts;
  std::vector<std::pair<int, int>> pixel;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const auto& p = input.at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
      if (!(depth.at<float>(v, u) > 0) || !inCrop(p)) continue;
      pts.push_back(p);
      pixel.emplace_back(u, v);
      lo = lo.cwiseMin(Eigen::Vector3d(p.x, p.y, p.z));
      hi = hi.cwiseMax(Eigen::Vector3d(p.x, p.y, p.z));
    }
  if (pts.empty()) return {0, 0};
  std::vector<char> on;
  const int planes = markLargePlanes(pts, planeDistance(hi - lo, grid_size), on);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (on[i]) {
      depth.at<float>(pixel[i].second, pixel[i].first) = 0;
      ++dropped;
    }
  return {planes, dropped};
}

}  // namespace

void CloudVoxelizer::compute(VoxelGrid& output) {
  if (!input_) throw std::logic_error("CloudVoxelizer: setInputCloud before compute");
  used_depth_ = false;
  used_closing_ = 0;
  dropped_planes_ = 0;
  dropped_plane_points_ = 0;
  auto inCrop = [&](const pcl::PointXYZ& p) {
    if (!crop_) return true;
    const Eigen::Vector3d q(p.x, p.y, p.z);
    return (q.array() >= crop_->first.array()).all() && (q.array() <= crop_->second.array()).all();
  };

  if (organized_as_depth_ && input_->height > 1) {
    DepthCamera cam;
    cv::Mat depth;
    if (depthFromOrganizedCloud(*input_, cam, depth)) {
      if (drop_planes_)
        std::tie(dropped_planes_, dropped_plane_points_) =
            dropPlanePixels(*input_, depth, inCrop, grid_size_);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      const Eigen::Vector3d o = cam.camera.center();
      std::size_t n = 0;
      for (int v = 0; v < depth.rows; ++v)
        for (int u = 0; u < depth.cols; ++u) {
          const auto& p = input_->at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
          if (!(depth.at<float>(v, u) > 0) || !inCrop(p)) {
            depth.at<float>(v, u) = 0;
            continue;
          }
          const Eigen::Vector3d q(p.x, p.y, p.z);
          const Eigen::Vector3d back = q + thickness_ * (q - o).normalized();
          lo = lo.cwiseMin(q).cwiseMin(back);
          hi = hi.cwiseMax(q).cwiseMax(back);
          ++n;
        }
      if (n == 0) throw InputError("point cloud: no finite point" +
                                   std::string(crop_ ? " inside the crop box" : ""));
      DepthRig rig;
      rig.cameras.push_back(cam);
      if (crop_) {
        lo = crop_->first;
        hi = crop_->second;
      } else {
        const double pad = 1e-3 * (hi - lo).maxCoeff() + 1e-9;
        lo -= Eigen::Vector3d::Constant(pad);
        hi += Eigen::Vector3d::Constant(pad);
      }
      rig.volume_min = lo;
      rig.volume_max = hi;
      DepthHullSource src;
      src.setDepthRig(rig);
      src.setGridSize(grid_size_);
      src.setThickness(thickness_);
      src.setDepthMaps({depth});
      src.compute(output);
      used_depth_ = true;
      return;
    }
  }

  pcl::PointCloud<pcl::PointXYZ> pts;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : input_->points)
    if (finite(p) && inCrop(p)) {
      pts.push_back(p);
      lo = lo.cwiseMin(Eigen::Vector3d(p.x, p.y, p.z));
      hi = hi.cwiseMax(Eigen::Vector3d(p.x, p.y, p.z));
    }
  if (pts.empty())
    throw InputError("point cloud: no finite point" +
                     std::string(crop_ ? " inside the crop box" : ""));
  if (drop_planes_) {
    std::vector<char> on;
    dropped_planes_ = markLargePlanes(
        pts, planeDistance(crop_ ? Eigen::Vector3d(crop_->second - crop_->first) : Eigen::Vector3d(hi - lo), grid_size_),
        on);
    pcl::PointCloud<pcl::PointXYZ> kept;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (!on[i]) kept.push_back(pts[i]);
    dropped_plane_points_ = pts.size() - kept.size();
    if (kept.empty()) throw InputError("point cloud: every point lies on a large plane");
    pts.swap(kept);
    lo = Eigen::Vector3d::Constant(1e300);
    hi = -lo;
    for (const auto& p : pts) {
      lo = lo.cwiseMin(Eigen::Vector3d(p.x, p.y, p.z));
      hi = hi.cwiseMax(Eigen::Vector3d(p.x, p.y, p.z));
    }
  }
  if (crop_) {
    lo = crop_->first;
    hi = crop_->second;
  }
  double longest = (hi - lo).maxCoeff();
  if (!(longest > 0)) longest = 1.0;  // a single point
  const double s = longest / grid_size_;
  int k = closing_;
  if (k < 0) {
    // Bridge the gaps between neighbouring samples: a closing of radius k
    // fills gaps of up to 2k voxels.
    const double spacing = medianSpacing(pts);
    k = std::max(1, static_cast<int>(std::ceil(spacing / s)));
    k = std::min(k, std::max(1, grid_size_ / 10));
  }
  used_closing_ = k;
  if (crop_) {
    output = VoxelGrid::fromBox(lo, hi, grid_size_);
  } else {
    // Margin so that the closing and the fill see free space all round.
    const int m = k + 1;
    const Eigen::Vector3d ext = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(s));
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    const Eigen::Vector3d half = 0.5 * ext + Eigen::Vector3d::Constant(m * s);
    output = VoxelGrid::fromBox(c - half, c + half, grid_size_ + 2 * m);
  }
  for (const auto& p : pts) {
    const Eigen::Vector3i v = output.toVoxel(Eigen::Vector3d(p.x, p.y, p.z));
    if (output.contains(v)) output.set(v, 1);
  }
  if (fill_)
    closeAndFill(output, k);
  else if (k > 0)
    closeHull(output, k);
}

void CloudVoxelizer::compute(Cloud& output) {
  VoxelGrid grid;
  compute(grid);
  toPointCloud(grid, output);
}

}  // namespace topopose::hull
