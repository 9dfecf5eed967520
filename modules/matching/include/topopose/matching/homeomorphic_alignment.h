/** \file homeomorphic_alignment.h
 * \brief Optimal homeomorphic alignment of two edge-weighted free trees
 * (B. Raynal, M. Couprie, V. Biri, "Homeomorphic Alignment of Edge-Weighted
 * Trees", GbRPR 2009; ALGORITHMS.md section 4): the minimum, over edge
 * deletions (contractions) in both trees that leave homeomorphic trees, of
 * the deleted weight plus |W - W'| over the matched (merged) edges.
 *
 * The first tree is the model, the second the data. Weights may be infinite
 * (|inf - inf| = 0, |inf - x| = inf, deleting an infinite edge costs inf).
 * A merged path that holds an infinite edge is infinite; two infinite paths
 * are compared by their finite parts (an infinite edge has an unknown length,
 * so merging finite edges into it is not free: it costs what they differ by).
 * With normalisation (the default) the finite weights of each tree are
 * scaled to sum to 1, so the distance of two finite trees lies in [0, 2].
 *
 * Memoisation: FD(u,S | v,R) lives in a table over the pairs (u, S subset of
 * N(u)) x (v, R subset of N(v)), i.e. sum 2^deg(u) x sum 2^deg(v) entries (a
 * few thousand for a human), filled on demand; TD(a->c | b->d) in a flat
 * table when n_model^2 n_data^2 <= 2^20 entries, else in a hash map of the
 * entries visited. Each FD state branches on the fate of one branch (see the
 * source), which enumerates the same alignments as the recurrence of
 * ALGORITHMS.md without its redundant orders; the tests check equality with
 * an exhaustive search on thousands of random pairs.
 *
 * Extremities (ALGORITHMS.md section 7): with setExtremityRule, a model
 * leaf is matched only to a data leaf (an ending, never a junction, and
 * never merged with one by a contraction), and with keep_all no model
 * branch is deleted (every branch holds an extremity): an alignment that
 * cannot keep every extremity then costs inf, and the same programme with
 * keep_all off gives the best partial one (its deleted leaves are missing).
 *
 * Thickness: each edge may carry a thickness t (data: the hull radius;
 * model: a relative thickness), and then a second weight, its length times
 * its thickness, scaled so that each tree's finite edges sum to 1 (a share
 * of the limb's "volume"). With weight lambda (setThicknessWeight) an edge
 * weighs w + lambda v: deleting it costs that, and matching model path P
 * with data path Q costs |W(P) - W(Q)| + lambda |V(P) - V(Q)|. The same
 * programme stays exact (the cost is an L1 norm of the two weights). The
 * term counts only when every finite edge of both trees has a thickness
 * (lambda 0: the paper's cost).
 *
 * Limits: the cost grows as S^2 (D 2^(3D) + S^2 D) for S vertices and
 * maximal degree D, so trees beyond AlignmentLimits are refused (status
 * TooLarge) rather than run for minutes. Defaults: data tree <= 40 vertices
 * and degree <= 6, model tree <= 32 vertices and degree <= 8.
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/tree.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace topopose::matching {

/** \brief An edge-weighted free tree over vertices 0..vertex_count-1. */
struct WeightedTree {
  /** \brief One weighted edge. */
  struct Edge {
    int a = 0;  ///< first vertex
    int b = 0;  ///< second vertex
    double weight = 0.0;  ///< length (world units for data, relative for a model)
    bool infinite = false;  ///< an open limb or an edge to a border anchor
    double thickness = 0.0;  ///< 0: unknown
  };
  int vertex_count = 0;  ///< vertices 0..vertex_count-1
  std::vector<Edge> edges;  ///< the edges

  static WeightedTree fromSkeleton(const SkeletonTree& tree);  ///< the data tree (edge radii as thicknesses)
  static WeightedTree fromModel(const ModelTree& model);  ///< the model tree (ModelEdge::thickness)
  /** \brief Every finite edge has a thickness > 0 (and there is one). */
  bool hasThickness() const;
  int maxDegree() const;  ///< largest number of edges at a vertex
  bool isTree() const;  ///< connected and without a cycle
};

/** \brief Largest trees the alignment accepts (see the file comment). */
struct AlignmentLimits {
  int max_data_vertices = 40;  ///< data tree vertices (default 40)
  int max_data_degree = 6;  ///< data tree vertex degree (default 6)
  int max_model_vertices = 32;  ///< model tree vertices (default 32)
  int max_model_degree = 8;  ///< model tree vertex degree (default 8)
};

/** \brief One matched edge of the alignment: a model path merged into one
 * edge matched to a data path merged into one edge (both end at matched
 * vertices); cost |W(model path) - W(data path)| on normalised weights. */
struct MergedEdge {
  std::vector<int> model_path;  ///< model vertices of the merged path, in order
  std::vector<int> data_path;  ///< data vertices of the merged path, in order
  double cost = 0.0;  ///< |W(model path) - W(data path)|, normalised
};

/** \brief The traced-back optimal alignment. */
struct Alignment {
  double distance = std::numeric_limits<double>::infinity();  ///< the optimal cost (normalised weights; infinite: no alignment)
  /** \brief (model vertex, data vertex) pairs of the common kernel. */
  std::vector<std::pair<int, int>> matched;
  std::vector<MergedEdge> merged;  ///< the matched merged edges
  std::vector<int> deleted_model_edges;  ///< edge indices (contracted or in a deleted branch)
  std::vector<int> deleted_data_edges;  ///< data edge indices deleted (contracted or in a deleted branch)
  double deletion_cost = 0.0;  ///< normalised weight of the deleted edges of both trees
  double resize_cost = 0.0;    ///< sum of MergedEdge::cost
  /** \brief Per model vertex: the data vertex it is matched to, or merged into
   * by a contraction; -1 when it is deleted or lies inside a merged path. */
  std::vector<int> model_to_data;
  /** \brief Per data vertex: the model vertex, likewise. */
  std::vector<int> data_to_model;
};

/** \brief The dynamic programme with sparse memoisation and trace-back. */
class HomeomorphicAlignment {
 public:
  /** \brief Outcome of a computation: done, a tree beyond the AlignmentLimits,
   * or an input that is not a tree. */
  enum class Status { Ok, TooLarge, NotATree };
  /** \brief May a model path from..to be matched to a data path from..to? */
  using PairFilter =
      std::function<bool(int model_from, int model_to, int data_from, int data_to)>;

  void setModel(const WeightedTree& model) { model_ = model; }  ///< the model tree
  void setData(const WeightedTree& data) { data_ = data; }  ///< the data tree
  void setNormalize(bool on) { normalize_ = on; }  ///< scale each tree's finite weights to total 1 first (default true)
  void setLimits(const AlignmentLimits& limits) { limits_ = limits; }  ///< largest trees accepted
  const AlignmentLimits& limits() const { return limits_; }  ///< see setLimits()
  /** \brief Coordinate constraints: a filter on (model path, data path) pairs.
   * A contraction of model edge (u, s) onto data vertex v asks filter(u, s, v, v):
   * a constraint that needs a displacement refuses it. */
  void setPairFilter(PairFilter filter) { filter_ = std::move(filter); }
  /** \brief Pins: model vertex i must be matched to data vertex pins[i]
   * (-1: free). A pinned vertex is never deleted nor merged through. */
  void setPins(std::vector<int> pins) { pins_ = std::move(pins); }
  /** \brief Forbidden pairs: model vertex i is never matched (nor merged by a
   * contraction) to the data vertices forbidden[i]. */
  void setForbidden(std::vector<std::vector<int>> forbidden) { forbidden_ = std::move(forbidden); }
  /** \brief Model leaves go to data leaves (on_endings); no model branch is
   * deleted (keep_all). See the file comment. */
  void setExtremityRule(bool on_endings, bool keep_all) {
    on_endings_ = on_endings;
    keep_all_ = keep_all;
  }
  /** \brief lambda of the thickness term (see the file comment); 0 by default. */
  void setThicknessWeight(double lambda) { thickness_weight_ = lambda; }

  /** \brief Runs the programme; fills `out` (distance and trace-back) when Ok. */
  Status compute(Alignment& out);
  /** \brief Why compute() refused, for a person. */
  const std::string& message() const { return message_; }
  /** \brief Number of memo entries filled by the last compute (for benchmarks). */
  std::size_t memoEntries() const { return fd_filled_ + td_filled_; }

 private:
  struct Side {
    int n = 0;
    std::vector<std::vector<std::pair<int, int>>> adj;  ///< (neighbour, edge)
    std::vector<double> w;  ///< normalised edge weights (+ lambda x the thickness weight)
    std::vector<int> nbr_index;  ///< n*n: index of y in adj[x], -1 when not adjacent
    std::vector<int> next;       ///< n*n: neighbour of x on the path to y
    std::vector<double> path;    ///< n*n: finite part of the path weight
    std::vector<char> path_inf;  ///< n*n: the path has an infinite edge
    std::vector<double> branch;  ///< per directed edge slot (x, i): w(x, y) + all beyond y
    std::vector<int> slot;       ///< offset of x's directed edges in `branch`
    std::vector<int> mask_off;   ///< offset of x's neighbour subsets in the FD table
    int mask_total = 0;
    std::vector<char> pinned_beyond;  ///< per directed slot: a pinned vertex at or beyond y
    std::vector<char> leaf;           ///< degree 1
    std::vector<double> len;          ///< per edge: normalised length (0 for an infinite edge)
    std::vector<double> tau;          ///< per edge: lambda x its share of length x thickness (w = len + tau)
    std::vector<double> tpath;        ///< n*n: sum of tau along the path
    void build(const WeightedTree& t, bool normalize, const std::vector<int>* pins, double lambda);
    bool isLeaf(int x) const { return leaf[static_cast<std::size_t>(x)] != 0; }
    int full(int x) const { return (1 << adj[static_cast<std::size_t>(x)].size()) - 1; }
    double br(int x, int i) const {
      return branch[static_cast<std::size_t>(slot[static_cast<std::size_t>(x)] + i)];
    }
    /** \brief Path weight (what deleting it costs), infinite when the path has an infinite edge. */
    double P(int x, int y) const {
      const auto k = static_cast<std::size_t>(x * n + y);
      return path_inf[k] ? std::numeric_limits<double>::infinity() : path[k] + tpath[k];
    }
    /** \brief Cost of matching path x..y here with path b..d of `o`. */
    double diff(int x, int y, const Side& o, int b, int d) const;
    int nx(int x, int y) const { return next[static_cast<std::size_t>(x * n + y)]; }
    int ix(int x, int y) const { return nbr_index[static_cast<std::size_t>(x * n + y)]; }
    int nb(int x, int i) const {
      return adj[static_cast<std::size_t>(x)][static_cast<std::size_t>(i)].first;
    }
    double we(int x, int i) const {
      return w[static_cast<std::size_t>(adj[static_cast<std::size_t>(x)][static_cast<std::size_t>(i)].second)];
    }
  };

  double fd(int u, int S, int v, int R);
  double td(int a, int c, int b, int d);
  double del1(int a, int c) const;  ///< delete model branch a..c and beyond
  double del2(int b, int d) const;
  double sumDel1(int u, int S) const;
  double sumDel2(int v, int R) const;
  bool pinOk(int m, int d) const;
  /** \brief May model vertex m be matched (or contracted onto) data vertex d? */
  bool pairOk(int m, int d) const;
  std::size_t fdIndex(int u, int S, int v, int R) const {
    return static_cast<std::size_t>(m_.mask_off[static_cast<std::size_t>(u)] + S) *
               static_cast<std::size_t>(d_.mask_total) +
           static_cast<std::size_t>(d_.mask_off[static_cast<std::size_t>(v)] + R);
  }
  static std::uint64_t tdKey(int a, int c, int b, int d) {
    return static_cast<std::uint64_t>(a) | static_cast<std::uint64_t>(c) << 16 |
           static_cast<std::uint64_t>(b) << 32 | static_cast<std::uint64_t>(d) << 48;
  }

  void traceFD(int u, int S, int v, int R, Alignment& out);
  void traceTD(int a, int c, int b, int d, Alignment& out);
  void traceDelete1(int a, int c, Alignment& out);
  void traceDelete2(int b, int d, Alignment& out);
  void deleteBeyond1(int a, int c, Alignment& out);
  void deleteBeyond2(int b, int d, Alignment& out);

  WeightedTree model_;
  WeightedTree data_;
  bool normalize_ = true;
  AlignmentLimits limits_;
  PairFilter filter_;
  std::vector<int> pins_;
  std::vector<std::vector<int>> forbidden_;
  bool on_endings_ = false;
  bool keep_all_ = false;
  double thickness_weight_ = 0.0;
  std::string message_;

  Side m_, d_;
  std::vector<double> fd_val_;
  std::vector<std::uint32_t> fd_choice_;
  std::size_t fd_filled_ = 0;
  // TD memo: a flat table over (model pair, data pair) when it is small
  // enough (kFlatTdLimit entries), else a hash map of the entries visited.
  static constexpr std::size_t kFlatTdLimit = std::size_t(1) << 20;
  std::vector<double> td_val_;
  std::vector<std::uint32_t> td_choice_;
  std::unordered_map<std::uint64_t, std::pair<double, std::uint32_t>> td_;
  std::size_t td_filled_ = 0;
  bool td_flat_ = false;
  std::size_t tdIndex(int a, int c, int b, int d) const {
    return (static_cast<std::size_t>(a) * static_cast<std::size_t>(m_.n) + static_cast<std::size_t>(c)) *
               static_cast<std::size_t>(d_.n) * static_cast<std::size_t>(d_.n) +
           static_cast<std::size_t>(b) * static_cast<std::size_t>(d_.n) + static_cast<std::size_t>(d);
  }
};

/** \brief |x - y| with |inf - inf| = 0. */
inline double weightDifference(double x, double y) {
  const bool xi = x == std::numeric_limits<double>::infinity();
  const bool yi = y == std::numeric_limits<double>::infinity();
  if (xi && yi) return 0.0;
  if (xi || yi) return std::numeric_limits<double>::infinity();
  return x > y ? x - y : y - x;
}

}  // namespace topopose::matching
