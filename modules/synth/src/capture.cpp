// Whole synthetic captures: rig.yaml, silhouettes and ground truth on disk.
#include "topopose/synth/capture.h"

#include "topopose/common/error.h"
#include "topopose/io/bvh_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/files.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/truth_io.h"
#include "topopose/synth/bvh_pose.h"
#include "topopose/synth/render.h"
#include "topopose/synth/virtual_rig.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <iostream>
#include <optional>

namespace fs = std::filesystem;

namespace topopose::synth {

namespace {

// Where a subject faces, from its truth: its left is where the parts named
// *l lie from their *r twins (hand_l from hand_r, foot_fl from foot_fr),
// across up; front = left x up. None for a subject without such pairs (a hand).
std::optional<Eigen::Vector3d> subjectFront(const Subject& s, const Eigen::Vector3d& up) {
  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  for (const auto& [name, p] : s.truth) {
    if (name.empty() || name.back() != 'l') continue;
    const auto twin = s.truth.find(name.substr(0, name.size() - 1) + "r");
    if (twin != s.truth.end()) left += p - twin->second;
  }
  const Eigen::Vector3d u = up.normalized();
  left -= left.dot(u) * u;
  if (!(left.norm() > 1e-9)) return std::nullopt;
  return left.cross(u).normalized();
}


// Bounds of a subject without the part that is meant to leave the volume.
Eigen::AlignedBox3d boundsInside(const Subject& s) {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (const Primitive& p : s.primitives)
    if (p.part != "forearm" || s.kind != SubjectKind::Hand) box.extend(p.bounds());
  return box;
}

Eigen::AlignedBox3d captureVolume(SubjectKind kind, const std::vector<Subject>& subjects,
                                  bool fit) {
  Eigen::AlignedBox3d vol = defaultVolume(kind);
  Eigen::AlignedBox3d all;
  all.setEmpty();
  for (const Subject& s : subjects) all.extend(boundsInside(s));
  if (fit) {
    // A BVH human (centred per frame): the box of the take plus the margin,
    // nothing more, so that the voxels of a grid are as small as they can be.
    const Eigen::Vector3d m = Eigen::Vector3d::Constant(kBvhVolumeMargin);
    return Eigen::AlignedBox3d(all.min() - m, all.max() + m);
  }
  const double margin = 0.02 * (vol.max() - vol.min()).maxCoeff();
  Eigen::AlignedBox3d inner(vol.min() + Eigen::Vector3d::Constant(margin),
                            vol.max() - Eigen::Vector3d::Constant(margin));
  if (kind == SubjectKind::Hand) inner.min().z() = vol.min().z() - 1.0;  // the forearm is cut
  if (inner.contains(all)) return vol;
  // Grow the default volume to the subjects with the same margin; the
  // hand's bottom face stays where it is, so that it still cuts the forearm.
  Eigen::AlignedBox3d grown(all.min() - Eigen::Vector3d::Constant(margin),
                            all.max() + Eigen::Vector3d::Constant(margin));
  grown.extend(vol);
  if (kind == SubjectKind::Hand) grown.min().z() = vol.min().z();
  return grown;
}

// The forearm truth of a hand: where its axis (from the wrist end) leaves the volume.
void setForearmTruth(Subject& s, const Eigen::AlignedBox3d& vol) {
  for (const Primitive& p : s.primitives) {
    if (p.part != "forearm" || p.type != Primitive::Type::Capsule) continue;
    const Eigen::Vector3d o = p.b, d = (p.a - p.b).normalized();
    double t = (p.a - p.b).norm();
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 1e-12) t = std::min(t, (vol.max()[i] - o[i]) / d[i]);
      if (d[i] < -1e-12) t = std::min(t, (vol.min()[i] - o[i]) / d[i]);
    }
    s.truth["forearm"] = o + std::max(0.0, t) * d;
    return;
  }
}

void writePng(const cv::Mat& img, const std::string& path) {
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", img, buf)) throw std::runtime_error(path + ": PNG encoding failed");
  io::writeFileAtomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace

unsigned frameSeed(unsigned seed, int frame) {
  return seed + static_cast<unsigned>(frame);
}

void writeCapture(const CaptureOptions& o, const std::string& out_dir) {
  if (o.cameras < 1 || o.cameras > 99)
    throw InputError("--cameras " + std::to_string(o.cameras) + ": expected 1..99");
  if (o.width < 16 || o.height < 16 || o.width > 10000 || o.height > 10000)
    throw InputError("--image-size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": expected WxH between 16x16 and 10000x10000");
  if (o.bvh.empty() && (o.poses < 1 || o.poses > 100000))
    throw InputError("--poses " + std::to_string(o.poses) + ": expected at least 1");
  if (out_dir.empty()) throw InputError("--out: an output folder is required");
  if (o.depth_cameras < 0 || o.depth_cameras > 99)
    throw InputError("--depth-cameras " + std::to_string(o.depth_cameras) + ": expected 0..99");
  if (!(o.flexion_min >= 0 && o.flexion_min <= o.flexion_max && o.flexion_max <= 1))
    throw InputError("--flexion: expected MIN:MAX with 0 <= MIN <= MAX <= 1 (a fraction of a fist)");
  if (!(o.spread_min >= 0 && o.spread_min <= o.spread_max && o.spread_max <= 1))
    throw InputError("--spread: expected MIN:MAX with 0 <= MIN <= MAX <= 1 (a fraction of the open hand's)");
  if (!(o.volume_scale >= 1 && o.volume_scale <= 8))
    throw InputError("--volume-scale: expected 1 to 8 (how many times the volume's sides)");
  if (!(o.tilt_max >= 0 && o.tilt_max <= 90))
    throw InputError("--tilt: expected 0 to 90 degrees (the forearm must still leave the volume)");
  const bool hand_options = o.flexion_min != PoseOptions{}.flexion_min ||
                            o.flexion_max != PoseOptions{}.flexion_max || o.spread_min != 1 ||
                            o.spread_max != 1 || o.tilt_max != 0;
  if (hand_options && o.kind != SubjectKind::Hand)
    throw InputError("--flexion, --spread and --tilt are for --model hand");
  if (hand_options && !o.bvh.empty())
    throw InputError("--flexion, --spread and --tilt are for random poses, not --bvh");
  if (!(o.sensor.noise >= 0 && o.sensor.step >= 0 && o.sensor.holes >= 0 && o.sensor.holes < 1))
    throw InputError("the depth sensor model: expected noise and step >= 0 and holes in [0, 1)");
  if (!o.sensor.exact() && o.depth_cameras == 0)
    throw InputError("--depth-noise, --depth-step, --drop-edges and --holes are for --depth-cameras");
  if (o.bvh.empty() && !o.joint_map.empty())
    throw InputError("--joint-map " + o.joint_map + ": a joint map is for --bvh only");

  std::vector<Subject> subjects;
  if (!o.bvh.empty()) {
    BvhPoseOptions bo;
    bo.max_frames = o.max_frames;
    bo.frame_step = o.frame_step;
    bo.side = o.side;
    if (o.frame_step < 1)
      throw InputError("--frame-step " + std::to_string(o.frame_step) + ": expected at least 1");
    if (!o.joint_map.empty()) {
      bo.joint_map = io::readBvhJointMap(o.joint_map);
      bo.joint_map_source = o.joint_map;
    }
    const io::Bvh bvh = io::readBvh(o.bvh);
    try {
      subjects = subjectsFromBvh(o.kind, bvh, bo);
    } catch (const InputError& e) {
      throw InputError(o.bvh + ": " + e.what());
    }
  } else {
    PoseOptions pose;
    pose.preset = o.pose_preset;
    pose.side = o.side;
    pose.flexion_min = o.flexion_min;
    pose.flexion_max = o.flexion_max;
    pose.spread_min = o.spread_min;
    pose.spread_max = o.spread_max;
    pose.tilt_max = o.tilt_max;
    for (int k = 0; k < o.poses; ++k) subjects.push_back(makeSubject(o.kind, pose, frameSeed(o.seed, k)));
  }
  Eigen::AlignedBox3d vol =
      captureVolume(o.kind, subjects, !o.bvh.empty() && o.kind == SubjectKind::Human);
  if (o.volume_scale != 1.0) {
    const Eigen::Vector3d centre = vol.center(), half = 0.5 * o.volume_scale * vol.sizes();
    const double bottom = vol.min().z();
    vol = Eigen::AlignedBox3d(centre - half, centre + half);
    if (o.kind == SubjectKind::Hand) vol.min().z() = bottom;  // it still cuts the forearm
  }
  if (o.kind == SubjectKind::Hand)
    for (Subject& s : subjects) setForearmTruth(s, vol);

  const bool depth = o.depth_cameras > 0;
  Rig rig = makeRingRig(depth ? o.depth_cameras : o.cameras, o.width, o.height, vol.min(), vol.max(),
                        o.overhead);
  rig.frames = std::make_pair(0, static_cast<int>(subjects.size()) - 1);
  if (!subjects.empty()) rig.front = subjectFront(subjects.front(), rig.up);
  DepthRig drig;
  if (depth) {
    drig.up = rig.up;
    drig.front = rig.front;
    drig.volume_min = rig.volume_min;
    drig.volume_max = rig.volume_max;
    drig.frames = rig.frames;
    for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
      DepthCamera dc;
      dc.camera = rig.cameras[i];
      dc.camera.name = (i < 10 ? "d0" : "d") + std::to_string(i);
      dc.camera.silhouettes.clear();
      dc.depth_scale = kSynthDepthScale;
      dc.depth = dc.camera.name + "/%06d.png";
      drig.cameras.push_back(dc);
    }
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create the output folder: " + ec.message());
  if (depth)
    for (const DepthCamera& c : drig.cameras) fs::create_directories(fs::path(out_dir) / c.camera.name);
  else
    for (const Camera& c : rig.cameras) fs::create_directories(fs::path(out_dir) / c.name);
  fs::create_directories(fs::path(out_dir) / "truth");

  for (std::size_t k = 0; k < subjects.size(); ++k) {
    const int frame = static_cast<int>(k);
    if (depth) {
      for (std::size_t i = 0; i < drig.cameras.size(); ++i) {
        const DepthCamera& c = drig.cameras[i];
        const cv::Mat exact = renderDepth(subjects[k], c.camera, kSynthDepthScale);
        const unsigned seed = frameSeed(o.seed, frame) * 100u + static_cast<unsigned>(i);
        writePng(applyDepthSensor(exact, kSynthDepthScale, o.sensor, seed),
                 (fs::path(out_dir) / formatFramePattern(c.depth, frame)).string());
      }
    } else {
      for (const Camera& c : rig.cameras)
        writePng(renderSilhouette(subjects[k], c),
                 (fs::path(out_dir) / formatFramePattern(c.silhouettes, frame)).string());
    }
    io::Truth truth;
    truth.frame = frame;
    truth.parts = subjects[k].truth;
    io::writeTruth(truth, io::truthPath((fs::path(out_dir) / "truth").string(), frame));
    if (o.progress)
      std::cerr << "synth: frame " << frame + 1 << "/" << subjects.size() << " ("
                << rig.cameras.size() << (depth ? " depth images" : " silhouettes") << ", truth)\n";
  }
  // The rig last: a capture with a rig file is complete.
  if (depth)
    io::writeDepthRig(drig, (fs::path(out_dir) / "depth_rig.yaml").string());
  else
    io::writeRig(rig, (fs::path(out_dir) / "rig.yaml").string());
}

}  // namespace topopose::synth
