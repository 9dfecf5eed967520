/** \file yaml_util.h
 * \brief Helpers for the YAML readers (rig.yaml, depth_rig.yaml): the file
 * is parsed by libyaml (the reference YAML parser, a state machine without
 * recursion), never by OpenCV's FileStorage parser or yaml-cpp (both hang on
 * some malformed files), after bounds on its size and nesting; typed reads
 * of keys throw InputError naming the file, the section and the key. The files are still written
 * with cv::FileStorage, so OpenCV tools read what topopose writes and topopose reads OpenCV's
 * calibration output. Private to the io module.
 */
#pragma once

#include "topopose/common/camera.h"
#include "topopose/common/error.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <functional>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace topopose::io {

/** \brief Where a key is read from, for error messages. */
struct YamlContext {
  std::string file;
  std::string section;  ///< e.g. "camera cam03" ("" at the top level)

  YamlContext child(const std::string& s) const {
    return {file, section.empty() ? s : section + ", " + s};
  }
  /** \brief "<file>: <section>: key "<key>": <what>" as an InputError. */
  InputError error(const std::string& key, const std::string& what) const;
};

/** \brief A parsed YAML node: a scalar, a sequence or a mapping (keys are
 * scalars, in file order, each once). */
struct YamlNode {
  enum class Kind { Scalar, Sequence, Map };
  Kind kind = Kind::Scalar;
  std::string scalar;           ///< a scalar's text
  bool plain = false;           ///< an unquoted scalar (numbers are plain)
  int line = 0;                 ///< 1-based line where the node starts
  std::vector<YamlNode> items;  ///< a sequence's
  std::vector<std::pair<std::string, YamlNode>> entries;  ///< a mapping's

  bool isMap() const { return kind == Kind::Map; }
  bool isSequence() const { return kind == Kind::Sequence; }
  bool isScalar() const { return kind == Kind::Scalar; }
  /** \brief An empty plain scalar, "~" or "null" (a key without a value). */
  bool isNull() const;
  /** \brief A mapping's value for `key` (nullptr when absent or not a mapping). */
  const YamlNode* find(const std::string& key) const;
};

/** \brief Parses a YAML file of one document whose top level is a mapping
 * (InputError naming it when missing, too large, nested too deep or not
 * valid YAML, with the line). */
YamlNode loadYaml(const std::string& path);

/** \brief Whether `parent` is a mapping holding `key` with a non-null value. */
bool hasKey(const YamlNode& parent, const std::string& key);
/** \brief parent[key]: InputError when `parent` is not a mapping or the key is missing. */
const YamlNode& needKey(const YamlContext& ctx, const YamlNode& parent, const std::string& key);

double readNumber(const YamlContext& ctx, const YamlNode& parent, const std::string& key);
std::string readString(const YamlContext& ctx, const YamlNode& parent, const std::string& key,
                       const std::string& fallback);
/** \brief A sequence of exactly n numbers (or an n-element opencv-matrix). */
Eigen::VectorXd readVector(const YamlContext& ctx, const YamlNode& parent, const std::string& key,
                           int n);
/** \brief An opencv-matrix of exactly rows x cols. */
Eigen::MatrixXd readMatrix(const YamlContext& ctx, const YamlNode& parent, const std::string& key,
                           int rows, int cols);
/** \brief An opencv-matrix (or a plain sequence, as a column) of any size. */
Eigen::MatrixXd readMatrixAny(const YamlContext& ctx, const YamlNode& parent,
                              const std::string& key);

/** \brief The optional top-level "up" direction, normalised (default +z). */
Eigen::Vector3d readUp(const YamlContext& ctx, const YamlNode& root);

/** \brief The optional `front` key: where the subject faces in the first
 * frame ([x, y, z], not along `up`); nullopt when absent. */
std::optional<Eigen::Vector3d> readFront(const YamlContext& ctx, const YamlNode& root,
                                         const Eigen::Vector3d& up);

void writeVector(cv::FileStorage& fs, const std::string& key, const Eigen::VectorXd& v);
void writeMatrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m);

/** \brief A volume's `min` and `max` corners ([x, y, z] each, max above min
 * on every axis). */
std::pair<Eigen::Vector3d, Eigen::Vector3d> readVolumeBox(const YamlContext& vctx,
                                                          const YamlNode& vol);
/** \brief The non-empty list under `key` (e.g. "cameras"), each item read by
 * `read(item, index)`; `what` names an item in the error ("cameras"). */
template <class T, class Read>
std::vector<T> readList(const YamlContext& ctx, const YamlNode& root, const std::string& key,
                        const std::string& what, Read read) {
  const YamlNode* list = hasKey(root, key) ? root.find(key) : nullptr;
  if (!list || !list->isSequence() || list->items.empty())
    throw ctx.error(key, "missing or empty (expected a list of " + what + ")");
  std::vector<T> out;
  for (std::size_t i = 0; i < list->items.size(); ++i) out.push_back(read(list->items[i], i));
  return out;
}
/** \brief `frames` when the rig file has it ("A:B"). */
std::optional<std::pair<int, int>> readFrameRange(const YamlContext& ctx, const YamlNode& root);

/** \brief A camera's `image_size` [width, height] (integers of 1 to
 * kMaxImageSide) into `cam`. */
void readImageSize(const YamlContext& c, const YamlNode& node, Camera& cam);
/** \brief `R`: a 3x3 rotation matrix or a 3x1 Rodrigues vector. */
Eigen::Matrix3d readRotation(const YamlContext& c, const YamlNode& node);
/** \brief `t`: a 3x1 translation. */
Eigen::Vector3d readTranslation(const YamlContext& c, const YamlNode& node);
/** \brief `dist`, when given (k1 k2 p1 p2 [k3]), into `cam`. */
void readDistortion(const YamlContext& c, const YamlNode& node, Camera& cam);
/** \brief Throws an error on `key` when `pattern` is not a frame pattern. */
void checkFramePattern(const YamlContext& c, const std::string& key, const std::string& pattern);

/** \brief A rig's frame numbers: its `frames` range when it has one, else
 * every number from 0 at which `complete(f)` (every camera has its file),
 * probed until 1000 numbers in a row miss. */
std::vector<int> probeFrames(const std::optional<std::pair<int, int>>& range,
                             const std::function<bool(int)>& complete);

/** \brief Writes a rig file at `path` atomically (io/files.h): `up`, `front`
 * when given, then what `body` writes. InputError when it cannot be written. */
void writeRigYaml(const std::string& path, const Eigen::Vector3d& up,
                  const std::optional<Eigen::Vector3d>& front,
                  const std::function<void(cv::FileStorage&)>& body);
/** \brief `volume: {min: [x, y, z], max: [x, y, z]}`'s inner keys. */
void writeVolumeBox(cv::FileStorage& fs, const Eigen::Vector3d& min, const Eigen::Vector3d& max);
/** \brief `frames: "A:B"` when the rig has a range. */
void writeFrameRange(cv::FileStorage& fs, const std::optional<std::pair<int, int>>& frames);
/** \brief A camera's name, image size and calibration (P when it has one
 * and `projection` allows it, else K, dist, R and t), the keys rig.yaml and
 * depth_rig.yaml share (a depth camera has no P). Leaves the camera's map open. */
void writeCameraCalibration(cv::FileStorage& fs, const Camera& c, bool projection = true);

}  // namespace topopose::io
