#include "model_spec.h"

#include "topopose/io/model_io.h"

namespace topopose::app {

std::vector<std::string> modelDirs() { return io::modelSearchDirs(TOPOPOSE_DATA_DIR); }

ModelTree loadModel(const std::string& name_or_path) {
  return io::readModel(name_or_path, modelDirs());
}

ScoringSpec scoringSpec(const ModelTree& model) {
  ScoringSpec spec;
  const std::vector<int> degree = model.degrees();
  for (std::size_t p = 0; p < model.parts.size(); ++p) {
    if (degree[p] != 1) continue;
    bool infinite = false;
    for (const ModelEdge& e : model.edges)
      if ((e.a == static_cast<int>(p) || e.b == static_cast<int>(p)) && e.infinite) infinite = true;
    if (!infinite) spec.extremities.insert(model.parts[p]);
  }
  for (const auto& group : model.symmetric) {
    std::vector<std::string> names;
    for (int i : group) names.push_back(model.parts[static_cast<std::size_t>(i)]);
    spec.symmetric.push_back(names);
  }
  return spec;
}

double defaultThickness(const ModelTree& model) { return model.name == "hand" ? 0.04 : 0.3; }

}  // namespace topopose::app
