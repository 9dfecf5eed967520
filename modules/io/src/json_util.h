// Private helpers of the JSON readers: typed access with errors that name
// the source and the key.
#pragma once

#include "topopose/common/error.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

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

inline nlohmann::ordered_json toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace topopose::io::detail
