#include "yaml_util.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/size_checks.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include <yaml.h>

namespace topopose::io {

InputError YamlContext::error(const std::string& key, const std::string& what) const {
  std::string msg = file + ": ";
  if (!section.empty()) msg += section + ": ";
  msg += "key \"" + key + "\": " + what;
  return InputError(msg);
}

namespace {

// The parsed tree is the whole file in memory, nested as deep as the file;
// bound both before the parser sees the file. The largest rig we know (9 cameras) is
// 6 kB and 3 levels deep.
constexpr std::size_t kMaxYamlBytes = 1u << 20;
constexpr int kMaxYamlFlowDepth = 16;  // [ and { inside one another
constexpr std::size_t kMaxYamlIndent = 128;

// Nesting, without parsing: flow brackets outside quotes and comments, and
// the indentation of block lines, where the block indicators "- " and "? "
// that open a nested node on the same line count as indentation.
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
      if (quote == '\'') quote = 0;  // a rig's single-quoted scalars end at their line
      continue;
    }
    if (line_start) {
      const bool indicator = (c == '-' || c == '?') &&
                             (i + 1 == text.size() || text[i + 1] == ' ' || text[i + 1] == '\n');
      if (c == ' ' || indicator) {
        if (++indent > kMaxYamlIndent)
          throw InputError(path + ": line " + std::to_string(line) + ": indented more than " +
                           std::to_string(kMaxYamlIndent) +
                           " spaces (nested too deep for a rig file)");
        continue;
      }
      line_start = false;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"')
        ++i;
      else if (c == quote)
        quote = 0;
      continue;
    }
    if (c == '#')
      comment = true;
    else if (c == '"' || c == '\'')
      quote = c;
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

// A document marker (--- or ...) alone on its line, as in every rig file
// (OpenCV's parser, which topopose once used, never returned from "--- v: 1"
// followed by a block sequence).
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

bool YamlNode::isNull() const {
  return kind == Kind::Scalar && plain &&
         (scalar.empty() || scalar == "~" || scalar == "null" || scalar == "Null" ||
          scalar == "NULL");
}

const YamlNode* YamlNode::find(const std::string& key) const {
  if (kind != Kind::Map) return nullptr;
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

namespace {

// Builds the tree of one libyaml event stream without recursion: the
// containers being read are a stack, each node is moved into its parent
// when it ends.
class YamlTreeBuilder {
 public:
  explicit YamlTreeBuilder(const std::string& path) : path_(path) {}

  std::vector<YamlNode> documents;

  void add(const yaml_event_t& e) {
    const int line = static_cast<int>(e.start_mark.line) + 1;
    switch (e.type) {
      case YAML_SCALAR_EVENT: {
        YamlNode n;
        n.line = line;
        n.scalar.assign(reinterpret_cast<const char*>(e.data.scalar.value), e.data.scalar.length);
        n.plain = e.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
        attach(std::move(n));
        break;
      }
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT: {
        if (open_.size() >= kMaxDepth)
          throw InputError(path_ + ": line " + std::to_string(line) + ": nodes nested more than " +
                           std::to_string(kMaxDepth) + " deep (nested too deep for a rig file)");
        Open o;
        o.node.line = line;
        o.node.kind =
            e.type == YAML_MAPPING_START_EVENT ? YamlNode::Kind::Map : YamlNode::Kind::Sequence;
        open_.push_back(std::move(o));
        break;
      }
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT: {
        YamlNode n = std::move(open_.back().node);
        open_.pop_back();
        attach(std::move(n));
        break;
      }
      case YAML_ALIAS_EVENT:
        throw InputError(path_ + ": line " + std::to_string(line) +
                         ": YAML aliases (*name) are not read in a rig file; write the value");
      default:  // stream and document bounds
        break;
    }
  }

 private:
  static constexpr std::size_t kMaxDepth = 32;
  struct Open {
    YamlNode node;
    std::optional<std::string> key;  // a mapping's key waiting for its value
  };

  void attach(YamlNode n) {
    if (open_.empty()) {
      documents.push_back(std::move(n));
      return;
    }
    Open& parent = open_.back();
    if (parent.node.isSequence()) {
      parent.node.items.push_back(std::move(n));
    } else if (!parent.key) {
      if (!n.isScalar())
        throw InputError(path_ + ": line " + std::to_string(n.line) +
                         ": a mapping's key must be a plain word or string");
      if (parent.node.find(n.scalar))
        throw InputError(path_ + ": line " + std::to_string(n.line) + ": key \"" + n.scalar +
                         "\" given twice in one mapping");
      parent.key = std::move(n.scalar);
    } else {
      parent.node.entries.emplace_back(std::move(*parent.key), std::move(n));
      parent.key.reset();
    }
  }

  std::string path_;
  std::vector<Open> open_;
};

// OpenCV writes "%YAML:1.0" as its first line, which is not a YAML 1.1
// directive ("%YAML 1.0"); OpenCV's own reader skips it, so do we (the line
// stays, blank, so that line numbers hold).
std::string withoutOpenCvHeader(std::string text) {
  if (text.rfind("%YAML:", 0) == 0) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    text.replace(0, end, std::string());
  }
  return text;
}

}  // namespace

YamlNode loadYaml(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  const std::string text = withoutOpenCvHeader(readTextFile(path, kMaxYamlBytes));
  checkYamlNesting(path, text);
  checkYamlMarkers(path, text);

  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) throw std::bad_alloc();
  std::unique_ptr<yaml_parser_t, void (*)(yaml_parser_t*)> parser_guard(&parser,
                                                                        yaml_parser_delete);
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                               text.size());
  YamlTreeBuilder builder(path);
  for (bool done = false; !done;) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      std::string problem = parser.problem ? parser.problem : "unreadable";
      if (parser.context)  // e.g. "while scanning a quoted scalar", where it started
        problem += std::string(" ") + parser.context + " that starts on line " +
                   std::to_string(parser.context_mark.line + 1);
      throw InputError(path + ": line " + std::to_string(parser.problem_mark.line + 1) +
                       ": not valid YAML (" + problem + ")");
    }
    std::unique_ptr<yaml_event_t, void (*)(yaml_event_t*)> event_guard(&event, yaml_event_delete);
    done = event.type == YAML_STREAM_END_EVENT;
    builder.add(event);
  }
  std::vector<YamlNode>& docs = builder.documents;
  if (docs.empty() || docs[0].isNull())
    throw InputError(path + ": empty (expected a YAML mapping of keys such as \"volume\")");
  if (docs.size() > 1)
    throw InputError(path + ": holds " + std::to_string(docs.size()) +
                     " YAML documents (expected one)");
  if (!docs[0].isMap())
    throw InputError(path + ": expected a YAML mapping of keys at the top level");
  return std::move(docs[0]);
}

bool hasKey(const YamlNode& parent, const std::string& key) {
  const YamlNode* n = parent.find(key);
  return n && !n->isNull();
}

const YamlNode& needKey(const YamlContext& ctx, const YamlNode& parent, const std::string& key) {
  if (!parent.isMap()) throw ctx.error(key, "the enclosing node is not a mapping");
  if (!hasKey(parent, key)) throw ctx.error(key, "missing");
  return *parent.find(key);
}

namespace {
// A plain (unquoted) scalar that is a whole number in C syntax ("1.", "-2e-3").
std::optional<double> toNumber(const YamlNode& n) {
  if (!n.isScalar() || !n.plain) return std::nullopt;
  const std::string& s = n.scalar;
  double v = 0;
  const char* first = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || first == end) return std::nullopt;
  return v;
}

Eigen::MatrixXd toEigen(const YamlContext& ctx, const std::string& key, const YamlNode& n) {
  if (n.isSequence()) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(n.items.size()), 1);
    for (std::size_t i = 0; i < n.items.size(); ++i) {
      const std::optional<double> v = toNumber(n.items[i]);
      if (!v) throw ctx.error(key, "expected a list of numbers");
      m(static_cast<Eigen::Index>(i), 0) = *v;
    }
    if (!m.allFinite()) throw ctx.error(key, "contains a non-finite number");
    return m;
  }
  if (!n.isMap()) throw ctx.error(key, "expected an opencv-matrix or a list of numbers");
  const std::string expected = "expected an opencv-matrix {rows, cols, dt, data}";
  for (const char* k : {"rows", "cols", "dt", "data"})
    if (!hasKey(n, k)) throw ctx.error(key, expected + " (no " + k + ")");
  const YamlNode &data = *n.find("data"), &dt = *n.find("dt");
  const std::optional<double> rows = toNumber(*n.find("rows")), cols = toNumber(*n.find("cols"));
  if (!rows || !cols || !data.isSequence() || !dt.isScalar()) throw ctx.error(key, expected);
  // A camera's matrices are 3x4 at most (distortion 1x14).
  constexpr int kMaxSide = 64;
  if (!(*rows >= 1 && *cols >= 1 && *rows <= kMaxSide && *cols <= kMaxSide) ||
      *rows != static_cast<int>(*rows) || *cols != static_cast<int>(*cols))
    throw ctx.error(key, "an opencv-matrix of " + n.find("rows")->scalar + "x" +
                             n.find("cols")->scalar + " (expected 1 to " +
                             std::to_string(kMaxSide) + " rows and columns, whole numbers)");
  const int r = static_cast<int>(*rows), cl = static_cast<int>(*cols);
  const std::string type = dt.scalar;
  if (type.size() != 1 || std::string("ucwsifd").find(type[0]) == std::string::npos)
    throw ctx.error(key, "an opencv-matrix of dt \"" + type +
                             "\" (expected one channel of u, c, w, s, i, f or d)");
  if (data.items.size() != static_cast<std::size_t>(r) * static_cast<std::size_t>(cl))
    throw ctx.error(key, "an opencv-matrix of " + std::to_string(r) + "x" + std::to_string(cl) +
                             " with " + std::to_string(data.items.size()) + " values in data");
  Eigen::MatrixXd m(r, cl);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < cl; ++j) {
      const std::optional<double> v = toNumber(data.items[static_cast<std::size_t>(i * cl + j)]);
      if (!v) throw ctx.error(key, "an opencv-matrix whose data is not all numbers");
      m(i, j) = *v;
    }
  if (!m.allFinite()) throw ctx.error(key, "contains a non-finite number");
  return m;
}
}  // namespace

double readNumber(const YamlContext& ctx, const YamlNode& parent, const std::string& key) {
  const std::optional<double> v = toNumber(needKey(ctx, parent, key));
  if (!v) throw ctx.error(key, "expected a number");
  if (!std::isfinite(*v)) throw ctx.error(key, "expected a finite number");
  return *v;
}

std::string readString(const YamlContext& ctx, const YamlNode& parent, const std::string& key,
                       const std::string& fallback) {
  if (!parent.isMap()) throw ctx.error(key, "the enclosing node is not a mapping");
  if (!hasKey(parent, key)) return fallback;
  const YamlNode& n = *parent.find(key);
  if (!n.isScalar()) throw ctx.error(key, "expected a string");
  return n.scalar.empty() ? fallback : n.scalar;
}

Eigen::MatrixXd readMatrixAny(const YamlContext& ctx, const YamlNode& parent,
                              const std::string& key) {
  return toEigen(ctx, key, needKey(ctx, parent, key));
}

Eigen::VectorXd readVector(const YamlContext& ctx, const YamlNode& parent, const std::string& key,
                           int n) {
  const Eigen::MatrixXd m = readMatrixAny(ctx, parent, key);
  if (m.size() != n) {
    std::ostringstream msg;
    msg << "expected " << n << " numbers, got " << m.size();
    throw ctx.error(key, msg.str());
  }
  return Eigen::Map<const Eigen::VectorXd>(m.data(), n);
}

Eigen::MatrixXd readMatrix(const YamlContext& ctx, const YamlNode& parent, const std::string& key,
                           int rows, int cols) {
  const Eigen::MatrixXd m = readMatrixAny(ctx, parent, key);
  if (m.rows() != rows || m.cols() != cols) {
    std::ostringstream msg;
    msg << "expected a " << rows << "x" << cols << " matrix, got " << m.rows() << "x" << m.cols();
    throw ctx.error(key, msg.str());
  }
  return m;
}

Eigen::Vector3d readUp(const YamlContext& ctx, const YamlNode& root) {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (hasKey(root, "up")) up = readVector(ctx, root, "up", 3);
  if (!(up.norm() > 0)) throw ctx.error("up", "expected a non-zero direction [x, y, z]");
  return up.normalized();
}

std::optional<Eigen::Vector3d> readFront(const YamlContext& ctx, const YamlNode& root,
                                         const Eigen::Vector3d& up) {
  if (!hasKey(root, "front")) return std::nullopt;
  const Eigen::Vector3d front = readVector(ctx, root, "front", 3);
  // Only its part across `up` tells left from right.
  const Eigen::Vector3d across = front - front.dot(up) * up;
  if (!(across.norm() > 1e-6 * front.norm()) || !(front.norm() > 0))
    throw ctx.error("front",
                    "expected a direction [x, y, z] not along up (where the subject faces)");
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

void readImageSize(const YamlContext& c, const YamlNode& node, Camera& cam) {
  const Eigen::VectorXd size = readVector(c, node, "image_size", 2);
  // Range first: a double beyond int's converts to nothing defined.
  if (!(size[0] >= 1 && size[1] >= 1 && size[0] <= kMaxImageSide && size[1] <= kMaxImageSide))
    throw c.error("image_size",
                  "expected two integers [width, height] of 1 to " + std::to_string(kMaxImageSide));
  cam.width = static_cast<int>(size[0]);
  cam.height = static_cast<int>(size[1]);
  if (size[0] != cam.width || size[1] != cam.height)
    throw c.error("image_size", "expected two positive integers [width, height]");
}

Eigen::Matrix3d readRotation(const YamlContext& c, const YamlNode& node) {
  const Eigen::MatrixXd R = readMatrixAny(c, node, "R");
  if (R.rows() == 3 && R.cols() == 3) return R;
  if (R.size() == 3) return rodrigues(Eigen::Vector3d(R(0), R(1), R(2)));
  std::ostringstream m;
  m << "expected a 3x3 rotation matrix or a 3x1 Rodrigues vector, got " << R.rows() << "x"
    << R.cols();
  throw c.error("R", m.str());
}

Eigen::Vector3d readTranslation(const YamlContext& c, const YamlNode& node) {
  const Eigen::MatrixXd t = readMatrixAny(c, node, "t");
  if (t.size() != 3) throw c.error("t", "expected a 3x1 translation");
  return Eigen::Vector3d(t(0), t(1), t(2));
}

void readDistortion(const YamlContext& c, const YamlNode& node, Camera& cam) {
  if (!hasKey(node, "dist")) return;
  const Eigen::MatrixXd d = readMatrixAny(c, node, "dist");
  if (d.size() != 4 && d.size() != 5)
    throw c.error("dist", "expected 4 or 5 coefficients k1 k2 p1 p2 [k3]");
  cam.has_dist = true;
  for (Eigen::Index i = 0; i < d.size(); ++i) cam.dist[i] = d(i);
}

void checkFramePattern(const YamlContext& c, const std::string& key, const std::string& pattern) {
  try {
    (void)formatFramePattern(pattern, 0);
  } catch (const InputError& e) {
    throw c.error(key, e.what());
  }
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> readVolumeBox(const YamlContext& vctx,
                                                          const YamlNode& vol) {
  const Eigen::Vector3d min = readVector(vctx, vol, "min", 3);
  const Eigen::Vector3d max = readVector(vctx, vol, "max", 3);
  if (!((max - min).minCoeff() > 0)) throw vctx.error("max", "must be greater than min on every axis");
  return {min, max};
}

std::optional<std::pair<int, int>> readFrameRange(const YamlContext& ctx, const YamlNode& root) {
  if (!hasKey(root, "frames")) return std::nullopt;
  return parseFrameRange(readString(ctx, root, "frames", ""), ctx.file + ": key \"frames\"");
}

void writeVolumeBox(cv::FileStorage& fs, const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  writeVector(fs, "min", min);
  writeVector(fs, "max", max);
}

std::vector<int> probeFrames(const std::optional<std::pair<int, int>>& range,
                             const std::function<bool(int)>& complete) {
  std::vector<int> frames;
  if (range) {
    for (int f = range->first; f <= range->second; ++f) frames.push_back(f);
    return frames;
  }
  int misses = 0;
  for (int f = 0; misses < 1000; ++f) {
    if (complete(f)) {
      frames.push_back(f);
      misses = 0;
    } else {
      ++misses;
    }
  }
  return frames;
}

void writeRigYaml(const std::string& path, const Eigen::Vector3d& up,
                  const std::optional<Eigen::Vector3d>& front,
                  const std::function<void(cv::FileStorage&)>& body) {
  writeAtomicWith(path, [&](const std::string& tmp) {
    cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw InputError(path + ": cannot open for writing");
    writeVector(fs, "up", up);
    if (front) writeVector(fs, "front", *front);
    body(fs);
    fs.release();
  });
}

void writeFrameRange(cv::FileStorage& fs, const std::optional<std::pair<int, int>>& frames) {
  if (frames)
    fs << "frames" << (std::to_string(frames->first) + ":" + std::to_string(frames->second));
}

void writeCameraCalibration(cv::FileStorage& fs, const Camera& c, bool projection) {
  fs << "{";
  fs << "name" << c.name;
  fs << "image_size"
     << "[:" << c.width << c.height << "]";
  if (c.has_P && projection) {
    writeMatrix(fs, "P", c.P);
    return;
  }
  writeMatrix(fs, "K", c.K);
  if (c.has_dist) writeMatrix(fs, "dist", Eigen::MatrixXd(c.dist.transpose()));
  writeMatrix(fs, "R", c.R);
  writeMatrix(fs, "t", Eigen::MatrixXd(c.t));
}

}  // namespace topopose::io
