/** \file cli_util.h
 * \brief Small parsers for option values shared by the subcommands.
 */
#pragma once

#include "topopose/common/error.h"

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace topopose::app {

/** \brief "x,y,z" (n comma-separated numbers; n = 0: any count but none)
 * -> numbers; InputError naming the option when malformed. */
inline std::vector<double> parseNumbers(const std::string& text, std::size_t n,
                                        const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::logic_error&) {
      v.clear();
      break;
    }
  }
  if (n == 0 ? v.empty() : v.size() != n)
    throw InputError(option + ": expected " + (n ? std::to_string(n) + " " : std::string()) +
                     "comma-separated numbers, got \"" + text + "\"");
  return v;
}

/** \brief --voxel-size of a stage command: nullopt when not given (the
 * volume file's own lattice is used), InputError unless positive and finite. */
inline std::optional<double> voxelSizeOption(bool given, double value) {
  if (!given) return std::nullopt;
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError("--voxel-size: expected a positive number, got " + std::to_string(value));
  return value;
}

/** \brief "a,b,c" -> {"a", "b", "c"} (empty items dropped). */
inline std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) items.push_back(item);
  return items;
}

inline Eigen::Vector3d parseVec3(const std::string& text, const std::string& option) {
  const auto v = parseNumbers(text, 3, option);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

}  // namespace topopose::app
