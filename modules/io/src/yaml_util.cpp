#include "topopose/io/yaml_util.h"

#include "topopose/common/error.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace topopose::io {

InputError YamlContext::error(const std::string& key, const std::string& what) const {
  std::string msg = file + ": ";
  if (!section.empty()) msg += section + ": ";
  msg += "key \"" + key + "\": " + what;
  return InputError(msg);
}

cv::FileStorage openYaml(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw InputError(path + ": cannot read as YAML");
    return fs;
  } catch (const cv::Exception& e) {
    throw InputError(path + ": not a valid OpenCV YAML file (" + e.err + ")");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // OpenCV's parser throws more than cv::Exception on malformed files.
    throw InputError(path + ": not a valid OpenCV YAML file (" + e.what() + ")");
  }
}

namespace {
cv::FileNode need(const YamlContext& ctx, const cv::FileNode& parent, const std::string& key) {
  if (!parent.isMap()) throw ctx.error(key, "the enclosing node is not a mapping");
  cv::FileNode n = parent[key];
  if (n.isNone()) throw ctx.error(key, "missing");
  return n;
}

Eigen::MatrixXd toEigen(const YamlContext& ctx, const std::string& key, const cv::FileNode& n) {
  if (n.isSeq()) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(n.size()), 1);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const cv::FileNode e = n[static_cast<int>(i)];
      if (!e.isReal() && !e.isInt()) throw ctx.error(key, "expected a list of numbers");
      m(static_cast<Eigen::Index>(i), 0) = static_cast<double>(e);
    }
    return m;
  }
  cv::Mat mat;
  try {
    n >> mat;
  } catch (const cv::Exception& e) {
    throw ctx.error(key, "expected an opencv-matrix (" + e.err + ")");
  }
  if (mat.empty() || mat.channels() != 1) throw ctx.error(key, "expected an opencv-matrix");
  mat.convertTo(mat, CV_64F);
  Eigen::MatrixXd m(mat.rows, mat.cols);
  for (int r = 0; r < mat.rows; ++r)
    for (int c = 0; c < mat.cols; ++c) m(r, c) = mat.at<double>(r, c);
  if (!m.allFinite()) throw ctx.error(key, "contains a non-finite number");
  return m;
}
}  // namespace

double readNumber(const YamlContext& ctx, const cv::FileNode& parent, const std::string& key) {
  const cv::FileNode n = need(ctx, parent, key);
  if (!n.isReal() && !n.isInt()) throw ctx.error(key, "expected a number");
  const double v = static_cast<double>(n);
  if (!std::isfinite(v)) throw ctx.error(key, "expected a finite number");
  return v;
}

std::string readString(const YamlContext& ctx, const cv::FileNode& parent, const std::string& key,
                       const std::string& fallback) {
  if (!parent.isMap()) throw ctx.error(key, "the enclosing node is not a mapping");
  const cv::FileNode n = parent[key];
  if (n.isNone() || n.empty()) return fallback;
  if (!n.isString()) throw ctx.error(key, "expected a string");
  return static_cast<std::string>(n);
}

Eigen::MatrixXd readMatrixAny(const YamlContext& ctx, const cv::FileNode& parent,
                              const std::string& key) {
  return toEigen(ctx, key, need(ctx, parent, key));
}

Eigen::VectorXd readVector(const YamlContext& ctx, const cv::FileNode& parent,
                           const std::string& key, int n) {
  const Eigen::MatrixXd m = readMatrixAny(ctx, parent, key);
  if (m.size() != n) {
    std::ostringstream msg;
    msg << "expected " << n << " numbers, got " << m.size();
    throw ctx.error(key, msg.str());
  }
  return Eigen::Map<const Eigen::VectorXd>(m.data(), n);
}

Eigen::MatrixXd readMatrix(const YamlContext& ctx, const cv::FileNode& parent,
                           const std::string& key, int rows, int cols) {
  const Eigen::MatrixXd m = readMatrixAny(ctx, parent, key);
  if (m.rows() != rows || m.cols() != cols) {
    std::ostringstream msg;
    msg << "expected a " << rows << "x" << cols << " matrix, got " << m.rows() << "x" << m.cols();
    throw ctx.error(key, msg.str());
  }
  return m;
}

Eigen::Vector3d readUp(const YamlContext& ctx, const cv::FileNode& root) {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (!root["up"].empty()) up = readVector(ctx, root, "up", 3);
  if (!(up.norm() > 0)) throw ctx.error("up", "expected a non-zero direction [x, y, z]");
  return up.normalized();
}

void writeVector(cv::FileStorage& fs, const std::string& key, const Eigen::VectorXd& v) {
  fs << key << "[:";
  for (Eigen::Index i = 0; i < v.size(); ++i) fs << v[i];
  fs << "]";
}

void writeMatrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m) {
  cv::Mat mat(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < mat.rows; ++r)
    for (int c = 0; c < mat.cols; ++c) mat.at<double>(r, c) = m(r, c);
  fs << key << mat;
}

}  // namespace topopose::io
