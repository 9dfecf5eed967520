/** \file track_job.h
 * \brief The sequence pass over a run's folder: identities of the symmetric
 * parts kept from frame to frame (topopose track, and the end of an
 * unsharded topopose run).
 */
#pragma once

#include "topopose/sequence/identity_tracking.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace topopose::app {

struct TrackSummary {
  int frames = 0;    ///< results read
  int changed = 0;   ///< frames whose symmetric pairs were swapped
  int segments = 0;  ///< runs of labelled frames bridged together
  std::vector<int> changed_frames;  ///< the frame numbers relabelled
};

/** \brief What `topopose track` was asked. */
struct TrackRequest {
  std::string model;  ///< a built-in name or file; empty: the model the results name
  /** \brief max_gap, facing_weight and velocity as given; `front` and `up`
   * are the results' recorded settings unless front_given. */
  sequence::TrackOptions options;
  bool front_given = false;  ///< options.front is the user's (nullopt: no front at all)
};

/** \brief Reads OUT/frames, keeps left/right identities through the take
 * (sequence::trackIdentities), rewrites the frames it changed and writes
 * OUT/track.json (FORMATS.md section 3). The front, unless given, is the
 * `front` the results' settings record (from the rig or run --front). */
TrackSummary trackRun(const std::string& out_dir, const TrackRequest& request = {});

}  // namespace topopose::app
