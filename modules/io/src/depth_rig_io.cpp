#include "topopose/io/depth_rig_io.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/size_checks.h"
#include "yaml_util.h"

#include <filesystem>
#include <sstream>
#include <tuple>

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
  readImageSize(c, node, cam);
  cam.K = readMatrix(c, node, "K", 3, 3);
  if (!(cam.K(0, 0) > 0 && cam.K(1, 1) > 0))
    throw c.error("K", "expected positive focal lengths fx, fy");
  if (hasKey(node, "R")) cam.R = readRotation(c, node);
  if (hasKey(node, "t")) cam.t = readTranslation(c, node);
  readDistortion(c, node, cam);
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
  checkFramePattern(c, "depth", dc.depth);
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
    std::tie(rig.volume_min, rig.volume_max) = readVolumeBox(vctx, vol);
  }
  rig.frames = readFrameRange(ctx, root);
  rig.cameras = readList<DepthCamera>(
      ctx, root, "depth_cameras", "depth cameras",
      [&](const YamlNode& item, std::size_t i) { return readDepthCamera(ctx, item, i); });
  return rig;
}

void writeDepthRig(const DepthRig& rig, const std::string& path) {
  writeRigYaml(path, rig.up, rig.front, [&](cv::FileStorage& fs) {
    fs << "volume"
       << "{";
    if (rig.auto_volume) {
      fs << "auto"
         << "nearest"
         << "size" << rig.auto_size;
    } else {
      writeVolumeBox(fs, rig.volume_min, rig.volume_max);
    }
    fs << "}";
    writeFrameRange(fs, rig.frames);
    fs << "depth_cameras"
       << "[";
    for (const DepthCamera& d : rig.cameras) {
      writeCameraCalibration(fs, d.camera, false);
      fs << "depth_scale" << d.depth_scale;
      if (d.depth_range)
        writeVector(fs, "depth_range",
                    Eigen::Vector2d(d.depth_range->first, d.depth_range->second));
      if (d.thickness) fs << "thickness" << *d.thickness;
      fs << "depth" << d.depth;
      fs << "}";
    }
    fs << "]";
  });
}

std::string depthFramePath(const DepthRig& rig, const DepthCamera& cam, int frame) {
  return resolvePath(rig.base_dir, formatFramePattern(cam.depth, frame));
}

std::vector<int> depthRigFrames(const DepthRig& rig) {
  return probeFrames(rig.frames, [&](int f) {
    for (const DepthCamera& c : rig.cameras)
      if (!fs::exists(depthFramePath(rig, c, f))) return false;
    return true;
  });
}

}  // namespace topopose::io
