#include "topopose/io/yaml_util.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"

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

namespace {

// OpenCV's YAML parser builds the whole file in memory and recurses on its
// nesting; bound both before it sees the file. The largest rig we know
// (9 cameras) is 6 kB and 3 levels deep.
constexpr std::size_t kMaxYamlBytes = 1u << 20;
constexpr int kMaxYamlFlowDepth = 16;  // [ and { inside one another
constexpr std::size_t kMaxYamlIndent = 128;

// Nesting, without parsing: flow brackets outside quotes and comments, and
// the indentation of block lines.
void checkYamlNesting(const std::string& path, const std::string& text) {
  int depth = 0, line = 1;
  char quote = 0;
  bool comment = false, line_start = true;
  std::size_t indent = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      line_start = true;
      indent = 0;
      if (quote == '\'') quote = 0;  // OpenCV's single-quoted scalars end at the line
      continue;
    }
    if (line_start) {
      if (c == ' ') {
        if (++indent > kMaxYamlIndent)
          throw InputError(path + ": line " + std::to_string(line) + ": indented more than " +
                           std::to_string(kMaxYamlIndent) + " spaces (nested too deep for a rig file)");
        continue;
      }
      line_start = false;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') comment = true;
    else if (c == '"' || c == '\'') quote = c;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxYamlFlowDepth)
        throw InputError(path + ": line " + std::to_string(line) + ": more than " +
                         std::to_string(kMaxYamlFlowDepth) +
                         " [ or { inside one another (nested too deep for a rig file)");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// A document marker (--- or ...) alone on its line: OpenCV's parser never
// returns from "--- v: 1" followed by a block sequence (found by
// fuzz_depth_rig; a rig file has the marker alone on its line).
void checkYamlMarkers(const std::string& path, const std::string& text) {
  std::size_t start = 0;
  for (int line = 1; start < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string l = text.substr(start, end - start);
    if (l.rfind("---", 0) == 0 || l.rfind("...", 0) == 0) {
      const std::size_t rest = l.find_first_not_of(" \t\r", 3);
      if (rest != std::string::npos && l[rest] != '#')
        throw InputError(path + ": line " + std::to_string(line) + ": \"" + l.substr(0, 3) +
                         "\" must be alone on its line (a rig file's document start is \"---\")");
    }
    start = end + 1;
  }
}

}  // namespace

cv::FileStorage openYaml(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  const std::string text = readTextFile(path, kMaxYamlBytes);
  checkYamlNesting(path, text);
  checkYamlMarkers(path, text);
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY |
                                 cv::FileStorage::FORMAT_YAML);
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
  // OpenCV allocates rows x cols before reading the data: check that the
  // data is there, and that the size is one of a camera's matrices (3x4 at
  // most; distortion 1x14), before it does.
  if (!n.isMap()) throw ctx.error(key, "expected an opencv-matrix or a list of numbers");
  const cv::FileNode rows = n["rows"], cols = n["cols"], data = n["data"], dt = n["dt"];
  if (!rows.isInt() || !cols.isInt() || !data.isSeq() || !dt.isString())
    throw ctx.error(key, "expected an opencv-matrix {rows, cols, dt, data}");
  const int r = static_cast<int>(rows), cl = static_cast<int>(cols);
  constexpr int kMaxSide = 64;
  if (r < 1 || cl < 1 || r > kMaxSide || cl > kMaxSide)
    throw ctx.error(key, "an opencv-matrix of " + std::to_string(r) + "x" + std::to_string(cl) +
                             " (expected 1 to " + std::to_string(kMaxSide) + " rows and columns)");
  const std::string type = static_cast<std::string>(dt);
  if (type.size() != 1 || std::string("ucwsifd").find(type[0]) == std::string::npos)
    throw ctx.error(key, "an opencv-matrix of dt \"" + type +
                             "\" (expected one channel of u, c, w, s, i, f or d)");
  if (data.size() != static_cast<std::size_t>(r) * static_cast<std::size_t>(cl))
    throw ctx.error(key, "an opencv-matrix of " + std::to_string(r) + "x" + std::to_string(cl) +
                             " with " + std::to_string(data.size()) + " values in data");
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

std::optional<Eigen::Vector3d> readFront(const YamlContext& ctx, const cv::FileNode& root,
                                         const Eigen::Vector3d& up) {
  if (root["front"].empty()) return std::nullopt;
  const Eigen::Vector3d front = readVector(ctx, root, "front", 3);
  // Only its part across `up` tells left from right.
  const Eigen::Vector3d across = front - front.dot(up) * up;
  if (!(across.norm() > 1e-6 * front.norm()) || !(front.norm() > 0))
    throw ctx.error("front", "expected a direction [x, y, z] not along up (where the subject faces)");
  return front.normalized();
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
