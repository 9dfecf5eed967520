/** \file background.h
 * \brief Silhouettes from raw footage: each image is segmented against a
 * model of the empty scene (one image, or several frames of a video).
 *
 * Method: a per-pixel colour mean and spread of the background; a pixel is
 * foreground when its colour differs from the background by more than a
 * noise-scaled margin, except where the difference is a shadow or a
 * highlight (the brightness changes, the chromaticity does not: the
 * brightness / chromaticity distortion test of Horprasert, Harwood & Davis,
 * "A statistical approach for real-time robust background subtraction and
 * shadow detection", ICCV Frame-Rate Workshop 1999). Then an opening removes
 * speckle, a closing joins the blob, only the largest blob is kept and its
 * small holes are filled.
 */
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace topopose::hull {

/** \brief Options of BackgroundSegmenter: when a pixel differs from the empty
 * scene enough to be foreground, not noise or a shadow (defaults as below). */
struct SegmentationOptions {
  double noise_sigmas = 4.0;     ///< difference threshold, in background standard deviations
  double min_difference = 20.0;  ///< ... and at least this much (0..255, per channel norm)
  double chroma_sigmas = 4.0;    ///< chromaticity change that is never a shadow
  double shadow_min = 0.45;      ///< darker than this ratio of the background: not a shadow
  double highlight_max = 1.25;   ///< brighter than this ratio: not a highlight
  int open_radius = 1;           ///< opening (speckle) radius, pixels
  int close_radius = 3;          ///< closing radius, pixels
  bool largest_blob = true;      ///< keep only the largest 8-connected blob
  double max_hole_fraction = 0.01;  ///< fill holes up to this fraction of the blob's area
};

/** \brief Background subtraction for one camera. */
class BackgroundSegmenter {
 public:
  /** \brief A segmenter with these options; setBackground() before segment(). */
  explicit BackgroundSegmenter(const SegmentationOptions& options = {}) : options_(options) {}
  /** \brief One or more 8-bit BGR (or gray) frames of the empty scene. */
  void setBackground(const std::vector<cv::Mat>& frames);
  bool hasBackground() const { return !mean_.empty(); }  ///< true once setBackground() was given frames
  /** \brief The foreground mask (CV_8U, 0 or 255) of an image of the same size. */
  cv::Mat segment(const cv::Mat& image) const;

 private:
  SegmentationOptions options_;
  cv::Mat mean_;   ///< CV_32FC3
  cv::Mat sigma_;  ///< CV_32FC1, per-pixel spread (norm over channels), floored
};

}  // namespace topopose::hull
