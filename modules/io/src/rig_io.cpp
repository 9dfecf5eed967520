#include "topopose/io/rig_io.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/size_checks.h"
#include "yaml_util.h"

#include <opencv2/core.hpp>

#include <filesystem>
#include <sstream>
#include <tuple>

namespace fs = std::filesystem;

namespace topopose::io {

namespace {

Camera readCamera(const YamlContext& ctx, const YamlNode& node, std::size_t index) {
  Camera cam;
  cam.name = "camera #" + std::to_string(index);
  const YamlContext c0 = ctx.child(cam.name);
  cam.name = readString(c0, node, "name", cam.name);
  const YamlContext c = ctx.child("camera " + cam.name);
  readImageSize(c, node, cam);
  if (hasKey(node, "P")) {
    cam.has_P = true;
    cam.P = readMatrix(c, node, "P", 3, 4);
  } else {
    if (!hasKey(node, "K")) throw c.error("K", "missing (give K, R and t, or P)");
    cam.K = readMatrix(c, node, "K", 3, 3);
    if (!hasKey(node, "R")) throw c.error("R", "missing (give K, R and t, or P)");
    cam.R = readRotation(c, node);
    if (!hasKey(node, "t")) throw c.error("t", "missing (give K, R and t, or P)");
    cam.t = readTranslation(c, node);
    readDistortion(c, node, cam);
  }
  cam.silhouettes = readString(c, node, "silhouettes", "");
  cam.images = readString(c, node, "images", "");
  cam.background = readString(c, node, "background", "");
  if (cam.silhouettes.empty() && cam.images.empty())
    throw c.error("silhouettes", "missing (give silhouettes, or images and background)");
  if (!cam.images.empty() && cam.background.empty())
    throw c.error("background",
                  "missing: raw footage (images) needs an image or video of the "
                  "empty scene");
  if (!cam.silhouettes.empty()) checkFramePattern(c, "silhouettes", cam.silhouettes);
  if (!cam.images.empty()) checkFramePattern(c, "images", cam.images);
  return cam;
}

}  // namespace

std::pair<int, int> parseFrameRange(const std::string& text, const std::string& what) {
  const auto colon = text.find(':');
  try {
    if (colon == std::string::npos) {
      std::size_t used = 0;
      const int f = std::stoi(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
      return {f, f};
    }
    std::size_t u1 = 0, u2 = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    const int fa = std::stoi(a, &u1), fb = std::stoi(b, &u2);
    if (u1 != a.size() || u2 != b.size() || fa > fb || fa < 0) throw std::invalid_argument(text);
    return {fa, fb};
  } catch (const std::logic_error&) {
    throw InputError(what + ": expected a frame range \"A:B\" (inclusive, 0 <= A <= B), got \"" +
                     text + "\"");
  }
}

Rig readRig(const std::string& path) {
  const YamlContext ctx{path, ""};
  const YamlNode root = loadYaml(path);
  Rig rig;
  rig.base_dir = parentDir(path);
  rig.up = readUp(ctx, root);
  rig.front = readFront(ctx, root, rig.up);
  static const YamlNode kNone;
  const YamlNode& vol = hasKey(root, "volume") ? *root.find("volume") : kNone;
  if (!vol.isMap()) throw ctx.error("volume", "missing (expected {min: [x,y,z], max: [x,y,z]})");
  std::tie(rig.volume_min, rig.volume_max) = readVolumeBox(ctx.child("volume"), vol);
  if (hasKey(root, "silhouette_threshold")) {
    const double thr = readNumber(ctx, root, "silhouette_threshold");
    if (thr < 0 || thr > 255) throw ctx.error("silhouette_threshold", "expected 0..255");
    rig.silhouette_threshold = static_cast<int>(thr);
  }
  rig.frames = readFrameRange(ctx, root);
  rig.cameras = readList<Camera>(ctx, root, "cameras", "cameras",
                                 [&](const YamlNode& item, std::size_t i) { return readCamera(ctx, item, i); });
  return rig;
}

void writeRig(const Rig& rig, const std::string& path) {
  writeRigYaml(path, rig.up, rig.front, [&](cv::FileStorage& fs) {
    fs << "volume"
       << "{";
    writeVolumeBox(fs, rig.volume_min, rig.volume_max);
    fs << "}";
    fs << "silhouette_threshold" << rig.silhouette_threshold;
    writeFrameRange(fs, rig.frames);
    fs << "cameras"
       << "[";
    for (const Camera& c : rig.cameras) {
      writeCameraCalibration(fs, c);
      if (!c.silhouettes.empty()) fs << "silhouettes" << c.silhouettes;
      if (!c.images.empty()) fs << "images" << c.images;
      if (!c.background.empty()) fs << "background" << c.background;
      fs << "}";
    }
    fs << "]";
  });
}

std::string framePath(const Rig& rig, const std::string& pattern, int frame) {
  return resolvePath(rig.base_dir, formatFramePattern(pattern, frame));
}

std::vector<int> rigFrames(const Rig& rig) {
  // Every camera must have its file.
  return probeFrames(rig.frames, [&](int f) {
    for (const Camera& c : rig.cameras) {
      const std::string& pat = c.silhouettes.empty() ? c.images : c.silhouettes;
      if (!fs::exists(framePath(rig, pat, f))) return false;
    }
    return true;
  });
}

}  // namespace topopose::io
