/** \file synth.h
 * \brief Everything of the synth module: synthetic subjects with ground
 * truth (subject.h), BVH posing (bvh_pose.h), virtual rigs (virtual_rig.h),
 * silhouettes and depth images (render.h), whole captures (capture.h).
 */
#pragma once

#include "topopose/synth/bvh_pose.h"
#include "topopose/synth/capture.h"
#include "topopose/synth/render.h"
#include "topopose/synth/subject.h"
#include "topopose/synth/virtual_rig.h"
