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
  int changed = 0;     ///< frames swapped, relabelled or lifted (against the matching's output)
  int relabelled = 0;  ///< frames that now report another of their labellings
  int lifted = 0;      ///< ambiguous frames labelled from their neighbours
  int jumps = 0;       ///< labelled frames with an extremity far from both neighbours
  int segments = 0;    ///< runs of labelled frames bridged together
  std::vector<int> changed_frames;  ///< the frames whose parts this pass moved
};

/** \brief "3 frame(s) changed: 2 swapped or relabelled, 1 lifted; 0 with a
 * jump; 1 segment(s)", for a person. */
std::string trackLine(const TrackSummary& summary);

/** \brief What `topopose track` was asked. */
struct TrackRequest {
  std::string model;  ///< a built-in name or file; empty: the model the results name
  /** \brief The pass's weights as given; `front` and `up`
   * are the results' recorded settings unless front_given. */
  sequence::TrackOptions options;
  bool front_given = false;  ///< options.front is the user's (nullopt: no front at all)
};

/** \brief Reads OUT/frames, keeps left/right identities through the take
 * and chooses each frame's labelling (sequence::trackIdentities), rewrites
 * the frames whose result or `track` changed and writes
 * OUT/track.json (FORMATS.md section 3). The front, unless given, is the
 * `front` the results' settings record (from the rig or run --front). */
TrackSummary trackRun(const std::string& out_dir, const TrackRequest& request = {});

}  // namespace topopose::app
