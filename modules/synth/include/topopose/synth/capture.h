/** \file capture.h
 * \brief Whole synthetic captures on disk, in the formats of FORMATS.md:
 * DIR/rig.yaml (section 1), DIR/camNN/%06d.png silhouettes, and the ground
 * truth DIR/truth/<frame>.json (section 4), frames numbered 0..K-1.
 */
#pragma once

#include "topopose/synth/subject.h"

#include <string>

namespace topopose::synth {

struct CaptureOptions {
  SubjectKind kind = SubjectKind::Human;
  int poses = 4;            ///< frames to write (ignored with bvh: all frames, up to max_frames)
  std::string bvh;          ///< when set: poses from this BVH file instead of presets
  int max_frames = 0;       ///< bvh: at most this many frames (0 = all)
  int cameras = 8;
  int width = 640, height = 480;
  unsigned seed = 1;
  bool overhead = false;    ///< add a camera above the subject
  std::string pose_preset = "random";  ///< see PoseOptions::preset
  std::string side = "right";          ///< hand chirality
  bool progress = true;     ///< one line per frame on stderr
};

/** \brief Writes the capture. Frame k of a preset capture is
 * makeSubject(kind, pose, seed + k) (so "--seed" varies every frame). The
 * volume is defaultVolume(kind), grown to contain a BVH subject when needed.
 * Every file is written atomically. Throws InputError for bad options
 * (cameras < 1, image size < 16, poses < 1, unreadable BVH, ...). */
void writeCapture(const CaptureOptions& options, const std::string& out_dir);

/** \brief The frame seed used for frame `frame` of a capture seeded `seed`. */
unsigned frameSeed(unsigned seed, int frame);

}  // namespace topopose::synth
