/** \file truth_io.h
 * \brief Ground truth files for evaluation (FORMATS.md section 4):
 * `TRUTH/<frame>.json` = {"frame": 12, "parts": {"head": [x, y, z], ...}}.
 * The reader validates everything and names the file and the key at fault.
 */
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <string>

namespace topopose::io {

/** \brief The true positions of the model parts in one frame (model part names). */
struct Truth {
  int frame = 0;  ///< frame number
  std::map<std::string, Eigen::Vector3d> parts;  ///< part name -> world position (metres)
};

/** \brief The JSON of a truth file. */
nlohmann::json truthToJson(const Truth& truth);
/** \brief Throws InputError naming `source` and the key: "frame" must be an
 * integer >= 0, "parts" an object of name -> [x, y, z] finite numbers. */
Truth truthFromJson(const nlohmann::json& j, const std::string& source);

/** \brief Reads one truth file (InputError when missing, not JSON, or invalid). */
Truth readTruth(const std::string& path);
/** \brief Writes one truth file atomically (temporary name, then rename). */
void writeTruth(const Truth& truth, const std::string& path);

/** \brief Path of the truth file of a frame in a truth folder: DIR/\<frame\>.json. */
std::string truthPath(const std::string& dir, int frame);

/** \brief Every `<number>.json` file of a truth folder, by frame. InputError
 * when the folder is missing, a file is invalid, or a file's "frame" differs
 * from its name. Other files are ignored. */
std::map<int, Truth> readTruthDir(const std::string& dir);

}  // namespace topopose::io
