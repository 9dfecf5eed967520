/** \file image_io.h
 * \brief Reading the images of a capture: silhouettes (gray), raw colour
 * footage, backgrounds (an image or a video of the empty scene) and 16-bit
 * depth frames. Each reader checks the size the rig declares and throws
 * InputError naming the file when it is missing, unreadable or of the wrong
 * size or type.
 */
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace topopose::io {

/** \brief An image as 8-bit gray (colour is converted). `width`/`height` > 0
 * are checked against the image ("expected by camera <who>"). */
cv::Mat readGrayImage(const std::string& path, int width, int height, const std::string& who);

/** \brief An image as 8-bit BGR (gray is expanded), size checked as above. */
cv::Mat readColorImage(const std::string& path, int width, int height, const std::string& who);

/** \brief A depth frame as CV_16U (a 16-bit single-channel PNG), size checked. */
cv::Mat readDepthImage(const std::string& path, int width, int height, const std::string& who);

/** \brief The empty-scene frames of a background: one image, or up to
 * `max_frames` frames (evenly spread) of a video file. 8-bit BGR, size
 * checked. */
std::vector<cv::Mat> readBackgroundFrames(const std::string& path, int width, int height,
                                          const std::string& who, int max_frames = 25);

}  // namespace topopose::io
