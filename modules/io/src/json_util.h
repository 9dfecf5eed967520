// Private helpers of the JSON readers: typed access with errors that name
// the source and the key.
#pragma once

#include "topopose/common/error.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace topopose::io::detail {

inline InputError jsonError(const std::string& source, const std::string& key,
                            const std::string& what) {
  return InputError(source + ": key \"" + key + "\": " + what);
}

inline const nlohmann::ordered_json& need(const nlohmann::ordered_json& j, const std::string& key,
                                  const std::string& source, const std::string& where) {
  if (!j.is_object()) throw jsonError(source, where, "expected an object");
  auto it = j.find(key);
  if (it == j.end()) throw jsonError(source, where.empty() ? key : where + "." + key, "missing");
  return *it;
}

inline double number(const nlohmann::ordered_json& v, const std::string& source, const std::string& key) {
  if (!v.is_number()) throw jsonError(source, key, "expected a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw jsonError(source, key, "expected a finite number");
  return d;
}

inline Eigen::Vector3d vec3(const nlohmann::ordered_json& v, const std::string& source,
                            const std::string& key) {
  if (!v.is_array() || v.size() != 3)
    throw jsonError(source, key, "expected [x, y, z], got " + v.dump());
  return Eigen::Vector3d(number(v[0], source, key), number(v[1], source, key),
                         number(v[2], source, key));
}

/** \brief Deepest nesting of arrays and objects a JSON file may have: far
 * beyond any file we write (4), and shallow enough that dump() and the
 * destructors, which recurse, cannot exhaust the stack. */
constexpr std::size_t kMaxJsonDepth = 512;

/** \brief Builds the document from nlohmann's SAX events, keeping the path of
 * keys and indices to the current value, so that an error (a syntax error,
 * a number beyond double's range, nesting too deep) names where it is. */
template <class Json>
class PathTrackingSax {
 public:
  using number_integer_t = typename Json::number_integer_t;
  using number_unsigned_t = typename Json::number_unsigned_t;
  using number_float_t = typename Json::number_float_t;
  using string_t = typename Json::string_t;
  using binary_t = typename Json::binary_t;

  explicit PathTrackingSax(Json& root) : dom_(root, true) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) { return value() && dom_.number_float(v, s); }
  bool string(string_t& v) { return value() && dom_.string(v); }
  bool binary(binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
  bool key(string_t& k) {
    if (!path_.empty()) path_.back().key = k;
    return dom_.key(k);
  }
  bool end_object() { return close() && dom_.end_object(); }
  bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
  bool end_array() { return close() && dom_.end_array(); }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception& e) {
    position_ = position;
    // A number out of range is one token; a syntax error's "last read" can
    // span lines: there the place is where the parser stopped.
    token_length_ = e.id == 406 ? token.size() : 0;
    has_position_ = true;
    what_ = e.what();
    // nlohmann's messages start with "[json.exception.parse_error.101] parse
    // error at line 1, column 5: ": the id means nothing to a user and the
    // place is said once, with the key.
    const auto close_bracket = what_.find("] ");
    if (!what_.empty() && what_[0] == '[' && close_bracket != std::string::npos)
      what_ = what_.substr(close_bracket + 2);
    if (what_.rfind("parse error", 0) == 0) {
      const auto colon = what_.find(": ");
      if (colon != std::string::npos) what_ = what_.substr(colon + 2);
    }
    failed_ = true;
    return false;
  }

  bool failed() const { return failed_; }
  const std::string& what() const { return what_; }
  /** \brief Characters read when the parser stopped; absent when a limit of
   * ours (the depth) stopped it. */
  std::optional<std::size_t> position() const {
    return has_position_ ? std::optional<std::size_t>(position_) : std::nullopt;
  }
  /** \brief Length of the token at fault, which ends at position(). */
  std::size_t tokenLength() const { return token_length_; }
  /** \brief "joints[3].position[1]": where the parser stopped ("" at the top). */
  std::string where() const {
    // The innermost level is reading its next element (the one at fault);
    // the outer ones are inside their last element.
    std::string s;
    for (std::size_t i = 0; i < path_.size(); ++i) {
      const Level& l = path_[i];
      if (l.array) {
        const std::size_t index = i + 1 == path_.size() ? l.next : l.next - 1;
        s += "[" + std::to_string(index) + "]";
      } else if (!l.key.empty()) {
        s += (s.empty() ? "" : ".") + l.key;
      }
      if (s.size() > 160) return s.substr(0, 160) + "...";  // nested too deep to say whole
    }
    return s;
  }

 private:
  struct Level {
    bool array = false;
    std::size_t next = 0;  // arrays: index of the next element
    std::string key;       // objects: the current key
  };
  bool value() {
    if (!path_.empty() && path_.back().array) ++path_.back().next;
    return true;
  }
  bool open(bool array) {
    value();
    if (path_.size() >= kMaxJsonDepth) {
      what_ = "nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays or objects";
      failed_ = true;
      return false;
    }
    path_.push_back(Level{array, 0, {}});
    return true;
  }
  bool close() {
    if (!path_.empty()) path_.pop_back();
    return true;
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::vector<Level> path_;
  bool failed_ = false;
  std::string what_;
  std::size_t position_ = 0;
  std::size_t token_length_ = 0;
  bool has_position_ = false;
};

/** \brief Parses JSON text read from `source`; every failure (syntax, a number
 * out of double's range such as 1e400, nesting too deep) is one InputError
 * naming the file, the line and column, and the key where it happened. */
template <class Json>
Json parseJson(const std::string& text, const std::string& source) {
  Json j;
  PathTrackingSax<Json> sax(j);
  bool ok = false;
  try {
    ok = Json::sax_parse(text, &sax);
  } catch (const nlohmann::json::exception& e) {  // defensive: the SAX handler does not throw
    throw InputError(source + ": not valid JSON (" + e.what() + ")");
  }
  if (ok && !sax.failed()) return j;
  std::string at;
  if (const auto position = sax.position()) {
    std::size_t line = 1, column = 0;
    const std::size_t end = std::min(*position, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 0;
      } else {
        ++column;
      }
    }
    // The column where the token at fault starts ("1e400", "tru").
    const std::size_t n = sax.tokenLength();
    const std::size_t start = n == 0 ? column : column >= n ? column - n + 1 : 1;
    at = " at line " + std::to_string(line) + ", column " + std::to_string(std::max<std::size_t>(start, 1));
  }
  const std::string where = sax.where();
  throw InputError(source + ": not valid JSON" + at +
                   (where.empty() ? "" : (at.empty() ? " at" : ",") + std::string(" key \"") + where + "\"") +
                   ": " + sax.what());
}

inline nlohmann::ordered_json toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace topopose::io::detail
