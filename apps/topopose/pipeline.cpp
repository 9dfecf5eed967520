#include "pipeline.h"

#include "model_spec.h"

#include "topopose/common/error.h"
#include "topopose/graph/skeleton_graph.h"
#include "topopose/hull/cloud_voxelizer.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/postprocess.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/volume_io.h"
#include "topopose/matching/tree_matching_registration.h"
#include "topopose/render/snapshot.h"
#include "topopose/thinning/thinning.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <mutex>
#include <sstream>

namespace fs = std::filesystem;

namespace topopose::app {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Hull sources keep per-camera tables that are costly to build and not
// thread-safe to share: one per worker, reused across frames.
template <class T>
class Pool {
 public:
  explicit Pool(std::function<std::unique_ptr<T>()> make) : make_(std::move(make)) {}
  std::unique_ptr<T> acquire() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        auto p = std::move(free_.back());
        free_.pop_back();
        return p;
      }
    }
    return make_();
  }
  void release(std::unique_ptr<T> p) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(p));
  }

 private:
  std::function<std::unique_ptr<T>()> make_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<T>> free_;
};

// Returns the object to its pool however the scope is left.
template <class T>
class Lease {
 public:
  explicit Lease(Pool<T>& pool) : pool_(pool), obj_(pool.acquire()) {}
  ~Lease() { pool_.release(std::move(obj_)); }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  T& operator*() { return *obj_; }
  T* operator->() { return obj_.get(); }

 private:
  Pool<T>& pool_;
  std::unique_ptr<T> obj_;
};

}  // namespace

struct Pipeline::Impl {
  PipelineInput input;
  PipelineOptions options;
  ModelTree model;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::vector<int> frames;
  int closing = 1;
  double thickness = 0.3;
  std::unique_ptr<Pool<hull::VisualHullSource>> visual;
  std::unique_ptr<Pool<hull::DepthHullSource>> depth;

  // The hull of a frame on the source's grid (before post-processing).
  VoxelGrid computeHull(int frame) {
    if (visual) {
      Lease<hull::VisualHullSource> src(*visual);
      src->setFrame(frame);
      VoxelGrid g;
      src->compute(g);
      return g;
    }
    if (depth) {
      Lease<hull::DepthHullSource> src(*depth);
      src->setFrame(frame);
      VoxelGrid g;
      src->compute(g);
      return g;
    }
    if (frame < 0 || static_cast<std::size_t>(frame) >= input.clouds.size())
      throw InputError("frame " + std::to_string(frame) + ": no such cloud frame");
    hull::CloudVoxelizer vox;
    vox.setInputCloud(pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(
        io::readClouds(input.clouds[static_cast<std::size_t>(frame)])));
    vox.setGridSize(options.grid);
    vox.setThickness(thickness);
    VoxelGrid g;
    vox.compute(g);
    return g;
  }
};

Pipeline::Pipeline(const PipelineInput& input, const PipelineOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.input = input;
  m.options = options;
  if (options.grid < 8 || options.grid > 512)
    throw InputError("--grid: expected 8..512 voxels along the longest side, got " +
                     std::to_string(options.grid));
  if (!(options.threshold >= 0))
    throw InputError("--threshold: expected a non-negative number");
  m.model = loadModel(options.model);
  if (!options.chirality.empty()) {
    const auto c = chiralityFromString(options.chirality);
    if (!c) throw InputError("--chirality: expected left or right, got \"" + options.chirality + "\"");
    m.model.chirality = *c;
  }
  m.thickness = options.thickness > 0 ? options.thickness : (m.model.name == "hand" ? 0.04 : 0.3);
  const int sources = !input.rig.empty() + !input.depth_rig.empty() + !input.clouds.empty();
  if (sources != 1) throw InputError("give exactly one input: --rig, --depth-rig or --cloud");
  if (!input.rig.empty()) {
    const Rig rig = io::readRig(input.rig);
    m.up = rig.up;
    m.frames = io::rigFrames(rig);
    // Silhouette hulls get small handles where limbs touch: close them.
    m.closing = options.closing >= 0 ? options.closing : 1;
    const int grid = options.grid;
    m.visual = std::make_unique<Pool<hull::VisualHullSource>>([rig, grid] {
      auto s = std::make_unique<hull::VisualHullSource>();
      s->setRig(rig);
      s->setGridSize(grid);
      return s;
    });
  } else if (!input.depth_rig.empty()) {
    const DepthRig rig = io::readDepthRig(input.depth_rig);
    m.up = rig.up;
    m.frames = io::depthRigFrames(rig);
    m.closing = options.closing >= 0 ? options.closing : 1;
    const int grid = options.grid;
    const double thickness = m.thickness;
    m.depth = std::make_unique<Pool<hull::DepthHullSource>>([rig, grid, thickness] {
      auto s = std::make_unique<hull::DepthHullSource>();
      s->setDepthRig(rig);
      s->setGridSize(grid);
      s->setThickness(thickness);
      return s;
    });
  } else {
    for (std::size_t i = 0; i < input.clouds.size(); ++i) m.frames.push_back(static_cast<int>(i));
    m.closing = options.closing >= 0 ? options.closing : 0;  // the voxelizer closes its own gaps
  }
  if (options.up) {
    if (!(options.up->norm() > 0)) throw InputError("--up: expected a non-zero direction");
    m.up = options.up->normalized();
  }
}

Pipeline::~Pipeline() = default;

std::vector<int> Pipeline::frames() const { return impl_->frames; }
const ModelTree& Pipeline::model() const { return impl_->model; }
const Eigen::Vector3d& Pipeline::up() const { return impl_->up; }

FrameResult Pipeline::process(int frame, FrameStages* stages) const {
  Impl& m = *impl_;
  FrameResult r;
  r.frame = frame;
  r.model = m.model.name;
  r.threshold = m.options.threshold;
  const auto t_total = Clock::now();
  auto finish = [&]() -> FrameResult& {
    r.timings_ms["total"] = msSince(t_total);
    return r;
  };

  // 1. Hull.
  auto t0 = Clock::now();
  VoxelGrid hull;
  try {
    hull = m.computeHull(frame);
  } catch (const InputError& e) {
    r.abort(AbortReason::InputError, e.what());
    return finish();
  }
  r.grid = GridInfo{hull.dims(), hull.voxelSize(), hull.origin()};
  hull::PostprocessOptions post;
  post.closing = m.closing;
  post.incomplete = !m.model.complete;
  const hull::HullReport report = hull::postprocessHull(hull, post);
  r.timings_ms["hull"] = msSince(t0);
  if (report.empty) {
    r.abort(AbortReason::EmptyHull, "the hull is empty: no voxel is inside every silhouette");
    return finish();
  }
  if (m.model.complete && report.touches_border) {
    r.abort(AbortReason::HullTouchesBorder,
            "the hull touches the border of the acquisition volume, but the model '" +
                m.model.name + "' is complete (no limb may leave the volume)");
    return finish();
  }

  // 2. Thinning.
  t0 = Clock::now();
  thinning::ThinningOptions thin;
  thin.anchors = report.anchors;
  thin.persistence = m.options.persistence;
  thin.selection = thinning::SelectionRule::MaxDistance;
  const VoxelGrid skeleton = thinning::skeletonize(hull, thin);
  r.timings_ms["thinning"] = msSince(t0);

  // 3. Data tree: where cycles were cut, the other ways to cut them too (the
  // model picks, below).
  t0 = Clock::now();
  graph::TreeOptions tree_options;
  tree_options.hull = &hull;
  tree_options.anchors = report.anchors;
  tree_options.on_cycle = m.options.abort_on_cycle ? graph::CyclePolicy::Abort : graph::CyclePolicy::Break;
  std::vector<SkeletonTree> trees = graph::buildTreeAlternatives(skeleton, tree_options);
  r.timings_ms["graph"] = msSince(t0);

  if (stages) {
    stages->hull = hull;
    stages->skeleton = skeleton;
  }
  if (trees.front().has_cycle) {
    r.tree = trees.front();
    r.abort(AbortReason::SkeletonHasCycle,
            "the skeleton has a cycle (the hull has a tunnel); run without --on-cycle abort to "
            "break cycles at their thinnest point");
    return finish();
  }

  // 4. Matching: the best-matching tree (matched first, then the least
  // distance; ties: the default cut, which comes first).
  t0 = Clock::now();
  matching::TreeMatchingRegistration reg;
  reg.setModel(m.model);
  reg.setThreshold(m.options.threshold);
  reg.setUpDirection(m.up);
  FrameResult best;
  std::size_t best_i = 0;
  for (std::size_t i = 0; i < trees.size(); ++i) {
    reg.setInputTree(trees[i]);
    FrameResult matched = r;
    reg.align(matched);
    const bool better = i == 0 || (matched.matched && !best.matched) ||
                        (matched.matched == best.matched && matched.distance && best.distance &&
                         *matched.distance < *best.distance);
    if (better) {
      best = std::move(matched);
      best_i = i;
    }
  }
  SkeletonTree& tree = trees[best_i];
  r.cycles_broken = tree.cycles_broken;
  r.matched = best.matched;
  r.reason = best.reason;
  r.message = best.message;
  r.distance = best.distance;
  r.parts = best.parts;
  r.tree = std::move(tree);
  r.timings_ms["matching"] = msSince(t0);
  return finish();
}

}  // namespace topopose::app
