/** \file frame_io.h
 * \brief The images of one frame of a capture, read through its rig's file
 * patterns and checked against each camera's image size, for the hull
 * sources (which read no file themselves):
 *
 * \code
 * topopose::hull::VisualHullSource src;
 * const topopose::Rig rig = topopose::io::readRig("capture/rig.yaml");
 * src.setRig(rig);
 * src.setBackgrounds(topopose::io::readBackgrounds(rig));  // raw footage only
 * src.setFrameImages(topopose::io::readFrameImages(rig, 0));
 * \endcode
 */
#pragma once

#include "topopose/common/camera.h"
#include "topopose/common/depth_rig.h"

#include <opencv2/core.hpp>

#include <vector>

namespace topopose::io {

/** \brief Per camera, in rig order, its image of `frame`: the silhouette
 * (8-bit gray) of a camera with a `silhouettes` pattern, the raw colour image
 * of one with `images` (segmented by the hull source against the camera's
 * background). InputError naming the file and camera when one is missing,
 * unreadable or of another size than the rig declares. */
std::vector<cv::Mat> readFrameImages(const Rig& rig, int frame);

/** \brief Per camera, in rig order, the background frames of a camera with
 * raw `images` and a `background` (an image or a video); an empty list for a
 * camera with silhouettes. */
std::vector<std::vector<cv::Mat>> readBackgrounds(const Rig& rig);

/** \brief Per depth camera, in rig order, its raw 16-bit depth image of
 * `frame` (DepthHullSource::setDepthImages). */
std::vector<cv::Mat> readDepthFrame(const DepthRig& rig, int frame);

}  // namespace topopose::io
