/** \file depth_sensor.h
 * \brief What a real depth sensor does to an exact depth image: noise that
 * grows with the square of the depth, quantisation in steps that grow
 * likewise (a structured-light sensor's disparity steps), no return along
 * depth edges, and small holes. Seeded: the same image, model and seed give
 * the same result.
 */
#pragma once

#include <opencv2/core.hpp>

namespace topopose::synth {

/** \brief The sensor model applyDepthSensor applies; every field 0/false (the
 * default) gives the exact depth. */
struct DepthSensorModel {
  double noise = 0.0;   ///< standard deviation at 1 m (metres); sigma(z) = noise * z^2
  double step = 0.0;    ///< quantisation step at 1 m (metres), in disparity: levels step * z^2 apart
  bool drop_edges = false;  ///< no return on pixels next to a depth edge or the background
  double holes = 0.0;   ///< fraction of the measured pixels lost in small holes (radius 1-3 px)

  bool exact() const { return noise <= 0 && step <= 0 && !drop_edges && holes <= 0; }  ///< true when the model changes nothing
};

/** \brief The image `exact` (CV_16U, `scale` metres per unit, 0 = no
 * return) as the sensor would give it (CV_16U, same scale). A depth edge is
 * a jump of more than 2 cm + 3% of the depth between 4-neighbours. */
cv::Mat applyDepthSensor(const cv::Mat& exact, double scale, const DepthSensorModel& model,
                         unsigned seed);

}  // namespace topopose::synth
