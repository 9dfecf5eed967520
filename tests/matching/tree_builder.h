// Small helpers to write data trees by hand in the tests.
#pragma once

#include "topopose/common/tree.h"

#include <Eigen/Core>

namespace topopose::test {

struct TreeBuilder {
  SkeletonTree tree;
  int vertex(const Eigen::Vector3d& p, VertexKind kind = VertexKind::Junction) {
    TreeVertex v;
    v.id = static_cast<int>(tree.vertices.size());
    v.position = p;
    v.kind = kind;
    tree.vertices.push_back(v);
    return v.id;
  }
  int leaf(const Eigen::Vector3d& p) { return vertex(p, VertexKind::Ending); }
  /** \brief An edge whose weight is the Euclidean length (or `w` when > 0). */
  void edge(int a, int b, double w = -1, bool infinite = false) {
    TreeEdge e;
    e.a = a;
    e.b = b;
    e.weight = w > 0 ? w
                     : (tree.vertices[static_cast<std::size_t>(a)].position -
                        tree.vertices[static_cast<std::size_t>(b)].position)
                           .norm();
    e.infinite = infinite;
    tree.edges.push_back(e);
  }
};

}  // namespace topopose::test
