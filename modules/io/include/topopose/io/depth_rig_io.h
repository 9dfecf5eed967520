/** \file depth_rig_io.h
 * \brief Depth cameras and `depth_rig.yaml` (FORMATS.md section 2): one or
 * more calibrated depth cameras (16-bit PNG frames, a depth scale, an
 * optional valid range and thickness), an acquisition volume that is either
 * a fixed box or `{auto: nearest, size: S}`. Errors name the file, the
 * camera and the key.
 */
#pragma once

#include "topopose/common/depth_rig.h"

#include <string>
#include <vector>

namespace topopose {
namespace io {

/** \brief Reads a depth_rig.yaml. InputError naming the file, camera and key. */
DepthRig readDepthRig(const std::string& path);

/** \brief Writes a depth_rig.yaml (atomically). */
void writeDepthRig(const DepthRig& rig, const std::string& path);

/** \brief The frames of a depth rig: its `frames` range when given, else the
 * frame numbers from 0 up for which every camera has a depth file (the search
 * stops after 1000 missing numbers in a row). */
std::vector<int> depthRigFrames(const DepthRig& rig);

/** \brief The depth file of a camera for a frame (absolute patterns allowed). */
std::string depthFramePath(const DepthRig& rig, const DepthCamera& cam, int frame);

}  // namespace io
}  // namespace topopose
