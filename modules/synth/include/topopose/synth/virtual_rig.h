/** \file virtual_rig.h
 * \brief Virtual camera rigs around an acquisition volume.
 */
#pragma once

#include "topopose/common/camera.h"

#include <Eigen/Core>

namespace topopose::synth {

/** \brief A camera at `centre` looking at `target`, image "up" along `up`
 * (OpenCV axes: x right, y down, z forward), focal length `focal` pixels,
 * principal point at the image centre ((w - 1) / 2, (h - 1) / 2). */
Camera lookAtCamera(const std::string& name, const Eigen::Vector3d& centre,
                    const Eigen::Vector3d& target, const Eigen::Vector3d& up, int width,
                    int height, double focal);

/** \brief `cameras` cameras on a ring around the volume (perpendicular to
 * +z), evenly spaced, alternately at the height of the volume centre and
 * 0.3 x the volume height above it (one camera: 0.15 above), all looking at
 * the volume centre, each far enough that the whole volume is in view with a
 * margin; plus, when `overhead`, one camera above looking down. Cameras are
 * named cam00, cam01, ... with silhouettes "camNN/%06d.png"; the rig's
 * volume is [volume_min, volume_max] and up is +z. */
Rig makeRingRig(int cameras, int width, int height, const Eigen::Vector3d& volume_min,
                const Eigen::Vector3d& volume_max, bool overhead);

}  // namespace topopose::synth
