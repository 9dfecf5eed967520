/** \file render.h
 * \brief Exact silhouettes and depth images of a synthetic subject: one ray
 * through the centre of each pixel (FORMATS.md section 1 conventions), only
 * over the image rectangles that the primitives' bounds project to.
 */
#pragma once

#include "topopose/common/camera.h"
#include "topopose/synth/subject.h"

#include <opencv2/core.hpp>

namespace topopose::synth {

/** \brief The ray (origin, direction) through the centre of pixel (u, v)
 * (u the column, v the row); distortion is inverted iteratively. */
void pixelRay(const Camera& cam, double u, double v, Eigen::Vector3d& origin,
              Eigen::Vector3d& dir);

/** \brief CV_8U, 255 where the ray through the pixel centre hits the subject
 * in front of the camera, 0 elsewhere. */
cv::Mat renderSilhouette(const Subject& s, const Camera& cam);

/** \brief CV_16U: depth along the optical axis of the first hit, in units of
 * `depth_scale` metres (rounded, clamped to 65535), 0 = no return. */
cv::Mat renderDepth(const Subject& s, const Camera& cam, double depth_scale);

}  // namespace topopose::synth
