/** \file model_spec.h
 * \brief Loading a model by built-in name or path for the CLI, and the
 * defaults the tool takes from it.
 */
#pragma once

#include "topopose/common/model.h"

#include <string>
#include <vector>

namespace topopose::app {

/** \brief Folders where built-in models are looked for (the source tree's
 * data/models, an installed share/topopose/models, $TOPOPOSE_MODELS_DIR). */
std::vector<std::string> modelDirs();

/** \brief A model by built-in name ("human") or path. */
ModelTree loadModel(const std::string& name_or_path);

/** \brief The inside thickness of depth and cloud hulls (world units) for
 * the cameras whose rig gives none and no --thickness: 0.04 for the hand
 * model (fingers are a few centimetres thick), 0.3 for a body. run and hull
 * (with --model) use the same. */
double defaultThickness(const ModelTree& model);

}  // namespace topopose::app
