/** \file bvh_io.h
 * \brief Reading BVH motion files (Biovision hierarchy) into a Bvh
 * (topopose/common/bvh.h), and joint maps. Forward kinematics lives in synth
 * (topopose/synth/bvh_pose.h).
 */
#pragma once

#include "topopose/common/bvh.h"

#include <map>
#include <string>
#include <vector>

namespace topopose::io {

// The BVH types live in common (topopose/common/bvh.h); io's readers and
// their users name them here too.
using topopose::Bvh;
using topopose::BvhJoint;

/** \brief Parses a BVH file. Throws InputError naming the file, the line and
 * what was expected (missing file, truncated hierarchy, unknown channel,
 * wrong number of values in a motion line, fewer motion lines than Frames).
 * Several ROOTs are accepted. */
Bvh readBvh(const std::string& path);

/** \brief Parses BVH text; `source` names it in error messages. */
Bvh parseBvh(const std::string& text, const std::string& source);

/** \brief The joint roles topopose looks up in a BVH skeleton, in this
 * order: head, neck, pelvis, hand_l, hand_r, foot_l, foot_r (the human
 * model's parts; the hand model uses hand_l or hand_r for its wrist). */
const std::vector<std::string>& bvhJointRoles();

/** \brief A joint map: role (bvhJointRoles()) -> the rig's joint name. */
using BvhJointMap = std::map<std::string, std::string>;

/** \brief Reads a joint map file, a JSON object such as
 * {"hand_l": "LHand", "foot_r": "RFoot"}: keys are roles of bvhJointRoles()
 * (any subset), values non-empty joint names. Throws InputError naming the
 * file, the key and what was expected (not JSON, not an object, an unknown
 * role, a value that is not a non-empty string). */
BvhJointMap readBvhJointMap(const std::string& path);

}  // namespace topopose::io
