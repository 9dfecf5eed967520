#include "pipeline.h"

#include "cloud_stage.h"
#include "model_spec.h"

#include "topopose/common/error.h"
#include "topopose/hull/cloud_voxelizer.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/frame_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/pipeline/frame_pipeline.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace topopose::app {

namespace {

using Clock = std::chrono::steady_clock;

// The absolute path of a file, so that a resume from another folder names
// the same input.
std::string absolutePath(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? path : p.string();
}

// A file a frame needs that does not exist ("" when they all do).
std::string missingRigFile(const Rig& rig, int frame) {
  for (const Camera& c : rig.cameras) {
    const std::string path = io::framePath(rig, c.silhouettes.empty() ? c.images : c.silhouettes, frame);
    if (!fs::exists(path)) return "camera \"" + c.name + "\": " + path;
  }
  return "";
}

std::string missingDepthRigFile(const DepthRig& rig, int frame) {
  for (const DepthCamera& c : rig.cameras) {
    const std::string path = io::depthFramePath(rig, c, frame);
    if (!fs::exists(path)) return "camera \"" + c.camera.name + "\": " + path;
  }
  return "";
}

// A capture none of whose frames can be read is refused before any frame
// (a typo in a pattern would otherwise give one aborted frame per number).
void requireSomeFrame(const std::string& file, const std::vector<int>& frames,
                      const std::function<std::string(int)>& missing) {
  if (frames.empty())
    throw InputError(file + ": no frame has a file for every camera (frame 0, " + missing(0) +
                     ": no such file); check the file patterns");
  for (int f : frames)
    if (missing(f).empty()) return;
  throw InputError(file + ": none of its frames " + std::to_string(frames.front()) + ".." +
                   std::to_string(frames.back()) + " has a file for every camera (frame " +
                   std::to_string(frames.front()) + ", " + missing(frames.front()) +
                   ": no such file); check the file patterns");
}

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

// Below this many silhouette cameras the visual hull's phantoms make wrong
// labels common (measured on the CMU clips, docs/ALGORITHMS.md section 7).
constexpr std::size_t kFewViews = 8;

std::string fewViewsNote(std::size_t views) {
  return std::to_string(views) +
         " view(s): a visual hull of so few silhouettes holds phantom volumes and swallows "
         "limbs that touch the body, and labels are often wrong. Wrong among matched frames "
         "on the CMU clips 131_01 and 131_03 of bench/accuracy: 23 of 35 with 4 cameras, 9 of "
         "36 with 6, 12 of 119 with 8 in a ring, 5 of 127 with 8 and one overhead "
         "(docs/ALGORITHMS.md section 7). More cameras help most; --resting-ends drop trades "
         "labels for fewer wrong ones.";
}

}  // namespace

struct Pipeline::Impl {
  PipelineInput input;
  PipelineOptions options;
  ModelTree model;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::optional<Eigen::Vector3d> front;  ///< where the subject faces first (rig or option)
  std::vector<int> frames;
  pipeline::FramePipeline labeller;  ///< the method on each frame's hull
  double thickness = 0.3;
  std::unique_ptr<Pool<hull::VisualHullSource>> visual;
  std::unique_ptr<Pool<hull::DepthHullSource>> depth;
  std::string caution;  ///< what the user should know of this input, or empty

  // Runs the library's pipeline on the frame's input, after reading its
  // files (their time counts in the hull's); a file that cannot be read
  // throws InputError.
  FrameResult label(int frame, FrameStages* stages) {
    const auto t0 = Clock::now();
    double read_ms = 0;
    auto withReading = [&read_ms](FrameResult r) {
      r.timings_ms["hull"] += read_ms;
      return r;
    };
    if (visual) {
      Lease<hull::VisualHullSource> src(*visual);
      src->setFrameImages(io::readFrameImages(src->getRig(), frame));
      read_ms = msSince(t0);
      return withReading(labeller.process(*src, stages));
    }
    if (depth) {
      Lease<hull::DepthHullSource> src(*depth);
      src->setDepthImages(io::readDepthFrame(src->getDepthRig(), frame));
      read_ms = msSince(t0);
      return withReading(labeller.process(*src, stages));
    }
    if (frame < 0 || static_cast<std::size_t>(frame) >= input.clouds.size())
      throw InputError("frame " + std::to_string(frame) + ": no such cloud frame");
    hull::CloudVoxelizer vox;
    vox.setInputCloud(pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(
        io::readClouds(input.clouds[static_cast<std::size_t>(frame)])));
    read_ms = msSince(t0);
    CloudChoices c;
    c.grid = sourceGrid(options.grid);
    c.thickness = thickness;
    c.box = options.box;
    c.drop_planes = options.drop_planes;
    configureVoxelizer(vox, c);
    return withReading(labeller.process(vox, stages));
  }
};

Pipeline::Pipeline(const PipelineInput& input, const PipelineOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.input = input;
  m.options = options;
  if (options.grid != kAutoGrid) VoxelGrid::checkGridSize(options.grid, "--grid");
  if (!(options.threshold >= 0))
    throw InputError("--threshold: expected a non-negative number");
  m.model = loadModel(options.model);
  if (!options.chirality.empty()) {
    const auto c = chiralityFromString(options.chirality);
    if (!c) throw InputError("--chirality: expected left or right, got \"" + options.chirality + "\"");
    m.model.chirality = *c;
  }
  m.thickness = options.thickness > 0 ? options.thickness : defaultThickness(m.model);
  const int sources = !input.rig.empty() + !input.depth_rig.empty() + !input.clouds.empty();
  if (sources != 1) throw InputError("give exactly one input: --rig, --depth-rig or --cloud");
  if (options.box && input.clouds.empty())
    throw InputError("--box: only with --cloud (a rig gives its own volume)");
  if (options.drop_planes && input.clouds.empty())
    throw InputError("--drop-planes: only with --cloud (a rig's volume holds only the subject)");
  if (options.box && !((options.box->second - options.box->first).minCoeff() > 0))
    throw InputError("--box: expected minx,miny,minz,maxx,maxy,maxz with each max above its min");
  if (!input.rig.empty()) {
    const Rig rig = io::readRig(input.rig);
    m.up = rig.up;
    m.front = rig.front;
    m.frames = io::rigFrames(rig);
    requireSomeFrame(input.rig, m.frames, [&rig](int f) { return missingRigFile(rig, f); });
    if (rig.cameras.size() < kFewViews) m.caution = fewViewsNote(rig.cameras.size());
    // Silhouette hulls get small handles where limbs touch: the library
    // closes them at several radii (FrameParameters::closings).
    const int grid = sourceGrid(options.grid);
    m.visual = std::make_unique<Pool<hull::VisualHullSource>>([rig, grid] {
      auto s = std::make_unique<hull::VisualHullSource>();
      s->setRig(rig);
      s->setGridSize(grid);
      // Each source segments raw footage with its own model of the
      // backgrounds (none for silhouettes).
      s->setBackgrounds(io::readBackgrounds(rig));
      return s;
    });
  } else if (!input.depth_rig.empty()) {
    const DepthRig rig = io::readDepthRig(input.depth_rig);
    m.up = rig.up;
    m.front = rig.front;
    m.frames = io::depthRigFrames(rig);
    requireSomeFrame(input.depth_rig, m.frames, [&rig](int f) { return missingDepthRigFile(rig, f); });
    const int grid = sourceGrid(options.grid);
    const double thickness = m.thickness;
    m.depth = std::make_unique<Pool<hull::DepthHullSource>>([rig, grid, thickness] {
      auto s = std::make_unique<hull::DepthHullSource>();
      s->setDepthRig(rig);
      s->setGridSize(grid);
      s->setThickness(thickness);
      return s;
    });
  } else {
    // Every file is there before the first frame: a misspelt name is a
    // mistake to say now, not an aborted frame to find in the results.
    for (const auto& files : input.clouds)
      for (const std::string& f : files)
        if (!fs::is_regular_file(f))
          throw InputError("--cloud " + f + ": " + (fs::exists(f) ? "not a file" : "no such file"));
    for (std::size_t i = 0; i < input.clouds.size(); ++i) m.frames.push_back(static_cast<int>(i));
    // One sensor's organized cloud is in its camera frame, or turned by its
    // VIEWPOINT: image rows go down, so up is -y turned likewise (a Kinect
    // frame). A frame that cannot be read aborts later, with its message.
    if (input.clouds.front().size() == 1 && !options.up) {
      try {
        const auto first = io::readClouds(input.clouds.front());
        if (first.height > 1)
          m.up = (first.sensor_orientation_.cast<double>() * Eigen::Vector3d(0, -1, 0)).normalized();
      } catch (const InputError&) {
      }
    }
    // The voxelizer closes its own gaps: FrameParameters::cloud_closings.
  }
  if (options.pick != "closing" && options.pick != "distance")
    throw InputError("--pick: expected closing or distance, got \"" + options.pick + "\"");
  pipeline::FrameParameters frame_params;
  if (options.closing >= 0) frame_params.closings = frame_params.cloud_closings = {options.closing};
  frame_params.pick = options.pick == "closing" ? pipeline::Pick::Closing : pipeline::Pick::Distance;
  frame_params.persistence = options.persistence;
  frame_params.bump_factor = options.bump_factor;
  frame_params.end_slenderness = options.end_slenderness;
  if (options.check_grid != 0) VoxelGrid::checkGridSize(options.check_grid, "--check-grid");
  frame_params.check_grid = options.check_grid;
  frame_params.fit_grid = options.grid == kAutoGrid;
  frame_params.abort_on_cycle = options.abort_on_cycle;
  frame_params.matching = options.matching.resolve();
  frame_params.matching.threshold = options.threshold;
  if (options.up) {
    if (!(options.up->norm() > 0)) throw InputError("--up: expected a non-zero direction");
    m.up = options.up->normalized();
  }
  if (options.front) m.front = options.front;
  if (m.front) {
    const Eigen::Vector3d across = *m.front - m.front->dot(m.up) * m.up;
    if (!(across.norm() > 1e-6 * m.front->norm()))
      throw InputError("--front: expected a direction across up (where the subject faces), got " +
                       std::to_string(m.front->x()) + "," + std::to_string(m.front->y()) + "," +
                       std::to_string(m.front->z()));
    m.front = m.front->normalized();
  }
  frame_params.matching.up = m.up;
  frame_params.matching.confidence = true;
  m.labeller.setModel(m.model);
  m.labeller.setParameters(frame_params);
}

Pipeline::~Pipeline() = default;

std::vector<int> Pipeline::frames() const { return impl_->frames; }
const ModelTree& Pipeline::model() const { return impl_->model; }
const std::string& Pipeline::caution() const { return impl_->caution; }
const Eigen::Vector3d& Pipeline::up() const { return impl_->up; }

ResultSettings Pipeline::settings(int frame) const {
  const Impl& m = *impl_;
  using json = nlohmann::ordered_json;
  json input;
  if (!m.input.rig.empty()) {
    input["rig"] = absolutePath(m.input.rig);
  } else if (!m.input.depth_rig.empty()) {
    input["depth_rig"] = absolutePath(m.input.depth_rig);
  } else {
    json files = json::array();
    if (frame >= 0 && static_cast<std::size_t>(frame) < m.input.clouds.size())
      for (const std::string& f : m.input.clouds[static_cast<std::size_t>(frame)])
        files.push_back(absolutePath(f));
    input["cloud"] = files;
  }
  const bool model_file = fs::is_regular_file(m.options.model);
  ResultSettings s;
  auto add = [&s](const std::string& name, const json& value) { s.emplace_back(name, value.dump()); };
  add("input", input);
  add("model", model_file ? absolutePath(m.options.model) : m.options.model);
  add("grid", m.options.grid == kAutoGrid ? json("auto") : json(m.options.grid));
  add("threshold", m.options.threshold);
  const pipeline::FrameParameters& fp = m.labeller.getParameters();
  add("complete_threshold", fp.matching.complete_threshold);
  add("closings", m.input.clouds.empty() ? fp.closings : fp.cloud_closings);
  add("pick", m.options.pick);
  add("min_confidence", fp.matching.min_confidence);
  add("min_part_confidence", fp.matching.min_part_confidence);
  add("min_cut_confidence", fp.matching.min_cut_end_confidence);
  add("min_limb_ratio", fp.matching.min_limb_ratio);
  add("resting_ends", matching::dropsRestingEnds(fp.matching, m.model) ? "drop" : "keep");
  if (!fp.matching.fan_whole) add("fan_names", "any");
  add("thickness_weight", fp.matching.thickness_weight);
  add("persistence", m.options.persistence);
  if (fp.bump_factor > 0) add("bump_factor", fp.bump_factor);
  const double slenderness = fp.end_slenderness < 0 ? m.model.end_slenderness : fp.end_slenderness;
  if (slenderness > 0) add("end_slenderness", slenderness);
  if (fp.check_grid > 0) add("check_grid", fp.check_grid);
  add("on_cycle", m.options.abort_on_cycle ? "abort" : "break");
  add("chirality", m.model.chirality == Chirality::None ? json(nullptr) : json(toString(m.model.chirality)));
  add("up", {m.up.x(), m.up.y(), m.up.z()});
  add("front", m.front ? json{m.front->x(), m.front->y(), m.front->z()} : json(nullptr));
  // Silhouettes have no thickness; depth images and clouds do.
  if (m.input.rig.empty()) add("thickness", m.thickness);
  if (m.options.box) {
    const auto& [lo, hi] = *m.options.box;
    add("box", {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()});
  }
  if (m.options.drop_planes) add("drop_planes", true);
  return s;
}

FrameResult Pipeline::process(int frame, FrameStages* stages) const {
  Impl& m = *impl_;
  FrameResult r;
  r.frame = frame;
  r.model = m.model.name;
  r.threshold = m.options.threshold;
  r.settings = settings(frame);
  const auto t_total = Clock::now();
  auto finish = [&]() -> FrameResult& {
    r.timings_ms["total"] = msSince(t_total);
    return r;
  };

  FrameResult out;
  try {
    out = m.label(frame, stages);
  } catch (const InputError& e) {
    r.abort(AbortReason::InputError, e.what());
    return finish();
  }
  out.frame = r.frame;
  out.settings = std::move(r.settings);
  r = std::move(out);
  return finish();
}

}  // namespace topopose::app
