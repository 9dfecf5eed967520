/** \file bvh_pose.h
 * \brief Forward kinematics of a BVH skeleton and subjects posed by BVH
 * frames.
 *
 * FK convention: a joint's local transform is a translation followed by its
 * rotation channels composed in file order (CHANNELS Zrotation Yrotation
 * Xrotation gives R = Rz * Ry * Rx, angles in degrees). The translation is
 * the OFFSET, except that position channels, when a joint has them, replace
 * the corresponding OFFSET coordinates. World = parent world * local.
 */
#pragma once

#include "topopose/io/bvh_io.h"
#include "topopose/synth/subject.h"

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

namespace topopose::synth {

/** \brief World transforms of every joint (same order as bvh.joints) at a
 * frame, in the file's units and axes; frame -1 is the rest pose (offsets
 * only, zero channels). Throws std::out_of_range for a bad frame. */
std::vector<Eigen::Affine3d> bvhForwardKinematics(const io::Bvh& bvh, int frame);

/** \brief Joint positions (translations of bvhForwardKinematics). */
std::vector<Eigen::Vector3d> bvhJointPositions(const io::Bvh& bvh, int frame);

/** \brief How BVH frames become subjects. */
struct BvhPoseOptions {
  int max_frames = 0;  ///< at most this many kept frames (0 = all)
  int frame_step = 1;  ///< keep frames 0, K, 2K, ... of the file (K >= 1)
  std::string side = "right";  ///< hand subjects: which hand
  /** \brief Role -> joint name (io::readBvhJointMap); wins over the aliases. */
  io::BvhJointMap joint_map;
  std::string joint_map_source;  ///< names the map (its file) in errors
  /** \brief Human: per frame, move the subject horizontally so that the
   * pelvis joint is at x = y = 0 (heights unchanged). Per frame rather than
   * per take because a walk travels metres (CMU 131: 1.7 to 3.3 m of root
   * travel), so a volume fixed over the take would be mostly empty and its
   * voxels coarse; the acquisition volume then only has to hold the
   * subject's extent about its pelvis. */
  bool centre = true;
};

/** \brief The frames of a file of `frame_count` frames that are kept:
 * 0, K, 2K, ... (K = frame_step), at most max_frames of them (all when <= 0).
 * Throws InputError when frame_step < 1. */
std::vector<int> bvhKeptFrames(int frame_count, int frame_step, int max_frames);

/** \brief The joint that plays `role` (io::bvhJointRoles()) in the skeleton.
 *
 * 1. The joint map's name for that role, when it has one: that joint exactly
 *    (end sites "<joint>_end" included), else the one joint whose name
 *    differs only by case; otherwise InputError naming `map_source`, the key
 *    and the joints there are.
 * 2. The alias table (bvhJointAliasHelp()), in its order of preference,
 *    compared ignoring case, a namespace prefix ("mixamorig:"), a "Bip01"
 *    prefix and the separators _ . - and spaces: LeftHand, lhand (CMU),
 *    Hand_L and hand.L are all found for hand_l.
 * 3. The older word rule: the shortest name containing head / neck / hand /
 *    foot or ankle, limbs with a left/right mark ("left", "right", "l_",
 *    "_r", ...); the pelvis falls back on the root.
 * Throws InputError naming the role and how to give it (--joint-map). */
int findBvhJoint(const io::Bvh& bvh, const std::string& role,
                 const io::BvhJointMap& joint_map = {}, const std::string& map_source = "");

/** \brief findBvhJoint for every role of io::bvhJointRoles(). */
std::map<std::string, int> findBvhJoints(const io::Bvh& bvh, const io::BvhJointMap& joint_map = {},
                                         const std::string& map_source = "");

/** \brief The alias table, one line per role ("  hand_l:  LeftHand, LHand, ..."). */
std::string bvhJointAliasHelp();

/** \brief Subjects posed by the kept frames (bvhKeptFrames).
 *
 * The file is taken as Y-up (BVH's usual convention) and turned to +z up;
 * its units are guessed from the rest height (> 20 units: centimetres,
 * > 300: millimetres). A capsule per bone, with a radius chosen from the
 * joint names (spine, head, arm, finger, ...); a bone that ends at an end
 * site is shortened so that its surface tip is the end site.
 *   Human: joints by role (findBvhJoint); truth head = the farthest end
 *   (eyes excluded) below the head joint, hand_l/hand_r and foot_l/foot_r =
 *   the farthest end below the hand / foot joint, neck and pelvis = those
 *   joints. Centred per frame when options.centre (the truth moves too).
 *   Hand (side from options.side): the forearm, hand and finger bones of that side,
 *   moved into the hand frame of subject.h (wrist at the origin, fingers
 *   towards +z, palm towards -y) with the forearm extended so that it leaves
 *   defaultVolume(Hand); finger truth from thumb/index/middle/ring/pinky|little.
 *   Quadruped: not supported (InputError).
 * Throws InputError naming the joint that is missing for a part. */
std::vector<Subject> subjectsFromBvh(SubjectKind kind, const io::Bvh& bvh,
                                     const BvhPoseOptions& options);

/** \brief subjectsFromBvh with default options but max_frames and side. */
std::vector<Subject> subjectsFromBvh(SubjectKind kind, const io::Bvh& bvh, int max_frames,
                                     const std::string& side = "right");

}  // namespace topopose::synth
