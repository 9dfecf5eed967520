#include "topopose/hull/depth_hull.h"

#include "topopose/common/error.h"
#include "topopose/common/parallel.h"
#include "topopose/common/voxel_grid_pcl.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace topopose::hull {

namespace {
// Two neighbouring depths on one surface: no depth edge between them.
bool continuous(float a, float b) {
  return std::abs(a - b) <= std::max(0.02f, 0.03f * std::min(a, b));
}
}  // namespace

cv::Mat filterDepth(const cv::Mat& depth) {
  const int h = depth.rows, w = depth.cols;
  cv::Mat filled = depth.clone();
  std::vector<float> near;
  auto around = [&](const cv::Mat& d, int v, int u, float ref) {
    near.clear();
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        const int vv = v + dv, uu = u + du;
        if ((!dv && !du) || vv < 0 || uu < 0 || vv >= h || uu >= w) continue;
        const float q = d.at<float>(vv, uu);
        if (q > 0 && (!(ref > 0) || continuous(q, ref))) near.push_back(q);
      }
  };
  auto median = [&near] {
    std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(near.size() / 2), near.end());
    return near[near.size() / 2];
  };
  // 1. A pixel with no return among at least 5 measured neighbours of one
  // surface (their spread within a depth edge) is a hole: their median.
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (depth.at<float>(v, u) > 0) continue;
      around(depth, v, u, 0.0f);
      if (near.size() < 5) continue;
      const auto [lo, hi] = std::minmax_element(near.begin(), near.end());
      if (continuous(*lo, *hi)) filled.at<float>(v, u) = median();
    }
  // 2. Each measured pixel: the median of itself and its neighbours on its
  // surface; 3. a pixel with fewer than 2 such neighbours flies between two
  // surfaces (or is alone): no return.
  cv::Mat out(h, w, CV_32F, cv::Scalar(0));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float d = filled.at<float>(v, u);
      if (!(d > 0)) continue;
      around(filled, v, u, d);
      if (near.size() < 2) continue;
      near.push_back(d);
      out.at<float>(v, u) = median();
    }
  return out;
}

cv::Mat shapedThickness(const cv::Mat& depth, const Camera& cam, double cap) {
  const int h = depth.rows, w = depth.cols;
  // The silhouette of each surface: measured pixels, cut along depth edges.
  cv::Mat inside(h, w, CV_8U, cv::Scalar(0));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float d = depth.at<float>(v, u);
      if (!(d > 0)) continue;
      bool edge = false;
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4 && !edge; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const float q = depth.at<float>(vv, uu);
        edge = q > 0 && !continuous(d, q);
      }
      if (!edge) inside.at<std::uint8_t>(v, u) = 255;
    }
  cv::Mat e;  // pixels to the silhouette's edge
  cv::distanceTransform(inside, e, cv::DIST_L2, cv::DIST_MASK_5);
  // The local radius: the largest disc inside the silhouette that holds the
  // pixel (discs centred on the local maxima of the distance suffice).
  cv::Mat radius(h, w, CV_32F, cv::Scalar(0));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float r = e.at<float>(v, u);
      if (!(r > 0)) continue;
      bool peak = true;
      for (int dv = -1; dv <= 1 && peak; ++dv)
        for (int du = -1; du <= 1 && peak; ++du) {
          const int vv = v + dv, uu = u + du;
          if (vv >= 0 && uu >= 0 && vv < h && uu < w && e.at<float>(vv, uu) > r) peak = false;
        }
      if (!peak) continue;
      const int ri = static_cast<int>(std::ceil(r));
      for (int vv = std::max(0, v - ri); vv <= std::min(h - 1, v + ri); ++vv)
        for (int uu = std::max(0, u - ri); uu <= std::min(w - 1, u + ri); ++uu)
          if ((uu - u) * (uu - u) + (vv - v) * (vv - v) <= r * r) {
            float& R = radius.at<float>(vv, uu);
            R = std::max(R, r);
          }
    }
  // Round limbs: a pixel e from the edge of a limb of radius R sees a chord
  // of 2 sqrt(2 R e - e^2) through it; pixels to world units at its depth.
  const double f = 0.5 * (cam.K(0, 0) + cam.K(1, 1));
  cv::Mat t(h, w, CV_32F, cv::Scalar(0));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float d = depth.at<float>(v, u);
      if (!(d > 0)) continue;
      const double ei = e.at<float>(v, u) + 0.5;
      const double R = std::max<double>(radius.at<float>(v, u) + 0.5, ei);
      const double chord = 2.0 * std::sqrt(std::max(0.0, 2.0 * R * ei - ei * ei));
      t.at<float>(v, u) = static_cast<float>(std::min(cap, chord * d / f));
    }
  return t;
}

void DepthHullSource::setDepthRig(const DepthRig& rig) {
  if (rig.cameras.empty()) throw InputError("DepthHullSource: the depth rig has no camera");
  rig_ = rig;
  has_rig_ = true;
  depth_.clear();
  volume_cache_.reset();
}

void DepthHullSource::setGridSize(int n) {
  VoxelGrid::checkGridSize(n, "grid size");
  grid_size_ = n;
}

void DepthHullSource::setThickness(double t) {
  if (!(t > 0) || !std::isfinite(t))
    throw InputError("thickness " + std::to_string(t) + ": expected a positive number");
  thickness_ = t;
}

void DepthHullSource::setDepthMaps(const std::vector<cv::Mat>& depth) {
  if (!has_rig_) throw std::logic_error("DepthHullSource: setDepthRig first");
  if (depth.size() != rig_.cameras.size())
    throw InputError("DepthHullSource: " + std::to_string(depth.size()) +
                     " depth images for a rig of " + std::to_string(rig_.cameras.size()) +
                     " cameras");
  std::vector<cv::Mat> maps(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const DepthCamera& dc = rig_.cameras[i];
    const Camera& c = dc.camera;
    if (depth[i].empty() || depth[i].channels() != 1)
      throw InputError("depth camera " + c.name + ": expected a single-channel depth image");
    if (depth[i].cols != c.width || depth[i].rows != c.height)
      throw InputError("depth camera " + c.name + ": depth image is " +
                       std::to_string(depth[i].cols) + "x" + std::to_string(depth[i].rows) +
                       " but the rig declares image_size [" + std::to_string(c.width) + ", " +
                       std::to_string(c.height) + "]");
    cv::Mat f;
    depth[i].convertTo(f, CV_32F);
    for (int r = 0; r < f.rows; ++r) {
      float* p = f.ptr<float>(r);
      for (int u = 0; u < f.cols; ++u) {
        const float d = p[u];
        bool ok = std::isfinite(d) && d > 0.0f;
        if (ok && dc.depth_range) ok = d >= dc.depth_range->first && d <= dc.depth_range->second;
        if (!ok) p[u] = 0.0f;
      }
    }
    maps[i] = filter_ ? filterDepth(f) : f;
  }
  depth_ = std::move(maps);
  volume_cache_.reset();
}

void DepthHullSource::setDepthImages(const std::vector<cv::Mat>& raw) {
  if (!has_rig_) throw std::logic_error("DepthHullSource: setDepthRig first");
  if (raw.size() != rig_.cameras.size())
    throw InputError("DepthHullSource: " + std::to_string(raw.size()) +
                     " depth images for a rig of " + std::to_string(rig_.cameras.size()) +
                     " cameras");
  std::vector<cv::Mat> maps(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i].empty() || raw[i].depth() != CV_16U || raw[i].channels() != 1)
      throw InputError("depth camera " + rig_.cameras[i].camera.name +
                       ": expected a 16-bit single-channel depth image");
    raw[i].convertTo(maps[i], CV_32F, rig_.cameras[i].depth_scale);
  }
  setDepthMaps(maps);
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> DepthHullSource::volume() const {
  if (!has_rig_) throw std::logic_error("DepthHullSource: setDepthRig first");
  if (!rig_.auto_volume) return {rig_.volume_min, rig_.volume_max};
  if (volume_cache_) return *volume_cache_;
  if (depth_.size() != rig_.cameras.size())
    throw std::logic_error("DepthHullSource: an auto volume needs the depth images first");
  const auto box = autoVolume(rig_, depth_, rig_.auto_size);
  if (!box)
    throw InputError("volume {auto: nearest}: no foreground blob in the depth images (all "
                     "depths missing or outside depth_range?)");
  volume_cache_ = box;
  return *box;
}

VoxelGrid DepthHullSource::emptyGrid() const {
  const auto [lo, hi] = volume();
  return VoxelGrid::fromBox(lo, hi, grid_size_);
}

void DepthHullSource::compute(VoxelGrid& output) {
  if (!has_rig_) throw std::logic_error("DepthHullSource: setDepthRig before compute");
  if (depth_.size() != rig_.cameras.size())
    throw std::logic_error("DepthHullSource: setDepthImages or setDepthMaps before compute");
  output = emptyGrid();
  const VoxelGrid& g = output;
  const double s = g.voxelSize();
  struct Table {
    Eigen::Vector3d c0, cx, cy, cz;  // camera coordinates of voxel centres (affine in x, y, z)
    Eigen::Matrix3d K;
    double thickness;
    const Camera* cam;
    const cv::Mat* depth;
    const cv::Mat* thick;  // per pixel (shaped), or none: `thickness` everywhere
    double z_lo = 0, z_hi = 0;  // camera depths a voxel centre may have and still be inside
  };
  std::vector<Table> tabs;
  std::vector<cv::Mat> thick(rig_.cameras.size());
  for (std::size_t i = 0; i < rig_.cameras.size(); ++i) {
    const DepthCamera& dc = rig_.cameras[i];
    const Camera& c = dc.camera;
    Table t;
    t.c0 = c.R * g.origin() + c.t;
    t.cx = s * c.R.col(0);
    t.cy = s * c.R.col(1);
    t.cz = s * c.R.col(2);
    t.K = c.K;
    t.thickness = dc.thickness.value_or(thickness_);
    t.cam = &c;
    t.depth = &depth_[i];
    t.thick = nullptr;
    if (shaped_) {
      thick[i] = shapedThickness(depth_[i], c, t.thickness);
      t.thick = &thick[i];
    }
    tabs.push_back(t);
  }
  const double half = 0.5 * s;
  // The depths of the measured pixels bound where an inside voxel can be:
  // a row of voxels is tested only where its camera depth lies within them.
  for (Table& t : tabs) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int v = 0; v < t.depth->rows; ++v) {
      const float* dp = t.depth->ptr<float>(v);
      const float* tp = t.thick ? t.thick->ptr<float>(v) : nullptr;
      for (int u = 0; u < t.depth->cols; ++u) {
        if (!(dp[u] > 0.0f)) continue;
        lo = std::min(lo, static_cast<double>(dp[u]) - half);
        hi = std::max(hi, static_cast<double>(dp[u]) +
                              (tp ? static_cast<double>(tp[u]) : t.thickness));
      }
    }
    t.z_lo = lo;
    t.z_hi = hi;
  }
  // [x0, x1) of a row (y, z) outside which no camera sees a voxel centre
  // within its depths; one voxel of margin either side for rounding, the
  // test itself (inside) decides every voxel in the range.
  auto rowRange = [&](int y, int z, int& x0, int& x1) {
    const double n = g.nx();
    double lo = 0.0, hi = n;
    for (const Table& t : tabs) {
      const double a = ((t.c0 + z * t.cz) + y * t.cy).z(), b = t.cx.z();
      if (std::abs(b) < 1e-12) {
        if (!(a >= t.z_lo && a <= t.z_hi)) hi = lo;
        continue;
      }
      const double f0 = (t.z_lo - a) / b, f1 = (t.z_hi - a) / b;
      lo = std::max(lo, std::floor(std::min(f0, f1)) - 1.0);
      hi = std::min(hi, std::ceil(std::max(f0, f1)) + 2.0);
    }
    x0 = static_cast<int>(std::clamp(lo, 0.0, n));
    x1 = std::max(x0, static_cast<int>(std::clamp(hi, 0.0, n)));
  };

  auto inside = [&](const Table& t, int x, int y, int z) {
    const Eigen::Vector3d xc = ((t.c0 + z * t.cz) + y * t.cy) + x * t.cx;
    if (!(xc.z() > 0.0)) return false;
    int iu, iv;
    if (!t.cam->has_dist) {
      const Eigen::Vector3d h = t.K * xc;
      const double fu = std::floor(h.x() / h.z() + 0.5), fv = std::floor(h.y() / h.z() + 0.5);
      if (!(fu >= 0.0 && fv >= 0.0 && fu < t.cam->width && fv < t.cam->height)) return false;
      iu = static_cast<int>(fu);
      iv = static_cast<int>(fv);
    } else {
      const auto px = t.cam->pixel(g.toWorld(Eigen::Vector3i(x, y, z)));
      if (!px) return false;
      iu = px->x();
      iv = px->y();
    }
    const double d = t.depth->at<float>(iv, iu);
    if (!(d > 0.0)) return false;
    return xc.z() >= d - half &&
           xc.z() <= d + (t.thick ? static_cast<double>(t.thick->at<float>(iv, iu)) : t.thickness);
  };
  const int nthreads = threadCount(threads_);
  std::uint8_t* out = output.data().data();
  auto work = [&](int tid) {
    for (int z = tid; z < g.nz(); z += nthreads)
      for (int y = 0; y < g.ny(); ++y) {
        int x0, x1;
        rowRange(y, z, x0, x1);
        for (int x = 0; x < g.nx(); ++x) {
          bool in = x >= x0 && x < x1;
          for (std::size_t k = 0; k < tabs.size() && in; ++k) in = inside(tabs[k], x, y, z);
          out[g.index(x, y, z)] = in ? 1 : 0;
        }
      }
  };
  runOnThreads(nthreads, work);
}

void DepthHullSource::compute(pcl::PointCloud<pcl::PointXYZ>& output) {
  VoxelGrid grid;
  compute(grid);
  toPointCloud(grid, output);
}

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      parent[static_cast<std::size_t>(a)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
      a = parent[static_cast<std::size_t>(a)];
    }
    return a;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};


}  // namespace

std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> autoVolume(
    const DepthRig& rig, const std::vector<cv::Mat>& depth, double size) {
  double best_depth = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> best_points;
  std::size_t best_cam = 0;
  for (std::size_t ci = 0; ci < rig.cameras.size() && ci < depth.size(); ++ci) {
    const Camera& cam = rig.cameras[ci].camera;
    const cv::Mat& D = depth[ci];
    const int w = D.cols, h = D.rows;
    UnionFind uf(w * h);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float d = D.at<float>(v, u);
        if (!(d > 0.0f)) continue;
        if (u + 1 < w && D.at<float>(v, u + 1) > 0.0f && continuous(d, D.at<float>(v, u + 1)))
          uf.unite(v * w + u, v * w + u + 1);
        if (v + 1 < h && D.at<float>(v + 1, u) > 0.0f && continuous(d, D.at<float>(v + 1, u)))
          uf.unite(v * w + u, (v + 1) * w + u);
      }
    std::vector<std::vector<int>> blobs;
    std::vector<int> blob_of(static_cast<std::size_t>(w) * h, -1);
    for (int i = 0; i < w * h; ++i) {
      if (!(D.at<float>(i / w, i % w) > 0.0f)) continue;
      const int r = uf.find(i);
      if (blob_of[static_cast<std::size_t>(r)] < 0) {
        blob_of[static_cast<std::size_t>(r)] = static_cast<int>(blobs.size());
        blobs.emplace_back();
      }
      blobs[static_cast<std::size_t>(blob_of[static_cast<std::size_t>(r)])].push_back(i);
    }
    const std::size_t min_pixels = std::max<std::size_t>(20, static_cast<std::size_t>(w) * h / 1000);
    const Eigen::Matrix3d Kinv = cam.K.inverse();
    for (const auto& b : blobs) {
      if (b.size() < min_pixels) continue;
      std::vector<float> ds;
      ds.reserve(b.size());
      for (int i : b) ds.push_back(D.at<float>(i / w, i % w));
      const std::size_t k = ds.size() / 50;
      std::nth_element(ds.begin(), ds.begin() + static_cast<std::ptrdiff_t>(k), ds.end());
      const double near = ds[k];
      if (near >= best_depth) continue;
      best_depth = near;
      best_cam = ci;
      best_points.clear();
      // Only the near part of the blob: a hand held out is depth-continuous
      // with the arm and the body behind, which must not pull the cube away.
      for (int i : b) {
        const double d = D.at<float>(i / w, i % w);
        if (d > near + 0.5 * size) continue;
        const Eigen::Vector3d xc = Kinv * Eigen::Vector3d(i % w, i / w, 1.0) * d;
        best_points.push_back(cam.R.transpose() * (xc - cam.t));
      }
    }
  }
  if (best_points.empty()) return std::nullopt;
  // Seed at the centroid of the points near the nearest depth, then box
  // mean-shift: the centre moves to the mean of the points inside the cube.
  const Camera& cam0 = rig.cameras[best_cam].camera;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& p : best_points)
    if ((cam0.R * p + cam0.t).z() <= best_depth + 0.1 * size) {
      c += p;
      ++n;
    }
  if (n == 0) return std::nullopt;
  c /= static_cast<double>(n);
  const double half = 0.5 * size;
  for (int it = 0; it < 20; ++it) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    std::size_t k = 0;
    for (const auto& p : best_points)
      if ((p - c).cwiseAbs().maxCoeff() <= half) {
        m += p;
        ++k;
      }
    if (k == 0) break;
    m /= static_cast<double>(k);
    const double moved = (m - c).norm();
    c = m;
    if (moved < 1e-4 * size) break;
  }
  return std::make_pair(Eigen::Vector3d(c - Eigen::Vector3d::Constant(half)),
                        Eigen::Vector3d(c + Eigen::Vector3d::Constant(half)));
}

bool depthFromOrganizedCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, DepthCamera& camera,
                             cv::Mat& depth) {
  if (cloud.height <= 1 || cloud.width <= 1 ||
      cloud.size() != static_cast<std::size_t>(cloud.width) * cloud.height)
    return false;
  const Eigen::Matrix3d Rs = cloud.sensor_orientation_.cast<double>().normalized().toRotationMatrix();
  const Eigen::Vector3d o = cloud.sensor_origin_.head<3>().cast<double>();
  const Eigen::Matrix3d R = Rs.transpose();
  const Eigen::Vector3d t = -R * o;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  // Least squares u = fx * (x/z) + cx and v = fy * (y/z) + cy over the points.
  Eigen::Matrix2d Au = Eigen::Matrix2d::Zero(), Av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  depth = cv::Mat(h, w, CV_32F, cv::Scalar(0));
  std::size_t n = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const auto& p = cloud.at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Eigen::Vector3d xc = R * Eigen::Vector3d(p.x, p.y, p.z) + t;
      if (!(xc.z() > 0)) continue;
      const double a = xc.x() / xc.z(), b = xc.y() / xc.z();
      Au += Eigen::Vector2d(a, 1) * Eigen::RowVector2d(a, 1);
      bu += Eigen::Vector2d(a, 1) * u;
      Av += Eigen::Vector2d(b, 1) * Eigen::RowVector2d(b, 1);
      bv += Eigen::Vector2d(b, 1) * v;
      depth.at<float>(v, u) = static_cast<float>(xc.z());
      ++n;
    }
  if (n < 10 || std::abs(Au.determinant()) < 1e-12 || std::abs(Av.determinant()) < 1e-12)
    return false;
  const Eigen::Vector2d fu = Au.inverse() * bu, fv = Av.inverse() * bv;
  if (!(fu[0] > 0 && fv[0] > 0)) return false;
  double sq = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const auto& p = cloud.at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
      if (!(depth.at<float>(v, u) > 0)) continue;
      const Eigen::Vector3d xc = R * Eigen::Vector3d(p.x, p.y, p.z) + t;
      const double eu = fu[0] * xc.x() / xc.z() + fu[1] - u, ev = fv[0] * xc.y() / xc.z() + fv[1] - v;
      sq += eu * eu + ev * ev;
    }
  if (std::sqrt(sq / static_cast<double>(n)) > 1.0) return false;  // not a pinhole image
  camera = DepthCamera{};
  camera.camera.name = "organized cloud";
  camera.camera.width = w;
  camera.camera.height = h;
  camera.camera.K << fu[0], 0, fu[1], 0, fv[0], fv[1], 0, 0, 1;
  camera.camera.R = R;
  camera.camera.t = t;
  camera.depth_scale = 1.0;
  camera.depth = "";
  return true;
}

}  // namespace topopose::hull
