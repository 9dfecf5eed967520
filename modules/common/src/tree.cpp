#include "topopose/common/tree.h"

#include <numeric>

namespace topopose {

const char* toString(VertexKind kind) {
  switch (kind) {
    case VertexKind::Ending: return "ending";
    case VertexKind::Junction: return "junction";
    case VertexKind::Isolated: return "isolated";
    case VertexKind::Linking: return "linking";
  }
  return "ending";
}

std::optional<VertexKind> vertexKindFromString(const std::string& name) {
  for (VertexKind k : {VertexKind::Ending, VertexKind::Junction, VertexKind::Isolated,
                       VertexKind::Linking})
    if (name == toString(k)) return k;
  return std::nullopt;
}

std::vector<std::vector<int>> SkeletonTree::incidentEdges() const {
  std::vector<std::vector<int>> inc(vertices.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    inc[static_cast<std::size_t>(edges[e].a)].push_back(static_cast<int>(e));
    inc[static_cast<std::size_t>(edges[e].b)].push_back(static_cast<int>(e));
  }
  return inc;
}

bool edgesFormTree(std::size_t n, const std::vector<std::pair<int, int>>& edges) {
  if (n == 0 || edges.size() != n - 1) return false;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const auto& [a, b] : edges) {
    if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= n || static_cast<std::size_t>(b) >= n)
      return false;
    const int ra = find(a), rb = find(b);
    if (ra == rb) return false;
    parent[static_cast<std::size_t>(ra)] = rb;
  }
  return true;
}

bool SkeletonTree::isTree() const {
  std::vector<std::pair<int, int>> e;
  for (const TreeEdge& x : edges) e.emplace_back(x.a, x.b);
  return edgesFormTree(vertices.size(), e);
}

}  // namespace topopose
