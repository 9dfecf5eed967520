#include "topopose/io/depth_rig_io.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/size_checks.h"
#include "yaml_util.h"

#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace topopose::io {

namespace {

DepthCamera readDepthCamera(const YamlContext& ctx, const YamlNode& node, std::size_t index) {
  DepthCamera dc;
  Camera& cam = dc.camera;
  cam.name = "depth camera #" + std::to_string(index);
  if (!node.isMap()) throw ctx.child(cam.name).error("name", "expected a mapping per camera");
  cam.name = readString(ctx.child(cam.name), node, "name", cam.name);
  const YamlContext c = ctx.child("depth camera " + cam.name);
  const Eigen::VectorXd size = readVector(c, node, "image_size", 2);
  // Range first: a double beyond int's converts to nothing defined.
  if (!(size[0] >= 1 && size[1] >= 1 && size[0] <= kMaxImageSide && size[1] <= kMaxImageSide))
    throw c.error("image_size",
                  "expected two integers [width, height] of 1 to " + std::to_string(kMaxImageSide));
  cam.width = static_cast<int>(size[0]);
  cam.height = static_cast<int>(size[1]);
  if (size[0] != cam.width || size[1] != cam.height)
    throw c.error("image_size", "expected two positive integers [width, height]");
  cam.K = readMatrix(c, node, "K", 3, 3);
  if (!(cam.K(0, 0) > 0 && cam.K(1, 1) > 0))
    throw c.error("K", "expected positive focal lengths fx, fy");
  if (hasKey(node, "R")) {
    const Eigen::MatrixXd R = readMatrixAny(c, node, "R");
    if (R.rows() == 3 && R.cols() == 3)
      cam.R = R;
    else if (R.size() == 3)
      cam.R = rodrigues(Eigen::Vector3d(R(0), R(1), R(2)));
    else
      throw c.error("R", "expected a 3x3 rotation matrix or a 3x1 Rodrigues vector");
  }
  if (hasKey(node, "t")) {
    const Eigen::MatrixXd t = readMatrixAny(c, node, "t");
    if (t.size() != 3) throw c.error("t", "expected a 3x1 translation");
    cam.t = Eigen::Vector3d(t(0), t(1), t(2));
  }
  if (hasKey(node, "dist")) {
    const Eigen::MatrixXd d = readMatrixAny(c, node, "dist");
    if (d.size() != 4 && d.size() != 5)
      throw c.error("dist", "expected 4 or 5 coefficients k1 k2 p1 p2 [k3]");
    cam.has_dist = true;
    for (Eigen::Index i = 0; i < d.size(); ++i) cam.dist[i] = d(i);
  }
  dc.depth_scale = readNumber(c, node, "depth_scale");
  if (!(dc.depth_scale > 0)) throw c.error("depth_scale", "expected a positive number");
  if (hasKey(node, "depth_range")) {
    const Eigen::VectorXd r = readVector(c, node, "depth_range", 2);
    if (!(r[0] >= 0 && r[1] > r[0]))
      throw c.error("depth_range", "expected [near, far] with 0 <= near < far");
    dc.depth_range = std::make_pair(r[0], r[1]);
  }
  if (hasKey(node, "thickness")) {
    const double t = readNumber(c, node, "thickness");
    if (!(t > 0)) throw c.error("thickness", "expected a positive number");
    dc.thickness = t;
  }
  dc.depth = readString(c, node, "depth", "");
  if (dc.depth.empty()) throw c.error("depth", "missing (a printf pattern such as \"%d.png\")");
  try {
    (void)formatFramePattern(dc.depth, 0);
  } catch (const InputError& e) {
    throw c.error("depth", e.what());
  }
  return dc;
}

}  // namespace

DepthRig readDepthRig(const std::string& path) {
  const YamlContext ctx{path, ""};
  const YamlNode root = loadYaml(path);
  DepthRig rig;
  rig.base_dir = parentDir(path);
  rig.up = readUp(ctx, root);
  rig.front = readFront(ctx, root, rig.up);
  static const YamlNode kNone;
  const YamlNode& vol = hasKey(root, "volume") ? *root.find("volume") : kNone;
  if (!vol.isMap())
    throw ctx.error("volume",
                    "missing (expected {min: [x,y,z], max: [x,y,z]} or "
                    "{auto: nearest, size: S})");
  const YamlContext vctx = ctx.child("volume");
  if (hasKey(vol, "auto")) {
    const std::string mode = readString(vctx, vol, "auto", "");
    if (mode != "nearest")
      throw vctx.error("auto",
                       "expected \"nearest\" (the only automatic volume), got \"" + mode + "\"");
    rig.auto_volume = true;
    rig.auto_size = readNumber(vctx, vol, "size");
    if (!(rig.auto_size > 0)) throw vctx.error("size", "expected a positive side length");
  } else {
    rig.volume_min = readVector(vctx, vol, "min", 3);
    rig.volume_max = readVector(vctx, vol, "max", 3);
    if (!((rig.volume_max - rig.volume_min).minCoeff() > 0))
      throw vctx.error("max", "must be greater than min on every axis");
  }
  if (hasKey(root, "frames"))
    rig.frames = parseFrameRange(readString(ctx, root, "frames", ""), path + ": key \"frames\"");
  const YamlNode& cams = hasKey(root, "depth_cameras") ? *root.find("depth_cameras") : kNone;
  if (!cams.isSequence() || cams.items.empty())
    throw ctx.error("depth_cameras", "missing or empty (expected a list of depth cameras)");
  for (std::size_t i = 0; i < cams.items.size(); ++i)
    rig.cameras.push_back(readDepthCamera(ctx, cams.items[i], i));
  return rig;
}

void writeDepthRig(const DepthRig& rig, const std::string& path) {
  writeAtomicWith(path, [&](const std::string& tmp) {
    cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw InputError(path + ": cannot open for writing");
    writeVector(fs, "up", rig.up);
    if (rig.front) writeVector(fs, "front", *rig.front);
    fs << "volume"
       << "{";
    if (rig.auto_volume) {
      fs << "auto"
         << "nearest"
         << "size" << rig.auto_size;
    } else {
      writeVector(fs, "min", rig.volume_min);
      writeVector(fs, "max", rig.volume_max);
    }
    fs << "}";
    if (rig.frames)
      fs << "frames"
         << (std::to_string(rig.frames->first) + ":" + std::to_string(rig.frames->second));
    fs << "depth_cameras"
       << "[";
    for (const DepthCamera& d : rig.cameras) {
      const Camera& c = d.camera;
      fs << "{";
      fs << "name" << c.name;
      fs << "image_size"
         << "[:" << c.width << c.height << "]";
      writeMatrix(fs, "K", c.K);
      if (c.has_dist) writeMatrix(fs, "dist", Eigen::MatrixXd(c.dist.transpose()));
      writeMatrix(fs, "R", c.R);
      writeMatrix(fs, "t", Eigen::MatrixXd(c.t));
      fs << "depth_scale" << d.depth_scale;
      if (d.depth_range)
        writeVector(fs, "depth_range",
                    Eigen::Vector2d(d.depth_range->first, d.depth_range->second));
      if (d.thickness) fs << "thickness" << *d.thickness;
      fs << "depth" << d.depth;
      fs << "}";
    }
    fs << "]";
    fs.release();
  });
}

std::string depthFramePath(const DepthRig& rig, const DepthCamera& cam, int frame) {
  return resolvePath(rig.base_dir, formatFramePattern(cam.depth, frame));
}

std::vector<int> depthRigFrames(const DepthRig& rig) {
  std::vector<int> frames;
  if (rig.frames) {
    for (int f = rig.frames->first; f <= rig.frames->second; ++f) frames.push_back(f);
    return frames;
  }
  int misses = 0;
  for (int f = 0; misses < 1000; ++f) {
    bool all = true;
    for (const DepthCamera& c : rig.cameras)
      if (!fs::exists(depthFramePath(rig, c, f))) {
        all = false;
        break;
      }
    if (all) {
      frames.push_back(f);
      misses = 0;
    } else {
      ++misses;
    }
  }
  return frames;
}

}  // namespace topopose::io
