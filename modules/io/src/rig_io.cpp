#include "topopose/io/rig_io.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/size_checks.h"
#include "yaml_util.h"

#include <opencv2/core.hpp>

#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace topopose::io {

namespace {

Camera readCamera(const YamlContext& ctx, const YamlNode& node, std::size_t index) {
  Camera cam;
  cam.name = "camera #" + std::to_string(index);
  const YamlContext c0 = ctx.child(cam.name);
  cam.name = readString(c0, node, "name", cam.name);
  const YamlContext c = ctx.child("camera " + cam.name);
  const Eigen::VectorXd size = readVector(c, node, "image_size", 2);
  // Range first: a double beyond int's converts to nothing defined.
  if (!(size[0] >= 1 && size[1] >= 1 && size[0] <= kMaxImageSide && size[1] <= kMaxImageSide))
    throw c.error("image_size",
                  "expected two integers [width, height] of 1 to " + std::to_string(kMaxImageSide));
  cam.width = static_cast<int>(size[0]);
  cam.height = static_cast<int>(size[1]);
  if (size[0] != cam.width || size[1] != cam.height)
    throw c.error("image_size", "expected two positive integers [width, height]");

  if (hasKey(node, "P")) {
    cam.has_P = true;
    cam.P = readMatrix(c, node, "P", 3, 4);
  } else {
    if (!hasKey(node, "K")) throw c.error("K", "missing (give K, R and t, or P)");
    cam.K = readMatrix(c, node, "K", 3, 3);
    if (!hasKey(node, "R")) throw c.error("R", "missing (give K, R and t, or P)");
    const Eigen::MatrixXd R = readMatrixAny(c, node, "R");
    if (R.rows() == 3 && R.cols() == 3) {
      cam.R = R;
    } else if (R.size() == 3) {
      cam.R = rodrigues(Eigen::Vector3d(R(0), R(1), R(2)));
    } else {
      std::ostringstream m;
      m << "expected a 3x3 rotation matrix or a 3x1 Rodrigues vector, got " << R.rows() << "x"
        << R.cols();
      throw c.error("R", m.str());
    }
    if (!hasKey(node, "t")) throw c.error("t", "missing (give K, R and t, or P)");
    const Eigen::MatrixXd t = readMatrixAny(c, node, "t");
    if (t.size() != 3) throw c.error("t", "expected a 3x1 translation");
    cam.t = Eigen::Vector3d(t(0), t(1), t(2));
    if (hasKey(node, "dist")) {
      const Eigen::MatrixXd d = readMatrixAny(c, node, "dist");
      if (d.size() != 4 && d.size() != 5)
        throw c.error("dist", "expected 4 or 5 coefficients k1 k2 p1 p2 [k3]");
      cam.has_dist = true;
      for (Eigen::Index i = 0; i < d.size(); ++i) cam.dist[i] = d(i);
    }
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
  for (const std::string* pattern : {&cam.silhouettes, &cam.images}) {
    if (pattern->empty()) continue;
    try {
      (void)formatFramePattern(*pattern, 0);
    } catch (const InputError& e) {
      throw c.error(pattern == &cam.silhouettes ? "silhouettes" : "images", e.what());
    }
  }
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
  const YamlContext vctx = ctx.child("volume");
  rig.volume_min = readVector(vctx, vol, "min", 3);
  rig.volume_max = readVector(vctx, vol, "max", 3);
  if (!((rig.volume_max - rig.volume_min).minCoeff() > 0))
    throw vctx.error("max", "must be greater than min on every axis");
  if (hasKey(root, "silhouette_threshold")) {
    const double thr = readNumber(ctx, root, "silhouette_threshold");
    if (thr < 0 || thr > 255) throw ctx.error("silhouette_threshold", "expected 0..255");
    rig.silhouette_threshold = static_cast<int>(thr);
  }
  if (hasKey(root, "frames"))
    rig.frames = parseFrameRange(readString(ctx, root, "frames", ""), path + ": key \"frames\"");
  const YamlNode& cams = hasKey(root, "cameras") ? *root.find("cameras") : kNone;
  if (!cams.isSequence() || cams.items.empty())
    throw ctx.error("cameras", "missing or empty (expected a list of cameras)");
  for (std::size_t i = 0; i < cams.items.size(); ++i)
    rig.cameras.push_back(readCamera(ctx, cams.items[i], i));
  return rig;
}

void writeRig(const Rig& rig, const std::string& path) {
  writeAtomicWith(path, [&](const std::string& tmp) {
    cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw InputError(path + ": cannot open for writing");
    writeVector(fs, "up", rig.up);
    if (rig.front) writeVector(fs, "front", *rig.front);
    fs << "volume"
       << "{";
    writeVector(fs, "min", rig.volume_min);
    writeVector(fs, "max", rig.volume_max);
    fs << "}";
    fs << "silhouette_threshold" << rig.silhouette_threshold;
    if (rig.frames)
      fs << "frames"
         << (std::to_string(rig.frames->first) + ":" + std::to_string(rig.frames->second));
    fs << "cameras"
       << "[";
    for (const Camera& c : rig.cameras) {
      fs << "{";
      fs << "name" << c.name;
      fs << "image_size"
         << "[:" << c.width << c.height << "]";
      if (c.has_P) {
        writeMatrix(fs, "P", c.P);
      } else {
        writeMatrix(fs, "K", c.K);
        if (c.has_dist) writeMatrix(fs, "dist", Eigen::MatrixXd(c.dist.transpose()));
        writeMatrix(fs, "R", c.R);
        writeMatrix(fs, "t", Eigen::MatrixXd(c.t));
      }
      if (!c.silhouettes.empty()) fs << "silhouettes" << c.silhouettes;
      if (!c.images.empty()) fs << "images" << c.images;
      if (!c.background.empty()) fs << "background" << c.background;
      fs << "}";
    }
    fs << "]";
    fs.release();
  });
}

std::string framePath(const Rig& rig, const std::string& pattern, int frame) {
  return resolvePath(rig.base_dir, formatFramePattern(pattern, frame));
}

std::vector<int> rigFrames(const Rig& rig) {
  std::vector<int> frames;
  if (rig.frames) {
    for (int f = rig.frames->first; f <= rig.frames->second; ++f) frames.push_back(f);
    return frames;
  }
  // Probe frame numbers: every camera must have its file. Look for the first
  // existing frame within a generous start window, then go on while files exist.
  auto all_exist = [&](int f) {
    for (const Camera& c : rig.cameras) {
      const std::string& pat = c.silhouettes.empty() ? c.images : c.silhouettes;
      if (!fs::exists(framePath(rig, pat, f))) return false;
    }
    return true;
  };
  int misses = 0;
  for (int f = 0; misses < 1000; ++f) {
    if (all_exist(f)) {
      frames.push_back(f);
      misses = 0;
    } else {
      ++misses;
    }
  }
  return frames;
}

}  // namespace topopose::io
