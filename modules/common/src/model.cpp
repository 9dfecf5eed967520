#include "topopose/common/model.h"

#include "topopose/common/tree.h"

#include <cmath>
#include <numeric>
#include <set>

namespace topopose {

const char* toString(Chirality c) {
  switch (c) {
    case Chirality::Left: return "left";
    case Chirality::Right: return "right";
    case Chirality::None: return "";
  }
  return "";
}

std::optional<Chirality> chiralityFromString(const std::string& name) {
  if (name == "left") return Chirality::Left;
  if (name == "right") return Chirality::Right;
  if (name.empty() || name == "none") return Chirality::None;
  return std::nullopt;
}

int ModelTree::partIndex(const std::string& part) const {
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (parts[i] == part) return static_cast<int>(i);
  return -1;
}

std::vector<int> ModelTree::degrees() const {
  std::vector<int> d(parts.size(), 0);
  for (const ModelEdge& e : edges) {
    if (e.a >= 0 && static_cast<std::size_t>(e.a) < d.size()) ++d[static_cast<std::size_t>(e.a)];
    if (e.b >= 0 && static_cast<std::size_t>(e.b) < d.size()) ++d[static_cast<std::size_t>(e.b)];
  }
  return d;
}

bool ModelTree::isTree() const {
  std::vector<std::pair<int, int>> e;
  for (const ModelEdge& x : edges) e.emplace_back(x.a, x.b);
  return edgesFormTree(parts.size(), e);
}

std::string ModelTree::check() const {
  if (parts.empty()) return "the model has no parts";
  std::set<std::string> names;
  for (const std::string& p : parts) {
    if (p.empty()) return "a part has an empty name";
    if (!names.insert(p).second) return "part \"" + p + "\" is listed twice";
  }
  const int n = static_cast<int>(parts.size());
  auto valid = [n](int i) { return i >= 0 && i < n; };
  for (const ModelEdge& e : edges) {
    if (!valid(e.a) || !valid(e.b)) return "an edge names a part index out of range";
    if (e.a == e.b) return "edge " + parts[static_cast<std::size_t>(e.a)] + "-" +
                           parts[static_cast<std::size_t>(e.b)] + " joins a part to itself";
    if (!e.infinite && (!std::isfinite(e.length) || e.length < 0))
      return "edge " + parts[static_cast<std::size_t>(e.a)] + "-" +
             parts[static_cast<std::size_t>(e.b)] + " has a negative or non-finite length";
  }
  if (!isTree())
    return "the edges do not form a tree over the parts (" + std::to_string(n) + " parts need " +
           std::to_string(n - 1) + " edges joining all of them without a cycle)";
  for (const CoordinateConstraint& c : coordinate_constraints) {
    if (!valid(c.part) || !valid(c.of)) return "a coordinate constraint names an unknown part";
    if (c.part == c.of) return "a coordinate constraint relates a part to itself";
    if (c.direction == CoordinateConstraint::Direction::Explicit &&
        !(c.explicit_direction.allFinite() && c.explicit_direction.norm() > 0))
      return "a coordinate constraint has a zero or non-finite direction";
  }
  for (const auto& chain : between_constraints) {
    if (chain.size() < 3) return "a between constraint needs at least 3 parts";
    std::set<int> seen;
    for (int p : chain) {
      if (!valid(p)) return "a between constraint names an unknown part";
      if (!seen.insert(p).second) return "a between constraint names a part twice";
    }
  }
  std::set<int> in_group;
  for (int p : facing)
    if (!valid(p)) return "a facing part is unknown";
  for (const auto& group : symmetric) {
    if (group.size() < 2) return "a symmetric group needs at least 2 parts";
    for (int p : group) {
      if (!valid(p)) return "a symmetric group names an unknown part";
      if (!in_group.insert(p).second) return "a part is in two symmetric groups";
    }
  }
  return "";
}

}  // namespace topopose
