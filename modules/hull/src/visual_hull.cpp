#include "topopose/hull/visual_hull.h"

#include "topopose/common/error.h"
#include "topopose/common/parallel.h"
#include "topopose/common/voxel_grid_pcl.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

namespace topopose::hull {

namespace {

// Block edge of the top-level octree nodes (threads take whole blocks) and
// the node size (in voxels) below which voxels are tested one by one.
constexpr int kTopBlock = 16;
constexpr int kLeafVoxels = 64;
// Pixel rectangles are widened by this much so that rounding in the corner
// projections can never make a block test disagree with the voxel test.
constexpr double kRectEps = 1e-6;
// Pixel block of the summed-area tables (see buildSat).
constexpr int kSatBlock = 4;

struct CameraTable {
  // h(x, y, z) = ((h0 + z bz) + y by) + x bx: homogeneous image point of the
  // centre of voxel (x, y, z), always evaluated in this order.
  Eigen::Vector3d h0, bx, by, bz;
  double sign = 1.0;  // depth = sign * h.z (P matrices have an arbitrary scale)
  int width = 0, height = 0;
  bool linear = true;
  const Camera* camera = nullptr;
};

inline Eigen::Vector3d homogeneous(const CameraTable& t, int x, int y, int z) {
  return ((t.h0 + static_cast<double>(z) * t.bz) + static_cast<double>(y) * t.by) +
         static_cast<double>(x) * t.bx;
}

}  // namespace

struct VisualHullSource::Tables {
  VoxelGrid geometry;
  std::vector<CameraTable> cams;
  // Per frame: summed-area table (width+1) x (height+1) of the foreground.
  std::vector<std::vector<std::int32_t>> sat;
  std::vector<std::vector<std::uint16_t>> acc;  // scratch rows of buildSat
  std::vector<const std::uint8_t*> pixels;
  std::vector<std::size_t> steps;
  std::vector<std::uint8_t> thresholds;
  std::vector<int> order;  // cameras, linear ones first
};

VisualHullSource::VisualHullSource() = default;
VisualHullSource::~VisualHullSource() = default;

void VisualHullSource::setRig(const Rig& rig) {
  if (rig.cameras.empty()) throw InputError("VisualHullSource: the rig has no camera");
  if (rig.cameras.size() > 64)
    throw InputError("VisualHullSource: at most 64 cameras are supported, the rig has " +
                     std::to_string(rig.cameras.size()));
  rig_ = rig;
  has_rig_ = true;
  silhouettes_.clear();
  backgrounds_.clear();
  segmenters_.clear();
  segmenters_.resize(rig_.cameras.size());
  dirty_ = true;
}

void VisualHullSource::setGridSize(int n) {
  VoxelGrid::checkGridSize(n, "grid size");
  grid_size_ = n;
  dirty_ = true;
}

VoxelGrid VisualHullSource::emptyGrid() const {
  if (!has_rig_) throw std::logic_error("VisualHullSource: setRig first");
  return VoxelGrid::fromBox(rig_.volume_min, rig_.volume_max, grid_size_);
}

void VisualHullSource::setSilhouettes(const std::vector<cv::Mat>& images) {
  if (!has_rig_) throw std::logic_error("VisualHullSource: setRig before setSilhouettes");
  if (images.size() != rig_.cameras.size())
    throw InputError("VisualHullSource: " + std::to_string(images.size()) +
                     " silhouettes for a rig of " + std::to_string(rig_.cameras.size()) +
                     " cameras");
  std::vector<cv::Mat> gray(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Camera& c = rig_.cameras[i];
    cv::Mat g = images[i];
    if (g.empty()) throw InputError("camera " + c.name + ": empty silhouette image");
    if (g.channels() == 3) cv::cvtColor(g, g, cv::COLOR_BGR2GRAY);
    else if (g.channels() == 4) cv::cvtColor(g, g, cv::COLOR_BGRA2GRAY);
    if (g.depth() != CV_8U) g.convertTo(g, CV_8U, g.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    if (g.cols != c.width || g.rows != c.height)
      throw InputError("camera " + c.name + ": silhouette is " + std::to_string(g.cols) + "x" +
                       std::to_string(g.rows) + " but the rig declares image_size [" +
                       std::to_string(c.width) + ", " + std::to_string(c.height) + "]");
    gray[i] = g.isContinuous() ? g : g.clone();
  }
  silhouettes_ = std::move(gray);
  const int thr = threshold_override_ >= 0 ? threshold_override_ : rig_.silhouette_threshold;
  thresholds_.assign(silhouettes_.size(), thr);
}

void VisualHullSource::setBackgrounds(const std::vector<std::vector<cv::Mat>>& frames) {
  if (!has_rig_) throw std::logic_error("VisualHullSource: setRig before setBackgrounds");
  if (frames.size() != rig_.cameras.size())
    throw InputError("VisualHullSource: " + std::to_string(frames.size()) +
                     " background lists for " + std::to_string(rig_.cameras.size()) + " cameras");
  backgrounds_ = frames;
  segmenters_.clear();
  segmenters_.resize(rig_.cameras.size());
}

void VisualHullSource::setFrameImages(const std::vector<cv::Mat>& images) {
  if (!has_rig_) throw std::logic_error("VisualHullSource: setRig before setFrameImages");
  if (images.size() != rig_.cameras.size())
    throw InputError("VisualHullSource: " + std::to_string(images.size()) + " images for " +
                     std::to_string(rig_.cameras.size()) + " cameras");
  std::vector<cv::Mat> silhouettes(images.size());
  std::vector<bool> segmented(images.size(), false);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Camera& c = rig_.cameras[i];
    if (!c.silhouettes.empty()) {
      silhouettes[i] = images[i];
      continue;
    }
    // The segmenter is made at the first frame, so that setSegmentationOptions
    // may come after setBackgrounds; the frames are not kept past it.
    if (!segmenters_[i]) {
      if (i >= backgrounds_.size() || backgrounds_[i].empty())
        throw InputError("camera " + c.name +
                         ": raw footage (images:) is segmented against its background: "
                         "setBackgrounds() first (io::readBackgrounds)");
      auto seg = std::make_unique<BackgroundSegmenter>(seg_options_);
      seg->setBackground(backgrounds_[i]);
      segmenters_[i] = std::move(seg);
      backgrounds_[i] = {};
    }
    silhouettes[i] = segmenters_[i]->segment(images[i]);
    segmented[i] = true;
  }
  setSilhouettes(silhouettes);
  for (std::size_t i = 0; i < segmented.size(); ++i)
    if (segmented[i]) thresholds_[i] = 127;
}

void VisualHullSource::prepare() {
  if (!dirty_ && tables_) return;
  auto t = std::make_unique<Tables>();
  t->geometry = emptyGrid();
  const VoxelGrid& g = t->geometry;
  const double s = g.voxelSize();
  t->cams.resize(rig_.cameras.size());
  for (std::size_t i = 0; i < rig_.cameras.size(); ++i) {
    const Camera& c = rig_.cameras[i];
    CameraTable& ct = t->cams[i];
    const Eigen::Matrix<double, 3, 4> P = c.projectionMatrix();
    ct.h0 = P.leftCols<3>() * g.origin() + P.col(3);
    ct.bx = s * P.col(0);
    ct.by = s * P.col(1);
    ct.bz = s * P.col(2);
    ct.sign = (c.has_P && P.leftCols<3>().determinant() < 0.0) ? -1.0 : 1.0;
    ct.width = c.width;
    ct.height = c.height;
    ct.linear = c.isLinear();
    ct.camera = &rig_.cameras[i];

    // A camera that sees none of the volume makes every hull empty: that is
    // a calibration or volume mistake, not an empty frame.
    const int stride = std::max(1, std::max({g.nx(), g.ny(), g.nz()}) / 40);
    bool sees = false;
    for (int z = 0; z < g.nz() + stride - 1 && !sees; z += stride)
      for (int y = 0; y < g.ny() + stride - 1 && !sees; y += stride)
        for (int x = 0; x < g.nx() + stride - 1 && !sees; x += stride) {
          const Eigen::Vector3i v(std::min(x, g.nx() - 1), std::min(y, g.ny() - 1),
                                  std::min(z, g.nz() - 1));
          if (c.pixel(g.toWorld(v))) sees = true;
        }
    if (!sees) {
      std::ostringstream m;
      m << "camera " << c.name << " sees nothing of the volume [" << rig_.volume_min.transpose()
        << "] .. [" << rig_.volume_max.transpose()
        << "]: check its calibration (R, t or P) and the rig's volume";
      throw InputError(m.str());
    }
  }
  t->order.clear();
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < t->cams.size(); ++i)
      if (t->cams[i].linear == (pass == 0)) t->order.push_back(static_cast<int>(i));
  t->sat.resize(t->cams.size());
  t->acc.resize(t->cams.size());
  t->pixels.resize(t->cams.size());
  t->steps.resize(t->cams.size());
  t->thresholds.resize(t->cams.size());
  tables_ = std::move(t);
  dirty_ = false;
}

namespace {

struct Carver {
  const VoxelGrid& geometry;
  const std::vector<CameraTable>& cams;
  const std::vector<std::vector<std::int32_t>>& sat;
  const std::vector<const std::uint8_t*>& pixels;
  const std::vector<std::size_t>& steps;
  const std::vector<std::uint8_t>& thresholds;
  const std::vector<int>& order;
  std::uint8_t* out;

  bool voxelInside(int c, int x, int y, int z) const {
    const CameraTable& t = cams[static_cast<std::size_t>(c)];
    int iu, iv;
    if (t.linear) {
      const Eigen::Vector3d h = homogeneous(t, x, y, z);
      if (!(t.sign * h.z() > 0.0)) return false;
      const double inv = 1.0 / h.z();
      const double fu = std::floor(h.x() * inv + 0.5), fv = std::floor(h.y() * inv + 0.5);
      if (!(fu >= 0.0 && fv >= 0.0 && fu < t.width && fv < t.height)) return false;
      iu = static_cast<int>(fu);
      iv = static_cast<int>(fv);
    } else {
      const auto px = t.camera->pixel(geometry.toWorld(Eigen::Vector3i(x, y, z)));
      if (!px) return false;
      iu = px->x();
      iv = px->y();
    }
    const std::size_t ci = static_cast<std::size_t>(c);
    return pixels[ci][static_cast<std::size_t>(iv) * steps[ci] + static_cast<std::size_t>(iu)] >
           thresholds[ci];
  }

  // 0: every voxel centre of the box is outside camera c; 2: every one is
  // inside; 1: mixed or unknown.
  int boxTest(int c, int x0, int y0, int z0, int x1, int y1, int z1) const {
    const CameraTable& t = cams[static_cast<std::size_t>(c)];
    if (!t.linear) return 1;
    const Eigen::Vector3d base = homogeneous(t, x0, y0, z0);
    const Eigen::Vector3d ex = static_cast<double>(x1 - x0) * t.bx;
    const Eigen::Vector3d ey = static_cast<double>(y1 - y0) * t.by;
    const Eigen::Vector3d ez = static_cast<double>(z1 - z0) * t.bz;
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    int behind = 0;
    for (int k = 0; k < 8; ++k) {
      Eigen::Vector3d h = base;
      if (k & 1) h += ex;
      if (k & 2) h += ey;
      if (k & 4) h += ez;
      if (!(t.sign * h.z() > 0.0)) {
        ++behind;
        continue;
      }
      const double u = h.x() / h.z(), v = h.y() / h.z();
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
    // Depth is affine: all corners behind means every centre is behind.
    if (behind == 8) return 0;
    if (behind > 0) return 1;
    const double iu0 = std::floor(umin + 0.5 - kRectEps), iu1 = std::floor(umax + 0.5 + kRectEps);
    const double iv0 = std::floor(vmin + 0.5 - kRectEps), iv1 = std::floor(vmax + 0.5 + kRectEps);
    if (iu1 < 0.0 || iv1 < 0.0 || iu0 >= t.width || iv0 >= t.height) return 0;
    const bool inside_image = iu0 >= 0.0 && iv0 >= 0.0 && iu1 < t.width && iv1 < t.height;
    const int a0 = static_cast<int>(std::max(iu0, 0.0));
    const int b0 = static_cast<int>(std::max(iv0, 0.0));
    const int a1 = static_cast<int>(std::min(iu1, t.width - 1.0));
    const int b1 = static_cast<int>(std::min(iv1, t.height - 1.0));
    // The blocks covering the pixel rectangle [a0, a1] x [b0, b1].
    const int ba0 = a0 / kSatBlock, ba1 = a1 / kSatBlock, bb0 = b0 / kSatBlock,
              bb1 = b1 / kSatBlock;
    const std::vector<std::int32_t>& S = sat[static_cast<std::size_t>(c)];
    const std::size_t w1 = static_cast<std::size_t>((t.width + kSatBlock - 1) / kSatBlock) + 1;
    auto at = [&](int u, int v) {
      return S[static_cast<std::size_t>(v) * w1 + static_cast<std::size_t>(u)];
    };
    const std::int64_t sum = static_cast<std::int64_t>(at(ba1 + 1, bb1 + 1)) - at(ba0, bb1 + 1) -
                             at(ba1 + 1, bb0) + at(ba0, bb0);
    if (sum == 0) return 0;
    if (!inside_image) return 1;
    const std::int64_t area =
        static_cast<std::int64_t>(std::min(t.width, (ba1 + 1) * kSatBlock) - ba0 * kSatBlock) *
        (std::min(t.height, (bb1 + 1) * kSatBlock) - bb0 * kSatBlock);
    return sum == area ? 2 : 1;
  }

  void fill(int x0, int y0, int z0, int x1, int y1, int z1) const {
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        std::uint8_t* row = out + geometry.index(x0, y, z);
        std::fill(row, row + (x1 - x0 + 1), std::uint8_t{1});
      }
  }

  void leaf(std::uint64_t undecided, int x0, int y0, int z0, int x1, int y1, int z1) const {
    int list[64];
    int n = 0;
    for (int c : order)
      if (undecided & (std::uint64_t{1} << c)) list[n++] = c;
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        std::uint8_t* row = out + geometry.index(0, y, z);
        for (int x = x0; x <= x1; ++x) {
          bool in = true;
          for (int k = 0; k < n && in; ++k) in = voxelInside(list[k], x, y, z);
          row[x] = in ? 1 : 0;
        }
      }
  }

  void node(std::uint64_t undecided, int x0, int y0, int z0, int x1, int y1, int z1) const {
    for (int c : order) {
      const std::uint64_t bit = std::uint64_t{1} << c;
      if (!(undecided & bit)) continue;
      const int r = boxTest(c, x0, y0, z0, x1, y1, z1);
      if (r == 0) return;  // the grid starts empty
      if (r == 2) undecided &= ~bit;
    }
    if (!undecided) {
      fill(x0, y0, z0, x1, y1, z1);
      return;
    }
    const int sx = x1 - x0 + 1, sy = y1 - y0 + 1, sz = z1 - z0 + 1;
    if (sx * sy * sz <= kLeafVoxels) {
      leaf(undecided, x0, y0, z0, x1, y1, z1);
      return;
    }
    // Split every axis longer than one voxel in two.
    const int mx = sx > 1 ? x0 + sx / 2 : x1 + 1, my = sy > 1 ? y0 + sy / 2 : y1 + 1,
              mz = sz > 1 ? z0 + sz / 2 : z1 + 1;
    for (int cz = 0; cz < 2; ++cz) {
      const int za = cz ? mz : z0, zb = cz ? z1 : mz - 1;
      if (za > zb) continue;
      for (int cy = 0; cy < 2; ++cy) {
        const int ya = cy ? my : y0, yb = cy ? y1 : my - 1;
        if (ya > yb) continue;
        for (int cx = 0; cx < 2; ++cx) {
          const int xa = cx ? mx : x0, xb = cx ? x1 : mx - 1;
          if (xa > xb) continue;
          node(undecided, xa, ya, za, xb, yb, zb);
        }
      }
    }
  }
};

// Summed-area table of the foreground count per kSatBlock x kSatBlock
// block of pixels (blocks at the right and bottom edges may be partial).
// Block sums make the rejection and acceptance tests of a rectangle
// conservative (they look at a slightly larger rectangle) and cost a
// sixteenth of a per-pixel table to build.
void buildSat(const cv::Mat& img, std::uint8_t thr, std::vector<std::int32_t>& S,
              std::vector<std::uint16_t>& acc) {
  const int w = img.cols, h = img.rows;
  const int wb = (w + kSatBlock - 1) / kSatBlock, hb = (h + kSatBlock - 1) / kSatBlock;
  const std::size_t w1 = static_cast<std::size_t>(wb) + 1;
  S.resize(w1 * (static_cast<std::size_t>(hb) + 1));
  std::fill(S.begin(), S.begin() + static_cast<std::ptrdiff_t>(w1), 0);
  acc.resize(static_cast<std::size_t>(w));
  for (int bv = 0; bv < hb; ++bv) {
    std::fill(acc.begin(), acc.end(), std::uint16_t{0});
    const int v1 = std::min(h, (bv + 1) * kSatBlock);
    for (int v = bv * kSatBlock; v < v1; ++v) {
      const std::uint8_t* p = img.ptr<std::uint8_t>(v);
      for (int u = 0; u < w; ++u) acc[static_cast<std::size_t>(u)] += p[u] > thr ? 1 : 0;
    }
    const std::int32_t* above = S.data() + static_cast<std::size_t>(bv) * w1;
    std::int32_t* cur = S.data() + (static_cast<std::size_t>(bv) + 1) * w1;
    std::int32_t run = 0;
    cur[0] = 0;
    for (int bu = 0; bu < wb; ++bu) {
      const int u1 = std::min(w, (bu + 1) * kSatBlock);
      for (int u = bu * kSatBlock; u < u1; ++u) run += acc[static_cast<std::size_t>(u)];
      cur[bu + 1] = above[bu + 1] + run;
    }
  }
}

}  // namespace

void VisualHullSource::compute(VoxelGrid& output) {
  if (!has_rig_) throw std::logic_error("VisualHullSource: setRig before compute");
  if (silhouettes_.size() != rig_.cameras.size())
    throw std::logic_error("VisualHullSource: setSilhouettes or setFrameImages before compute");
  prepare();
  Tables& t = *tables_;
  const std::size_t nc = t.cams.size();
  for (std::size_t c = 0; c < nc; ++c) {
    t.pixels[c] = silhouettes_[c].ptr<std::uint8_t>(0);
    t.steps[c] = silhouettes_[c].step1();
    t.thresholds[c] = static_cast<std::uint8_t>(std::clamp(thresholds_[c], 0, 255));
  }
  const int nthreads = threadCount(threads_);

  if (output.dims() != t.geometry.dims() || output.voxelSize() != t.geometry.voxelSize() ||
      output.origin() != t.geometry.origin())
    output = t.geometry;
  else
    output.clear();

  Carver carver{t.geometry, t.cams, t.sat, t.pixels, t.steps, t.thresholds, t.order,
                output.data().data()};
  const VoxelGrid& g = t.geometry;
  const std::uint64_t all = nc == 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << nc) - 1);

  if (!accelerated_) {
    const int nz = g.nz();
    runOnThreads(nthreads, [&](int tid) {
      for (int z = tid; z < nz; z += nthreads) carver.leaf(all, 0, 0, z, g.nx() - 1, g.ny() - 1, z);
    });
    return;
  }

  // Summed-area tables, one camera per task.
  {
    std::atomic<std::size_t> next{0};
    runOnThreads(std::min<int>(nthreads, static_cast<int>(nc)), [&](int) {
      for (std::size_t c; (c = next.fetch_add(1)) < nc;)
        buildSat(silhouettes_[c], t.thresholds[c], t.sat[c], t.acc[c]);
    });
  }

  const int bx = (g.nx() + kTopBlock - 1) / kTopBlock, by = (g.ny() + kTopBlock - 1) / kTopBlock,
            bz = (g.nz() + kTopBlock - 1) / kTopBlock;
  const int nblocks = bx * by * bz;
  std::atomic<int> next{0};
  runOnThreads(nthreads, [&](int) {
    for (int b; (b = next.fetch_add(1)) < nblocks;) {
      const int i = b % bx, j = (b / bx) % by, k = b / (bx * by);
      const int x0 = i * kTopBlock, y0 = j * kTopBlock, z0 = k * kTopBlock;
      carver.node(all, x0, y0, z0, std::min(x0 + kTopBlock, g.nx()) - 1,
                  std::min(y0 + kTopBlock, g.ny()) - 1, std::min(z0 + kTopBlock, g.nz()) - 1);
    }
  });
}

void VisualHullSource::compute(pcl::PointCloud<pcl::PointXYZ>& output) {
  VoxelGrid grid;
  compute(grid);
  toPointCloud(grid, output);
}

}  // namespace topopose::hull
