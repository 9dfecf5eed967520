// Shared fixtures of the synth tests: a small capture written by the synth
// module, and primitives grown by a margin.
#pragma once

#include "topopose/synth/capture.h"
#include "topopose/synth/subject.h"

#include "test_support.h"

#include <string>

namespace topopose::test {

/** \brief A 400x300 capture of `poses` frames of a preset in a scratch folder:
 * 8 ring cameras, and one overhead when asked. */
inline std::string writeTestCapture(synth::SubjectKind kind, const std::string& preset, int poses,
                                    const std::string& name, unsigned seed = 1,
                                    bool overhead = false) {
  const std::string dir = scratchDir(name);
  synth::CaptureOptions o;
  o.kind = kind;
  o.poses = poses;
  o.cameras = 8;
  o.overhead = overhead;
  o.width = 400;
  o.height = 300;
  o.seed = seed;
  o.pose_preset = preset;
  o.progress = false;
  synth::writeCapture(o, dir);
  return dir;
}

/** \brief The primitive grown by `by` in every direction. */
inline synth::Primitive inflated(synth::Primitive p, double by) {
  p.radius += by;
  p.radii += Eigen::Vector3d::Constant(by);
  return p;
}

}  // namespace topopose::test
