/** \file timeline.h
 * \brief A picture of a whole take: each extremity's height over the
 * frames, the frames coloured by status, and the frames the sequence pass
 * relabelled marked, in a PNG (drawn with OpenCV: no display needed).
 *
 * The picture, top to bottom: a title (frames, matched, partial, aborted);
 * a strip with one cell per frame (green matched, amber partial, red
 * aborted); the chart: one line per part in its colour (render::partColour,
 * as in the snapshots), its height along `up` against the frame number,
 * broken where the part is missing, a small triangle under the strip at
 * each frame the sequence pass changed; the legend; frame numbers below.
 */
#pragma once

#include "topopose/common/result.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace topopose::render {

/** \brief Options of renderTimeline (`topopose plot`): the picture size and
 * what to draw. */
struct TimelineOptions {
  int width = 1400;  ///< picture width in pixels (default 1400, at least 400)
  int height = 700;  ///< picture height in pixels (default 700, at least 300)
  std::string title;              ///< first line (default: the counts)
  std::vector<std::string> parts;  ///< drawn (default: every part of the results)
  std::vector<int> changed_frames;  ///< relabelled by the sequence pass
};

/** \brief Where the timeline puts things, for a given picture and frame span. */
struct TimelineLayout {
  ///@{
  int strip_top = 0, strip_bottom = 0;  ///< the status strip (pixel rows)
  ///@}
  ///@{
  int chart_top = 0, chart_bottom = 0;  ///< the chart's plotting area
  ///@}
  ///@{
  int left = 0, right = 0;              ///< plotting area's columns
  ///@}
  /** \brief The frame span drawn (first and last frame numbers). */
  ///@{
  int first_frame = 0, last_frame = 0;
  ///@}
  /** \brief Column of the centre of a frame's cell. */
  int xOf(int frame) const;
};

/** \brief The status colours of the strip (BGR, as OpenCV stores them). */
Eigen::Vector3i statusColourBgr(const FrameResult& r);

/** \brief The layout for `results` (sorted by frame) at the options' size. */
TimelineLayout timelineLayout(const std::vector<FrameResult>& results, const TimelineOptions& options);

/** \brief Draws the timeline of `results` (any order) and writes it to
 * `png` atomically. InputError when there is no result or the size is
 * smaller than 400x300. */
void renderTimeline(std::vector<FrameResult> results, const Eigen::Vector3d& up,
                    const TimelineOptions& options, const std::string& png);

}  // namespace topopose::render
