/** \file pipeline.h
 * \brief The whole method on one frame of a capture: the frame's hull from
 * its input (silhouettes, depth images, clouds), then the library's
 * pipeline::FramePipeline (post-processing, thinning, data trees,
 * alignment with the model, labelled parts). One Pipeline serves every frame of a capture and may be called
 * from several threads at once; each frame's result does not depend on the
 * thread that computed it.
 */
#pragma once

#include "matching_options.h"
#include "stage_options.h"

#include "topopose/common/model.h"
#include "topopose/common/result.h"
#include "topopose/common/voxel_grid.h"
#include "topopose/pipeline/frame_pipeline.h"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace topopose::app {

struct PipelineOptions {
  std::string model = "human";  ///< built-in name or model file
  int grid = kAutoGrid;         ///< voxels along the longest side of the volume, or kAutoGrid (the default): fitted to the subject
  double threshold = 2.0;       ///< T_d: a larger alignment distance aborts the frame
  /** \brief World up (default: the rig's; for clouds, the sensor's up, -y
   * turned by its VIEWPOINT, when the first frame is one organized cloud,
   * else +z). */
  std::optional<Eigen::Vector3d> up;
  /** \brief Where the subject faces in the first frame (default: the rig's
   * `front`); recorded in the settings, for the sequence pass. */
  std::optional<Eigen::Vector3d> front;
  /** \brief Clouds only: the points inside [min, max], which is then the volume. */
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> box;
  /** \brief Clouds only: drop the room's large planes (floor, walls) first. */
  bool drop_planes = false;
  /** \brief Tunnel closing radius in voxels (-1: the input's hypotheses,
   * closings 0, 1 and 2 for silhouette and depth hulls, 0 for clouds). */
  int closing = -1;
  /** \brief How the winner among the hypotheses is chosen: "closing" (the
   * default: the matched hypothesis of the smallest closing, then the
   * lowest distance) or "distance" (the lowest distance; docs/ALGORITHMS.md
   * section 7 has the measurements). */
  std::string pick = "closing";
  /** \brief --min-confidence, --min-part-confidence, --min-limb-ratio,
   * --resting-ends, --thickness-weight (shared with topopose match). */
  MatchingChoices matching;
  bool track = true;      ///< run: the sequence pass at the end of an unsharded run
  int track_max_gap = 5;  ///< its gap bridged, in frame numbers
  int persistence = 0;          ///< ACK3p persistence (0: ACK3a)
  double bump_factor = 0.0;     ///< skeleton branches shorter than this many body radii are bumps (0: kept)
  double end_slenderness = -1.0;  ///< the stub check's slenderness (< 0: the model's; 0: off)
  int check_grid = 0;           ///< label again at this grid, keep the extremities both put alike (0: off)
  bool abort_on_cycle = false;  ///< the paper's behaviour: a cyclic skeleton aborts the frame
  std::string chirality;        ///< "left"/"right": overrides the model's
  double thickness = -1.0;      ///< depth input: inside thickness (-1: from the model)
  std::string out_dir;          ///< for --save-stages and --snapshots
  bool save_stages = false;     ///< OUT/stages/<frame>/{hull,skeleton}.pcd
  bool snapshots = false;       ///< OUT/snapshots/<frame>.png
};

/** \brief Where the frames come from. */
struct PipelineInput {
  std::string rig;                               ///< rig.yaml (silhouettes or raw footage)
  std::string depth_rig;                         ///< depth_rig.yaml
  std::vector<std::vector<std::string>> clouds;  ///< one list of files per frame
};

/** \brief What one frame's stages produced (kept only when asked for). */
using FrameStages = pipeline::FrameStages;

class Pipeline {
 public:
  /** \brief Reads the rig / model once; InputError for a bad file. */
  Pipeline(const PipelineInput& input, const PipelineOptions& options);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /** \brief Every frame of the input (rig frames, or 0..n-1 for clouds). */
  std::vector<int> frames() const;
  const ModelTree& model() const;
  /** \brief The world up direction in use (rig, --up, or +z). */
  const Eigen::Vector3d& up() const;
  /** \brief What a user should know of this input before trusting its labels
   * (a silhouette rig of fewer than 8 cameras), or empty. */
  const std::string& caution() const;

  /** \brief The settings a frame's result is made with (FORMATS.md section
   * 3, `settings`): the input, the model and every option that changes a
   * result, with the defaults resolved. A resumed run keeps a result only
   * when they are equal. */
  ResultSettings settings(int frame) const;

  /** \brief Runs every stage on a frame. Never throws for a bad frame: a
   * frame that cannot be read is aborted with input_error. `stages`, when
   * given, receives the hull and the skeleton. */
  FrameResult process(int frame, FrameStages* stages = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace topopose::app
