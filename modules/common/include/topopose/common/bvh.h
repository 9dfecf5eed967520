/** \file bvh.h
 * \brief A BVH motion (Biovision hierarchy): the joint hierarchy (names,
 * parents, offsets, channels; end sites are joints too) and the motion
 * table. Read by io (topopose/io/bvh_io.h); posed by synth
 * (topopose/synth/bvh_pose.h).
 */
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace topopose {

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

}  // namespace topopose
