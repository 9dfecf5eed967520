/** \file rig_io.h
 * \brief Reading (yaml-cpp) and writing (cv::FileStorage) `rig.yaml`
 * (FORMATS.md section 1), so OpenCV calibration output drops in unchanged. Every
 * error names the file, the camera and the key at fault.
 */
#pragma once

#include "topopose/common/camera.h"

#include <string>
#include <vector>

namespace topopose::io {

/** \brief Reads a rig file. Throws InputError (file, camera, key, what was
 * expected) for an unreadable file, a missing key, a matrix of the wrong
 * size, an empty camera list, ... */
Rig readRig(const std::string& path);

/** \brief Writes a rig file (K/R/t or P per camera as they are set),
 * atomically (temporary name, then rename). */
void writeRig(const Rig& rig, const std::string& path);

/** \brief The frame numbers of a rig: its `frames` range when given, else the
 * frames for which every camera has a silhouette (or image) file. */
std::vector<int> rigFrames(const Rig& rig);

/** \brief The path of a camera's file for a frame (pattern relative to the rig). */
std::string framePath(const Rig& rig, const std::string& pattern, int frame);

/** \brief Parses "A:B" (inclusive) into a pair; throws InputError naming
 * `what` when malformed. */
std::pair<int, int> parseFrameRange(const std::string& text, const std::string& what);

}  // namespace topopose::io
