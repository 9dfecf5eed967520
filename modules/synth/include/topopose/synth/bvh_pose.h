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

#include <vector>

namespace topopose::synth {

/** \brief World transforms of every joint (same order as bvh.joints) at a
 * frame, in the file's units and axes; frame -1 is the rest pose (offsets
 * only, zero channels). Throws std::out_of_range for a bad frame. */
std::vector<Eigen::Affine3d> bvhForwardKinematics(const io::Bvh& bvh, int frame);

/** \brief Joint positions (translations of bvhForwardKinematics). */
std::vector<Eigen::Vector3d> bvhJointPositions(const io::Bvh& bvh, int frame);

/** \brief Subjects posed by the first `max_frames` frames (all when <= 0).
 *
 * The file is taken as Y-up (BVH's usual convention) and turned to +z up;
 * its units are guessed from the rest height (> 20 units: centimetres,
 * > 300: millimetres). A capsule per bone, with a radius chosen from the
 * joint names (spine, head, arm, finger, ...); a bone that ends at an end
 * site is shortened so that its surface tip is the end site.
 *   Human: truth parts from joint names: head = tip under the joint named
 *   *head*, hand_l/hand_r = farthest tip under the left/right *hand* joint,
 *   foot_l/foot_r = farthest tip under the *foot* joints, neck = the *neck*
 *   joint, pelvis = the root. Left/right from "left"/"right" (or l_/r_ prefixes).
 *   Hand (side from `side`): the forearm, hand and finger bones of that side,
 *   moved into the hand frame of subject.h (wrist at the origin, fingers
 *   towards +z, palm towards -y) with the forearm extended so that it leaves
 *   defaultVolume(Hand); finger truth from thumb/index/middle/ring/pinky|little.
 *   Quadruped: not supported (InputError).
 * Throws InputError naming the joint that is missing for a part. */
std::vector<Subject> subjectsFromBvh(SubjectKind kind, const io::Bvh& bvh, int max_frames,
                                     const std::string& side = "right");

}  // namespace topopose::synth
