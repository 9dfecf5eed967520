/** \file tree_io.h
 * \brief The data tree as JSON: the "tree" object of FORMATS.md section 3,
 * {"vertices": [{"id", "position", "kind", ["tip"], ["anchor"]}],
 *  "edges": [{"a", "b", "weight", "infinite"}]}, read from a bare file or
 * from the "tree" key of a result file.
 */
#pragma once

#include "topopose/common/tree.h"

#include <nlohmann/json.hpp>

#include <string>

namespace topopose::io {

/** \brief The JSON of a data tree (the "tree" object above). */
nlohmann::ordered_json treeToJson(const SkeletonTree& tree);
/** \brief Throws InputError naming `source` and the key at fault. */
SkeletonTree treeFromJson(const nlohmann::ordered_json& j, const std::string& source);

/** \brief Reads a tree file: a bare tree object or a result with a "tree" key. */
SkeletonTree readTree(const std::string& path);
/** \brief Writes a bare tree file atomically. */
void writeTree(const SkeletonTree& tree, const std::string& path);

}  // namespace topopose::io
