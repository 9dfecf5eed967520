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

/** \brief Reads OUT/frames, keeps left/right identities through the take
 * (sequence::trackIdentities), rewrites the frames it changed and writes
 * OUT/track.json (FORMATS.md section 3). `model` is a built-in name or file;
 * empty: the model the results name. `front`: where the subject faces at
 * the start (default: the `front` the results' settings record, from the
 * rig or run --front). `facing_weight`: sequence::TrackOptions. */
TrackSummary trackRun(const std::string& out_dir, const std::string& model, int max_gap,
                      const std::optional<Eigen::Vector3d>& front = std::nullopt,
                      double facing_weight = sequence::TrackOptions{}.facing_weight);

}  // namespace topopose::app
