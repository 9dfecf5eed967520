/** \file bvh_io.h
 * \brief Reading BVH motion files (Biovision hierarchy): the joint hierarchy
 * (names, parents, offsets, channels; end sites are joints too) and the
 * motion table. Forward kinematics lives in synth (topopose/synth/bvh_pose.h).
 */
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace topopose::io {

/** \brief One joint of a BVH hierarchy. */
struct BvhJoint {
  std::string name;  ///< end sites are named "<parent name>_end"
  int parent = -1;   ///< index in Bvh::joints, -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< OFFSET, in the parent's frame
  /** \brief CHANNELS in file order: "Xposition", "Yposition", "Zposition",
   * "Xrotation", "Yrotation", "Zrotation" (as spelt in the file). */
  std::vector<std::string> channels;
  int channel_offset = 0;  ///< column of this joint's first channel in Bvh::motion
  bool end_site = false;  ///< an End Site (no channels)
};

/** \brief A whole BVH file: joints in file order (a parent always comes
 * before its children) and one motion row per frame. */
struct Bvh {
  std::vector<BvhJoint> joints;  ///< joints in file order
  int frame_count = 0;  ///< "Frames:" of the MOTION section
  double frame_time = 0.0;  ///< "Frame Time:" (seconds per frame)
  Eigen::MatrixXd motion;  ///< frame_count x (total number of channels)

  int channelCount() const { return static_cast<int>(motion.cols()); }  ///< channels of all joints (columns of motion)
  /** \brief Index of the joint with that exact name, -1 when none. */
  int find(const std::string& name) const;
};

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
