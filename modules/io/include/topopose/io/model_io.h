/** \file model_io.h
 * \brief Model trees as JSON (FORMATS.md section 5), the built-in models
 * (human, hand, quadruped in data/models), and model trees derived from a
 * BVH skeleton.
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/io/bvh_io.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace topopose::io {

/** \brief The names of the models shipped with the tool. */
const std::vector<std::string>& builtinModelNames();

/** \brief Folders searched for built-in models, in order: $TOPOPOSE_MODELS_DIR
 * (when set), ../share/topopose/models next to the running executable when it
 * exists (or ../../share/topopose/models: the full tool, installed in
 * libexec/topopose; an installed tool uses its own models, wherever its
 * source tree is), then `data_dir`/models (when not empty: the source tree's, for a tool
 * run from its build tree). */
std::vector<std::string> modelSearchDirs(const std::string& data_dir);

/** \brief The file of a model given by a built-in name ("human") or a path
 * ("my_model.json"); InputError when a built-in cannot be found. */
std::string resolveModelPath(const std::string& name_or_path,
                             const std::vector<std::string>& search_dirs);

/** \brief Parses and validates a model. Throws InputError naming `source`,
 * the key at fault and why: missing or mistyped key, unknown part, duplicate
 * part, the edges are not a tree, negative length, bad direction, bad
 * chirality, bad between or symmetric group. */
ModelTree modelFromJson(const nlohmann::ordered_json& j, const std::string& source);
/** \brief The JSON of a model tree, as FORMATS.md section 5 (what
 * modelFromJson reads back). */
nlohmann::ordered_json modelToJson(const ModelTree& model);

/** \brief readModel("hand", dirs) or readModel("path/model.json", dirs). */
ModelTree readModel(const std::string& name_or_path, const std::vector<std::string>& search_dirs);
/** \brief Reads a model file by path only. */
ModelTree readModelFile(const std::string& path);
/** \brief Writes a model file (modelToJson) atomically. */
void writeModel(const ModelTree& model, const std::string& path);

/** \brief A model tree from a BVH skeleton: every end site becomes a part
 * (named after the joint it ends), every joint with two or more children
 * and the root a junction part, and each chain of single-child joints
 * between them one edge whose length is the sum of the joint offsets along
 * it. Ends whose name contains one of `drop` (e.g. "Eye") are removed with
 * their branch first. Parts whose names differ only by Left/Right, left/right,
 * _l/_r, L_/R_ or .L/.R form symmetric groups. Throws InputError when the
 * skeleton has no joints or several roots. */
ModelTree modelFromBvh(const Bvh& bvh, const std::string& name,
                       const std::vector<std::string>& drop = {});

}  // namespace topopose::io
