/** \file lens.h
 * \brief OpenCV's 5-coefficient lens distortion (k1, k2, p1, p2, k3) on
 * normalised image coordinates (the point's x / z and y / z in the camera),
 * one implementation for the projection (camera.h) and the synthetic
 * renderer's inverse.
 */
#pragma once

#include "topopose/common/camera.h"

#include <Eigen/Core>

namespace topopose {

/** \brief The distorted normalised coordinates of x: x (1 + k1 r^2 + k2 r^4
 * + k3 r^6) plus the tangential terms of p1 and p2, r = |x|. `c.dist` holds
 * (k1, k2, p1, p2, k3); a camera without distortion (`has_dist` false) gives
 * x itself. */
Eigen::Vector2d distortNormalized(const Camera& c, const Eigen::Vector2d& x);

/** \brief The normalised coordinates whose distortion is `xd`: the usual
 * fixed-point inversion (30 steps; exact to about 1e-12 for the moderate
 * distortions of calibrated cameras). */
Eigen::Vector2d undistortNormalized(const Camera& c, const Eigen::Vector2d& xd);

}  // namespace topopose
