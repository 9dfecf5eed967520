/** \file capture.h
 * \brief Whole synthetic captures on disk, in the formats of FORMATS.md:
 * DIR/rig.yaml (section 1), DIR/camNN/%06d.png silhouettes, and the ground
 * truth DIR/truth/\<frame\>.json (section 4), frames numbered 0..K-1; or,
 * with depth cameras, DIR/depth_rig.yaml (section 2) and DIR/dNN/%06d.png
 * 16-bit depth images (0.1 mm units) through a sensor model.
 */
#pragma once

#include "topopose/synth/depth_sensor.h"
#include "topopose/synth/subject.h"

#include <string>

namespace topopose::synth {

/** \brief What writeCapture writes: the subject, its poses, the cameras and
 * the image size (the options of `topopose synth`). */
struct CaptureOptions {
  SubjectKind kind = SubjectKind::Human;  ///< the subject (default human)
  int poses = 4;            ///< frames to write (ignored with bvh: all frames, up to max_frames)
  std::string bvh;          ///< when set: poses from this BVH file instead of presets
  int max_frames = 0;       ///< bvh: at most this many kept frames (0 = all)
  int frame_step = 1;       ///< bvh: keep every frame_step-th frame of the file (0, K, 2K...)
  std::string joint_map;    ///< bvh: a joint map file (io::readBvhJointMap), empty: none
  int cameras = 8;  ///< silhouette cameras on the ring (default 8)
  /** \brief Image width and height in pixels (default 640x480). */
  ///@{
  int width = 640, height = 480;
  ///@}
  unsigned seed = 1;  ///< seed of the random poses (frame k uses frameSeed(seed, k))
  bool overhead = false;    ///< add a camera above the subject
  /** \brief The volume this many times as large along each side, about its
   * centre (a hand's keeps its bottom face, which cuts the forearm), with
   * the cameras placed for it: a room larger than the subject (default 1). */
  double volume_scale = 1.0;
  std::string pose_preset = "random";  ///< see PoseOptions::preset
  std::string side = "right";          ///< hand chirality
  /** \brief Hand, random poses: finger flexion as a fraction of a fist, drawn in [min, max]. */
  double flexion_min = PoseOptions{}.flexion_min;
  double flexion_max = PoseOptions{}.flexion_max;  ///< upper end of that range
  /** \brief Hand, random poses: PoseOptions::spread_min, spread_max and tilt_max. */
  double spread_min = PoseOptions{}.spread_min;
  double spread_max = PoseOptions{}.spread_max;  ///< see spread_min
  double tilt_max = PoseOptions{}.tilt_max;      ///< degrees, 0..90
  /** \brief Depth cameras instead of silhouettes (0: silhouettes): placed
   * as the ring's cameras are, named d00, d01, ... */
  int depth_cameras = 0;
  DepthSensorModel sensor;  ///< what the depth cameras do to the exact depth
  bool progress = true;     ///< one line per frame on stderr
};

/** \brief Writes the capture. Frame k of a preset capture is
 * makeSubject(kind, pose, seed + k) (so "--seed" varies every frame). The
 * volume is defaultVolume(kind) (grown if a subject does not fit), except
 * for a BVH human: the subject is centred per frame (BvhPoseOptions::centre)
 * and the volume is the box of all its frames with kBvhVolumeMargin on
 * every side, so that it holds every frame and the voxels are as small as
 * that allows (a BVH hand keeps the hand's default volume); then scaled by
 * volume_scale. Every file is written atomically. Throws InputError for bad options
 * (cameras < 1, image size < 16, poses < 1, volume_scale outside 1..8,
 * unreadable BVH, ...). */
void writeCapture(const CaptureOptions& options, const std::string& out_dir);

/** \brief Metres per raw unit of the depth PNGs a capture writes (0.1 mm:
 * up to 6.5 m). */
constexpr double kSynthDepthScale = 0.0001;

/** \brief Margin (metres) between a BVH human's box over the take and the
 * volume: room for the visual hull, which is larger than the subject, so
 * that it does not touch the volume border. Measured on the CMU 131 clips at
 * 10 fps, grid 100, 4 and 9 views: no frame's hull touches the border with
 * 0.05 already; 0.10 leaves room for rigs with fewer or lower-resolution
 * cameras and costs a few millimetres of voxel size (1.70 - 1.79 cm there). */
constexpr double kBvhVolumeMargin = 0.10;

/** \brief The frame seed used for frame `frame` of a capture seeded `seed`. */
unsigned frameSeed(unsigned seed, int frame);

}  // namespace topopose::synth
