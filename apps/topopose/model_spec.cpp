#include "model_spec.h"

#include "topopose/io/model_io.h"

namespace topopose::app {

std::vector<std::string> modelDirs() { return io::modelSearchDirs(TOPOPOSE_DATA_DIR); }

ModelTree loadModel(const std::string& name_or_path) {
  return io::readModel(name_or_path, modelDirs());
}

double defaultThickness(const ModelTree& model) { return model.name == "hand" ? 0.04 : 0.3; }

}  // namespace topopose::app
