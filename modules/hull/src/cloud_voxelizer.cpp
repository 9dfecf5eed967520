#include "topopose/hull/cloud_voxelizer.h"

#include "topopose/common/error.h"
#include "topopose/common/voxel_grid_pcl.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/postprocess.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <climits>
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

namespace {
// True when at most 2% of the points off the plane (and off the planes
// already found) lie beyond it on its far side: the floor under a scene, a
// wall behind it.
bool sceneOnOneSide(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<char>& on_plane,
                    const std::vector<char>& in, const Eigen::VectorXf& plane, double distance) {
  std::size_t above = 0, below = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (on_plane[i] || in[i]) continue;
    const auto& p = cloud[i];
    const double d = plane[0] * p.x + plane[1] * p.y + plane[2] * p.z + plane[3];
    above += d > distance;
    below += d < -distance;
  }
  return 50 * std::min(above, below) <= above + below;
}
}  // namespace

int markLargePlanes(const pcl::PointCloud<pcl::PointXYZ>& cloud, double distance,
                    std::vector<char>& on_plane, double min_share, int max_planes) {
  on_plane.assign(cloud.size(), 0);
  auto shared = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(cloud);
  pcl::Indices left(cloud.size());
  std::iota(left.begin(), left.end(), 0);
  const double need = min_share * static_cast<double>(cloud.size());
  int planes = 0;
  // A plane through the subjects (the fronts of people standing in a row)
  // can hold as many points as a wall; a room's plane has the scene on one
  // side. A plane that is not one is set aside, and the search goes on.
  for (int tries = 0; planes < max_planes && tries < 2 * max_planes && left.size() >= 3 &&
                      static_cast<double>(left.size()) >= need;
       ++tries) {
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
    std::vector<char> in(cloud.size(), 0);
    for (int i : inliers) in[static_cast<std::size_t>(i)] = 1;
    const bool room = sceneOnOneSide(cloud, on_plane, in, coefficients, distance);
    pcl::Indices rest;
    for (int i : left)
      if (!in[static_cast<std::size_t>(i)]) rest.push_back(i);
    left.swap(rest);
    if (!room) continue;
    for (int i : inliers) on_plane[static_cast<std::size_t>(i)] = 1;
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
std::pair<int, std::size_t> dropPlanePixels(const pcl::PointCloud<pcl::PointXYZ>& input,
                                            cv::Mat& depth, int grid_size) {
  pcl::PointCloud<pcl::PointXYZ> pts;
  std::vector<std::pair<int, int>> pixel;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const auto& p = input.at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
      if (!(depth.at<float>(v, u) > 0)) continue;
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

namespace {

using Box = std::pair<Eigen::Vector3d, Eigen::Vector3d>;

bool inBox(const pcl::PointXYZ& p, const std::optional<Box>& box) {
  if (!box) return true;
  const Eigen::Vector3d q(p.x, p.y, p.z);
  return (q.array() >= box->first.array()).all() && (q.array() <= box->second.array()).all();
}

}  // namespace

// The points of the frame as they will be voxelised, whatever the volume:
// finite, in the crop box, off the large planes; an organized cloud as its
// sensor's depth image.
struct CloudVoxelizer::Prepared {
  bool depth = false;
  DepthCamera camera;
  cv::Mat depth_map;                // CV_32F, 0 = no point
  pcl::PointCloud<pcl::PointXYZ> points;  // unorganized input
  std::vector<Eigen::Vector3d> edge;      // depth: the points at the edge of the view
};

CloudVoxelizer::Prepared CloudVoxelizer::prepare() {
  Prepared prep;
  if (organized_as_depth_ && input_->height > 1 &&
      depthFromOrganizedCloud(*input_, prep.camera, prep.depth_map)) {
    prep.depth = true;
    cv::Mat& depth = prep.depth_map;
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u)
        if (!inBox(input_->at(static_cast<std::size_t>(u), static_cast<std::size_t>(v)), crop_))
          depth.at<float>(v, u) = 0;
    // The view's edge: within 2% of the image size of the rectangle that
    // holds every measured pixel (a sensor's outer rows and columns are
    // often blank), before the planes go.
    const cv::Mat valid = depth > 0;
    const cv::Rect r = cv::countNonZero(valid) ? cv::boundingRect(valid) : cv::Rect();
    if (drop_planes_)
      std::tie(dropped_planes_, dropped_plane_points_) =
          dropPlanePixels(*input_, depth, grid_size_);
    const int band = std::max(2, (depth.cols + depth.rows) / 100);
    for (int v = r.y; v < r.y + r.height; ++v)
      for (int u = r.x; u < r.x + r.width; ++u) {
        if (!(depth.at<float>(v, u) > 0)) continue;
        if (u - r.x < band || r.x + r.width - 1 - u < band || v - r.y < band ||
            r.y + r.height - 1 - v < band) {
          const auto& p = input_->at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
          prep.edge.emplace_back(p.x, p.y, p.z);
        }
      }
    return prep;
  }
  pcl::PointCloud<pcl::PointXYZ>& pts = prep.points;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : input_->points)
    if (finite(p) && inBox(p, crop_)) {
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
  }
  return prep;
}

void CloudVoxelizer::voxelize(const Prepared& prep, const std::optional<Box>& box, int margin,
                              VoxelGrid& output) {
  const char* where = &box == &crop_ && box ? " inside the crop box" : box ? " inside the subject's box" : "";
  if (prep.depth) {
    cv::Mat depth = prep.depth_map.clone();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    const Eigen::Vector3d o = prep.camera.camera.center();
    std::size_t n = 0;
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u) {
        const auto& p = input_->at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
        if (!(depth.at<float>(v, u) > 0) || !inBox(p, box)) {
          depth.at<float>(v, u) = 0;
          continue;
        }
        const Eigen::Vector3d q(p.x, p.y, p.z);
        const Eigen::Vector3d back = q + thickness_ * (q - o).normalized();
        lo = lo.cwiseMin(q).cwiseMin(back);
        hi = hi.cwiseMax(q).cwiseMax(back);
        ++n;
      }
    if (n == 0) throw InputError(std::string("point cloud: no finite point") + where);
    DepthRig rig;
    rig.cameras.push_back(prep.camera);
    if (box) {
      lo = box->first;
      hi = box->second;
    } else {
      const double ext = (hi - lo).maxCoeff();
      const double pad = 1e-3 * ext + 1e-9 + margin * ext / grid_size_;
      lo -= Eigen::Vector3d::Constant(pad);
      hi += Eigen::Vector3d::Constant(pad);
    }
    rig.volume_min = lo;
    rig.volume_max = hi;
    DepthHullSource src;
    src.setDepthRig(rig);
    src.setGridSize(grid_size_);
    src.setThickness(thickness_);
    src.setShapedThickness(shaped_);
    src.setDepthMaps({depth});
    src.compute(output);
    used_depth_ = true;
    return;
  }

  pcl::PointCloud<pcl::PointXYZ> pts;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : prep.points)
    if (inBox(p, box)) {
      pts.push_back(p);
      lo = lo.cwiseMin(Eigen::Vector3d(p.x, p.y, p.z));
      hi = hi.cwiseMax(Eigen::Vector3d(p.x, p.y, p.z));
    }
  if (pts.empty()) throw InputError(std::string("point cloud: no finite point") + where);
  if (box) {
    lo = box->first;
    hi = box->second;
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
  if (box) {
    output = VoxelGrid::fromBox(lo, hi, grid_size_);
  } else {
    // Margin so that the closing and the fill see free space all round.
    const int m = k + 1 + margin;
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

std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> subjectBox(
    const VoxelGrid& scene, const std::vector<Eigen::Vector3d>& edge, int* subjects, int margin) {
  std::vector<int> labels;
  std::vector<std::size_t> sizes;
  const int n = label26(scene, labels, sizes);
  // A shape that holds a point at the edge of the view is cut by it: the
  // room's remains (a wall, furniture at the edge of the view), not a
  // subject.
  std::vector<char> cut(static_cast<std::size_t>(n) + 1, 0);
  std::vector<Eigen::Vector3i> lo(static_cast<std::size_t>(n) + 1, Eigen::Vector3i::Constant(INT_MAX)),
      hi(static_cast<std::size_t>(n) + 1, Eigen::Vector3i::Constant(INT_MIN));
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const int l = labels[i];
    if (!l) continue;
    const Eigen::Vector3i c = scene.coords(i);
    const auto li = static_cast<std::size_t>(l);
    lo[li] = lo[li].cwiseMin(c);
    hi[li] = hi[li].cwiseMax(c);
  }
  for (const Eigen::Vector3d& p : edge) {
    const Eigen::Vector3i c = scene.toVoxel(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
          if (scene.contains(q)) cut[static_cast<std::size_t>(labels[scene.index(q)])] = 1;
        }
  }
  int best = 0;
  for (int l = 1; l <= n; ++l)
    if (!cut[static_cast<std::size_t>(l)] &&
        (!best || sizes[static_cast<std::size_t>(l)] > sizes[static_cast<std::size_t>(best)]))
      best = l;
  if (subjects) {
    *subjects = 0;
    for (int l = 1; best && l <= n; ++l)
      if (!cut[static_cast<std::size_t>(l)] &&
          sizes[static_cast<std::size_t>(l)] * 10 >= sizes[static_cast<std::size_t>(best)])
        ++*subjects;
  }
  if (!best) return std::nullopt;
  const auto b = static_cast<std::size_t>(best);
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant((margin + 0.5) * scene.voxelSize());
  return std::make_pair(Eigen::Vector3d(scene.toWorld(lo[b]) - grow),
                        Eigen::Vector3d(scene.toWorld(hi[b]) + grow));
}

std::string CloudVoxelizer::sceneSummary() const {
  if (!drop_planes_) return "";
  std::ostringstream s;
  s << dropped_planes_ << " large plane(s) dropped; ";
  const char* where = used_depth_ ? " away from the edge of the view" : "";
  if (!subject_box_) {
    s << "every shape left reaches the edge of the view, so none was taken as the subject";
  } else {
    const auto& [lo, hi] = *subject_box_;
    s << subjects_ << " subject(s)" << where << ", the largest kept, in its box " << lo.x() << ","
      << lo.y() << "," << lo.z() << "," << hi.x() << "," << hi.y() << "," << hi.z();
  }
  return s.str();
}

void CloudVoxelizer::compute(VoxelGrid& output) {
  if (!input_) throw std::logic_error("CloudVoxelizer: setInputCloud before compute");
  used_depth_ = false;
  used_closing_ = 0;
  dropped_planes_ = 0;
  dropped_plane_points_ = 0;
  subjects_ = 0;
  subject_box_.reset();
  const Prepared prep = prepare();
  if (!focus_ || crop_) {
    voxelize(prep, crop_, 0, output);
    return;
  }
  // The scene at the grid, with room all round, then the largest subject
  // that does not reach its edge at the grid again, in a box of its own.
  constexpr int kMargin = 2;  // voxels of the scene's grid
  voxelize(prep, std::nullopt, kMargin, output);
  subject_box_ = hull::subjectBox(output, prep.edge, &subjects_, kMargin);
  if (subject_box_) voxelize(prep, subject_box_, 0, output);
}

void CloudVoxelizer::compute(Cloud& output) {
  VoxelGrid grid;
  compute(grid);
  toPointCloud(grid, output);
}

}  // namespace topopose::hull
