// BVH (Biovision hierarchy) reader: a recursive-descent parser over tokens
// that remember their line, so that every error names the line at fault.
#include "topopose/io/bvh_io.h"

#include "json_util.h"
#include "topopose/io/result_io.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace topopose::io {

namespace {

struct Token {
  std::string text;
  int line = 0;
};

class BvhParser {
 public:
  BvhParser(const std::string& text, std::string source) : source_(std::move(source)) {
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
      std::istringstream ls(line);
      std::string tok;
      while (ls >> tok) tokens_.push_back({tok, n});
    }
  }

  Bvh parse() {
    expectWord("HIERARCHY");
    bool any_root = false;
    while (pos_ < tokens_.size() && upper(peek().text) == "ROOT") {
      next();
      parseJoint(-1, false);
      any_root = true;
    }
    if (!any_root) fail(at(), "expected ROOT");
    expectWord("MOTION");
    expectWord("FRAMES:");
    const Token& fc = next("the frame count after \"Frames:\"");
    const double frames = number(fc, "a frame count after \"Frames:\"");
    if (frames < 0 || frames != std::floor(frames) || frames > 1e8)
      fail(fc, "expected a non-negative integer frame count after \"Frames:\", got \"" + fc.text +
                   "\"");
    bvh_.frame_count = static_cast<int>(frames);
    expectWord("FRAME");
    expectWord("TIME:");
    const Token& ft = next("the frame time after \"Frame Time:\"");
    bvh_.frame_time = number(ft, "a frame time after \"Frame Time:\"");
    parseMotion(ft.line);
    return std::move(bvh_);
  }

 private:
  [[noreturn]] void fail(const Token& t, const std::string& what) const {
    throw InputError(source_ + ": line " + std::to_string(t.line) + ": " + what);
  }
  [[noreturn]] void failEof(const std::string& expected) const {
    throw InputError(source_ + ": unexpected end of file after line " +
                     std::to_string(lines_.size()) + " (truncated file?): expected " + expected);
  }
  static std::string upper(std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
  }
  const Token& peek() const { return tokens_[pos_]; }
  Token at() const { return pos_ < tokens_.size() ? tokens_[pos_] : Token{"", lines_size()}; }
  int lines_size() const { return static_cast<int>(lines_.size()); }
  const Token& next(const std::string& expected = "more input") {
    if (pos_ >= tokens_.size()) failEof(expected);
    return tokens_[pos_++];
  }
  void expectWord(const std::string& word) {
    const Token& t = next("\"" + word + "\"");
    if (upper(t.text) != word) fail(t, "expected \"" + word + "\", got \"" + t.text + "\"");
  }
  double number(const Token& t, const std::string& what) const {
    const char* s = t.text.c_str();
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || !std::isfinite(v))
      fail(t, "expected " + what + ", got \"" + t.text + "\"");
    return v;
  }
  Eigen::Vector3d offset() {
    expectWord("OFFSET");
    Eigen::Vector3d o;
    for (int i = 0; i < 3; ++i) o[i] = number(next("three OFFSET values"), "an OFFSET value");
    return o;
  }

  void parseJoint(int parent, bool end_site, int depth = 0) {
    // The parser recurses on the hierarchy: bound it far beyond a skeleton's
    // (CMU's is 9 deep) and far below what exhausts the stack.
    constexpr int kMaxDepth = 256;
    if (depth > kMaxDepth)
      fail(at(), "joints nested more than " + std::to_string(kMaxDepth) + " deep");
    BvhJoint j;
    j.parent = parent;
    j.end_site = end_site;
    if (end_site) {
      j.name = bvh_.joints[static_cast<std::size_t>(parent)].name + "_end";
    } else {
      const Token& name = next("a joint name");
      if (name.text == "{") fail(name, "expected a joint name before \"{\"");
      j.name = name.text;
    }
    const Token& open = next("\"{\"");
    if (open.text != "{") fail(open, "expected \"{\" after joint \"" + j.name + "\"");
    j.offset = offset();
    if (!end_site && pos_ < tokens_.size() && upper(peek().text) == "CHANNELS") {
      const Token& kw = next();
      const Token& cnt = next("the number of channels");
      const double n = number(cnt, "a channel count after CHANNELS");
      if (n < 0 || n > 6 || n != std::floor(n))
        fail(cnt, "expected a channel count 0..6 after CHANNELS, got \"" + cnt.text + "\"");
      for (int i = 0; i < static_cast<int>(n); ++i) {
        const Token& c = next(std::to_string(static_cast<int>(n)) + " channel names");
        const std::string u = upper(c.text);
        static const char* const kNames[] = {"XPOSITION", "YPOSITION", "ZPOSITION",
                                             "XROTATION", "YROTATION", "ZROTATION"};
        if (std::find(std::begin(kNames), std::end(kNames), u) == std::end(kNames))
          fail(c, "joint \"" + j.name + "\": CHANNELS " + cnt.text + " (line " +
                      std::to_string(kw.line) + ") expects " + cnt.text +
                      " channel names (Xposition ... Zrotation), got \"" + c.text + "\" as name " +
                      std::to_string(i + 1));
        j.channels.push_back(c.text);
      }
    }
    j.channel_offset = channels_;
    channels_ += static_cast<int>(j.channels.size());
    const int self = static_cast<int>(bvh_.joints.size());
    bvh_.joints.push_back(j);
    while (true) {
      const Token& t = next("\"}\" closing joint \"" + j.name + "\"");
      const std::string u = upper(t.text);
      if (t.text == "}") return;
      if (end_site) fail(t, "expected \"}\" closing the End Site of \"" + j.name + "\"");
      if (u == "JOINT") {
        parseJoint(self, false, depth + 1);
      } else if (u == "END") {
        expectWord("SITE");
        parseJoint(self, true, depth + 1);
      } else {
        fail(t, "expected JOINT, End Site or \"}\" in joint \"" + j.name + "\", got \"" + t.text +
                    "\"");
      }
    }
  }

  void parseMotion(int after_line) {
    // Motion lines: one frame per non-empty line after "Frame Time:".
    if (pos_ < tokens_.size() && tokens_[pos_].line == after_line)
      fail(tokens_[pos_], "unexpected \"" + tokens_[pos_].text + "\" after the frame time");
    // The values are kept as they are read, and the matrix is made at the
    // end: a short file declaring 1e8 frames ("Frames:") is refused without
    // allocating what it declares.
    std::vector<double> motion;
    int frame = 0;
    for (std::size_t li = static_cast<std::size_t>(after_line); li < lines_.size(); ++li) {
      std::istringstream ls(lines_[li]);
      std::vector<std::string> values;
      std::string tok;
      while (ls >> tok) values.push_back(tok);
      if (values.empty()) continue;
      const Token where{"", static_cast<int>(li) + 1};
      if (frame >= bvh_.frame_count)
        fail(where, "more motion lines than \"Frames: " + std::to_string(bvh_.frame_count) + "\"");
      if (static_cast<int>(values.size()) != channels_)
        fail(where, "frame " + std::to_string(frame) + " has " + std::to_string(values.size()) +
                        " values, expected " + std::to_string(channels_) +
                        " (the total number of CHANNELS in the hierarchy)");
      for (int c = 0; c < channels_; ++c)
        motion.push_back(number({values[static_cast<std::size_t>(c)], where.line}, "a motion value"));
      ++frame;
    }
    if (frame < bvh_.frame_count)
      failEof(std::to_string(bvh_.frame_count) + " motion lines (\"Frames: " +
              std::to_string(bvh_.frame_count) + "\"), found " + std::to_string(frame));
    bvh_.motion = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        motion.data(), bvh_.frame_count, channels_);
  }

  std::string source_;
  std::vector<std::string> lines_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int channels_ = 0;
  Bvh bvh_;
};

}  // namespace

Bvh parseBvh(const std::string& text, const std::string& source) {
  return BvhParser(text, source).parse();
}

Bvh readBvh(const std::string& path) { return parseBvh(readTextFile(path), path); }

const std::vector<std::string>& bvhJointRoles() {
  static const std::vector<std::string> roles = {"head",   "neck",   "pelvis", "hand_l",
                                                 "hand_r", "foot_l", "foot_r"};
  return roles;
}

BvhJointMap readBvhJointMap(const std::string& path) {
  const std::vector<std::string>& roles = bvhJointRoles();
  std::string role_list;
  for (const std::string& r : roles) role_list += (role_list.empty() ? "" : ", ") + r;
  const nlohmann::ordered_json j = readJsonFile(path);  // names the file when it is not JSON
  if (!j.is_object())
    throw InputError(path + ": joint map: expected a JSON object mapping joint roles (" + role_list +
                     ") to joint names, e.g. {\"hand_l\": \"LHand\"}, got " + j.dump());
  BvhJointMap out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(roles.begin(), roles.end(), it.key()) == roles.end())
      throw detail::jsonError(path, it.key(), "unknown role (expected one of " + role_list + ")");
    if (!it.value().is_string() || it.value().get<std::string>().empty())
      throw detail::jsonError(path, it.key(),
                              "expected the name of a joint of the BVH file (a non-empty string), got " +
                                  it.value().dump());
    out[it.key()] = it.value().get<std::string>();
  }
  return out;
}

}  // namespace topopose::io
