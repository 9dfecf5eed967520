/** \file yaml_util.h
 * \brief Helpers for the cv::FileStorage YAML readers (rig.yaml,
 * depth_rig.yaml): typed reads of keys that throw InputError naming the
 * file, the section and the key, and writers of vectors and matrices.
 */
#pragma once

#include "topopose/common/error.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>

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

/** \brief Opens a YAML file (InputError naming it when missing or unparsable). */
cv::FileStorage openYaml(const std::string& path);

double readNumber(const YamlContext& ctx, const cv::FileNode& parent, const std::string& key);
std::string readString(const YamlContext& ctx, const cv::FileNode& parent, const std::string& key,
                       const std::string& fallback);
/** \brief A sequence of exactly n numbers (or an n-element opencv-matrix). */
Eigen::VectorXd readVector(const YamlContext& ctx, const cv::FileNode& parent,
                           const std::string& key, int n);
/** \brief An opencv-matrix of exactly rows x cols. */
Eigen::MatrixXd readMatrix(const YamlContext& ctx, const cv::FileNode& parent,
                           const std::string& key, int rows, int cols);
/** \brief An opencv-matrix (or a plain sequence, as a column) of any size. */
Eigen::MatrixXd readMatrixAny(const YamlContext& ctx, const cv::FileNode& parent,
                              const std::string& key);

/** \brief Runs a reader, turning OpenCV's own errors (a node of the wrong
 * kind: a list where a mapping belongs, ...) into an InputError naming `path`. */
template <class Read>
auto withYamlErrors(const std::string& path, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const cv::Exception& e) {
    throw InputError(path + ": malformed file (" + e.err + ")");
  }
}

/** \brief The optional top-level "up" direction, normalised (default +z). */
Eigen::Vector3d readUp(const YamlContext& ctx, const cv::FileNode& root);

/** \brief The optional `front` key: where the subject faces in the first
 * frame ([x, y, z], not along `up`); nullopt when absent. */
std::optional<Eigen::Vector3d> readFront(const YamlContext& ctx, const cv::FileNode& root,
                                         const Eigen::Vector3d& up);

void writeVector(cv::FileStorage& fs, const std::string& key, const Eigen::VectorXd& v);
void writeMatrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m);

}  // namespace topopose::io
