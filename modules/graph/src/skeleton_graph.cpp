#include "topopose/graph/skeleton_graph.h"

#include "topopose/common/components.h"

#include "topopose/common/distance_transform.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace topopose::graph {

namespace {

const std::array<Eigen::Vector3i, 26>& offsets26() {
  static const std::array<Eigen::Vector3i, 26> offsets = [] {
    std::array<Eigen::Vector3i, 26> o;
    int n = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx || dy || dz) o[static_cast<std::size_t>(n++)] = Eigen::Vector3i(dx, dy, dz);
    return o;
  }();
  return offsets;
}

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Step {
  Eigen::Vector3i offset;
  Eigen::Vector3i half;  // the voxel half way (the offset itself for a unit step)
  double length;
};

const std::vector<Step>& geodesicSteps() {
  static const std::vector<Step> steps = [] {
    std::vector<Step> v;
    for (int z = -2; z <= 2; ++z)
      for (int y = -2; y <= 2; ++y)
        for (int x = -2; x <= 2; ++x) {
          const Eigen::Vector3i o(x, y, z);
          if (std::gcd(std::gcd(std::abs(x), std::abs(y)), std::abs(z)) != 1) continue;
          const bool unit = o.cwiseAbs().maxCoeff() == 1;
          // Half way, rounded towards the start: (2,1,0) passes through (1,0,0).
          const Eigen::Vector3i half = unit ? o : Eigen::Vector3i(x / 2, y / 2, z / 2);
          v.push_back({o, half, o.cast<double>().norm()});
        }
    return v;
  }();
  return steps;
}

// Where a cycle is cut in its thin stretch: by the taper rule (the header), or
// at the stretch's end towards the arc's first vertex, its thinnest voxel, or
// its end towards the arc's second vertex (buildTreeAlternatives).
constexpr int kCutDefault = 0, kCutNearA = 1, kCutThinnest = 2, kCutNearB = 3;

double stepLength(const VoxelGrid& g, std::size_t i, std::size_t j) {
  return (g.coords(i) - g.coords(j)).cast<double>().norm();
}

double polylineLength(const VoxelGrid& g, const std::vector<std::size_t>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += stepLength(g, path[i - 1], path[i]);
  return len;
}

bool adjacent26(const VoxelGrid& g, std::size_t i, std::size_t j) {
  const Eigen::Vector3i d = (g.coords(i) - g.coords(j)).cwiseAbs();
  return i != j && d.maxCoeff() <= 1;
}

// True for a path with inner voxels made of at most 3 distinct voxels that
// are all mutually 26-adjacent (a 2x2x2 block: contractible).
bool isTriangle(const VoxelGrid& g, const std::vector<std::size_t>& path) {
  if (path.size() < 3) return false;
  std::vector<std::size_t> distinct(path);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() > 3) return false;
  for (std::size_t i = 0; i < distinct.size(); ++i)
    for (std::size_t j = i + 1; j < distinct.size(); ++j)
      if (!adjacent26(g, distinct[i], distinct[j])) return false;
  return true;
}

struct Node {
  std::vector<std::size_t> voxels;  // skeleton grid indices
  VertexKind kind = VertexKind::Ending;
  bool anchor = false;
  bool cut = false;  // an ending made by cutting a cycle
  bool alive = true;
};

// A face of the hull's box that an anchor lies on: where a limb leaves the
// volume (hull lattice coordinates).
struct CutFace {
  int axis;
  int at;
};

struct Arc {
  int a = 0;
  int b = 0;
  std::vector<std::size_t> path;  // from a voxel of node a to a voxel of node b
  bool alive = true;
};

// The working graph: nodes, arcs (a multigraph: loops and parallel arcs
// are how cycles show) and, per node, its incident alive arcs.
class Builder {
 public:
  // variants: per cut (in cut order), where in its thin stretch (kCut*);
  // missing entries: the default rule.
  // hull_dt2: the squared distance transform of options.hull (same index),
  // and faces: the faces of its box that anchors lie on, both computed once
  // by the caller for all the variants of a skeleton.
  Builder(const VoxelGrid& skeleton, const TreeOptions& options,
          const std::vector<std::uint32_t>& hull_dt2, const std::vector<CutFace>& faces,
          std::vector<int> variants = {})
      : skel_(skeleton), opt_(options), faces_(faces), hull_dt2_(hull_dt2),
        variants_(std::move(variants)) {}

  // The tree; `with_bumps` (when given) gets the same tree before the
  // bumps are pruned; `without_stubs` (when given) the tree also without
  // its stubby ends, which the returned tree then keeps.
  SkeletonTree run(SkeletonTree* with_bumps = nullptr, SkeletonTree* without_stubs = nullptr);

 private:
  void selectComponent();
  void makeNodes();
  void makeArcs();
  void walkRun(int n, std::size_t v, std::size_t u);
  void makeClosedCurves();
  void breakCycles();
  // The phases of breakCycles: the arcs to cut, the halves a cut leaves.
  struct Half {
    int arc;       ///< the half's arc
    int root;      ///< the node it keeps of the cut arc
    int end_node;  ///< its new cut ending
  };
  std::vector<int> arcsClosingCycles() const;
  void cutArc(int e, std::vector<Half>& halves);
  void pruneCutStumps(const std::vector<Half>& halves);
  std::size_t thinnestCut(const std::vector<std::size_t>& path, int variant) const;
  void mergeDegreeTwo();
  void splitLoops();
  // Which rules a pass of pruneBumps applies.
  struct PruneRules {
    bool bumps;  // bump_factor
    bool stubs;  // end_slenderness
    bool forks;  // face_fork_voxels
  };
  void pruneBumps(PruneRules rules);
  // The bump rule applies: a hull, a factor, and a tree (no cycle kept).
  bool bumpsMayGo() const {
    return hull_ && (opt_.bump_factor > 0.0 || opt_.end_slenderness > 0.0 || !faces_.empty()) &&
           !tree_.has_cycle;
  }
  // Whether a voxel is within face_fork_voxels of a face in faces_.
  bool nearCutFace(std::size_t skel_index) const;
  // How far a free end branch is below the rules (< 1: it goes; the least goes first).
  double bumpRatio(const Node& end, const Node& root, const Arc& arc, PruneRules rules) const;
  SkeletonTree output() const;
  void setRadii(const std::vector<std::size_t>& path, TreeEdge& e) const;
  void computeTips();
  // The phases of computeTips: the free endings with their runs, the hull
  // region each owns, the tip of one.
  struct EndInfo {
    int node;
    std::size_t root;                 // hull voxel of the branch point k voxels back
    Eigen::Vector3d back;             // that point, or the far vertex (hull lattice coordinates)
    std::vector<std::size_t> region;  // hull voxels owned by this end
  };
  std::vector<EndInfo> freeEnds(std::unordered_map<std::size_t, int>& skel_owner) const;
  void growRegions(std::vector<EndInfo>& ends,
                   const std::unordered_map<std::size_t, int>& skel_owner) const;
  void placeTip(const EndInfo& end);
  std::optional<std::size_t> hullIndexOf(std::size_t skel_index) const;
  // Distances through the region (same order as region; infinite where unreached).
  std::vector<double> geodesic(const std::vector<std::size_t>& region, std::size_t root) const;
  std::optional<Eigen::Vector3d> capTip(const Eigen::Vector3d& from,
                                        const std::vector<std::size_t>& cap) const;

  int addNode(Node node) {
    nodes_.push_back(std::move(node));
    inc_.emplace_back();
    const int id = static_cast<int>(nodes_.size()) - 1;
    for (std::size_t v : nodes_.back().voxels) node_of_[v] = id;
    return id;
  }
  int addArc(int a, int b, std::vector<std::size_t> path) {
    arcs_.push_back(Arc{a, b, std::move(path), true});
    const int id = static_cast<int>(arcs_.size()) - 1;
    inc_[static_cast<std::size_t>(a)].push_back(id);
    inc_[static_cast<std::size_t>(b)].push_back(id);  // a loop appears twice
    return id;
  }
  void killArc(int e) {
    Arc& arc = arcs_[static_cast<std::size_t>(e)];
    if (!arc.alive) return;
    arc.alive = false;
    for (int n : {arc.a, arc.b}) {
      auto& l = inc_[static_cast<std::size_t>(n)];
      auto it = std::find(l.begin(), l.end(), e);
      if (it != l.end()) l.erase(it);
    }
  }
  int aliveNodes() const {
    return static_cast<int>(
        std::count_if(nodes_.begin(), nodes_.end(), [](const Node& n) { return n.alive; }));
  }
  int aliveArcs() const {
    return static_cast<int>(
        std::count_if(arcs_.begin(), arcs_.end(), [](const Arc& a) { return a.alive; }));
  }
  // Squared distance to the background at a skeleton voxel (0 off the hull).
  double dt2(std::size_t skel_index) const {
    const Eigen::Vector3i h = skel_.coords(skel_index) + offset_;
    if (!hull_->contains(h)) return 0.0;
    return static_cast<double>(hull_dt2_[hull_->index(h)]);
  }
  // The path of arc e oriented to start at node n.
  std::vector<std::size_t> pathFrom(int e, int n) const {
    const Arc& arc = arcs_[static_cast<std::size_t>(e)];
    std::vector<std::size_t> p = arc.path;
    if (arc.a != n) std::reverse(p.begin(), p.end());
    return p;
  }
  Eigen::Vector3d nodePosition(const Node& n) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t v : n.voxels) sum += skel_.toWorld(v);
    return sum / static_cast<double>(n.voxels.size());
  }

  const VoxelGrid& skel_;
  const TreeOptions& opt_;
  const VoxelGrid* hull_ = nullptr;
  const std::vector<CutFace>& faces_;
  Eigen::Vector3i offset_ = Eigen::Vector3i::Zero();
  const std::vector<std::uint32_t>& hull_dt2_;

  std::vector<VoxelKind> kinds_;
  std::vector<std::size_t> comp_;     // voxels of the kept component, increasing index
  std::vector<std::uint8_t> in_comp_;
  std::vector<std::uint8_t> is_anchor_;
  std::vector<int> node_of_;
  std::vector<std::uint8_t> run_seen_;
  std::vector<Node> nodes_;
  std::vector<Arc> arcs_;
  std::vector<std::vector<int>> inc_;
  SkeletonTree tree_;
  std::vector<std::optional<Eigen::Vector3d>> tips_;
  std::vector<bool> capped_;  // per node: a cut end whose tip was kept within reach
  std::vector<int> variants_;
};

void Builder::selectComponent() {
  std::vector<int> labels;
  std::vector<std::size_t> sizes;
  label26(skel_, labels, sizes);
  const int best = largestLabel(sizes);
  comp_.clear();
  in_comp_.assign(skel_.size(), 0);
  if (best == 0) return;
  comp_.reserve(sizes[static_cast<std::size_t>(best)]);
  for (std::size_t i = 0; i < skel_.size(); ++i)
    if (labels[i] == best) {
      comp_.push_back(i);
      in_comp_[i] = 1;
    }
}

void Builder::makeNodes() {
  node_of_.assign(skel_.size(), -1);
  for (std::size_t v : comp_) {
    if (node_of_[v] >= 0) continue;
    const VoxelKind k = kinds_[v];
    Node node;
    if (k == VoxelKind::Intersection) {
      // The 26-connected cluster of intersection points around v.
      node.kind = VertexKind::Junction;
      std::vector<std::size_t> stack{v};
      node_of_[v] = -2;
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        node.voxels.push_back(c);
        const Eigen::Vector3i p = skel_.coords(c);
        for (const auto& o : offsets26()) {
          const Eigen::Vector3i q = p + o;
          if (!skel_.contains(q)) continue;
          const std::size_t qi = skel_.index(q);
          if (in_comp_[qi] && kinds_[qi] == VoxelKind::Intersection && node_of_[qi] == -1) {
            node_of_[qi] = -2;
            stack.push_back(qi);
          }
        }
      }
      std::sort(node.voxels.begin(), node.voxels.end());
    } else if (k == VoxelKind::Ending) {
      node.kind = VertexKind::Ending;
      node.voxels = {v};
    } else if (k == VoxelKind::Isolated) {
      node.kind = VertexKind::Isolated;
      node.voxels = {v};
    } else if (k == VoxelKind::Linking && is_anchor_[v]) {
      node.kind = VertexKind::Linking;
      node.voxels = {v};
    } else {
      continue;
    }
    for (std::size_t x : node.voxels) node.anchor = node.anchor || is_anchor_[x];
    addNode(std::move(node));
  }
}

void Builder::walkRun(int n, std::size_t v, std::size_t u) {
  std::vector<std::size_t> path{v, u};
  run_seen_[u] = 1;
  std::size_t prev = v, cur = u;
  for (;;) {
    // cur is a linking voxel: exactly two neighbours, one of them prev.
    std::size_t next = cur;
    const Eigen::Vector3i p = skel_.coords(cur);
    for (const auto& o : offsets26()) {
      const Eigen::Vector3i q = p + o;
      if (!skel_.contains(q)) continue;
      const std::size_t qi = skel_.index(q);
      if (in_comp_[qi] && qi != prev) {
        next = qi;
        break;
      }
    }
    if (next == cur) return;  // cannot happen on a linking voxel
    path.push_back(next);
    if (node_of_[next] >= 0) {
      // A run whose voxels (at most three) are all mutually adjacent closes a
      // triangle: no tunnel, no edge (the vertices touch directly, or it is
      // the same vertex).
      if (isTriangle(skel_, path)) return;
      addArc(n, node_of_[next], std::move(path));
      return;
    }
    if (run_seen_[next]) return;  // cannot happen: runs start and end at vertices
    run_seen_[next] = 1;
    prev = cur;
    cur = next;
  }
}

void Builder::makeArcs() {
  run_seen_.assign(skel_.size(), 0);
  std::set<std::pair<int, int>> direct;
  const int count = static_cast<int>(nodes_.size());
  for (int n = 0; n < count; ++n) {
    const std::vector<std::size_t> voxels = nodes_[static_cast<std::size_t>(n)].voxels;
    for (std::size_t v : voxels) {
      const Eigen::Vector3i p = skel_.coords(v);
      for (const auto& o : offsets26()) {
        const Eigen::Vector3i q = p + o;
        if (!skel_.contains(q)) continue;
        const std::size_t u = skel_.index(q);
        if (!in_comp_[u]) continue;
        const int m = node_of_[u];
        if (m == n) continue;
        if (m >= 0) {
          if (n < m && direct.insert({n, m}).second) addArc(n, m, {v, u});
        } else if (!run_seen_[u]) {
          walkRun(n, v, u);
        }
      }
    }
  }
}

void Builder::makeClosedCurves() {
  for (std::size_t s : comp_) {
    if (node_of_[s] >= 0 || run_seen_[s]) continue;
    // A closed curve of linking voxels without any vertex: one Linking vertex.
    Node node;
    node.kind = VertexKind::Linking;
    node.voxels = {s};
    const int id = addNode(std::move(node));
    std::size_t first = s;
    const Eigen::Vector3i p = skel_.coords(s);
    for (const auto& o : offsets26()) {
      const Eigen::Vector3i q = p + o;
      if (skel_.contains(q) && in_comp_[skel_.index(q)]) {
        first = skel_.index(q);
        break;
      }
    }
    if (first == s) continue;
    const std::size_t arcs_before = arcs_.size();
    walkRun(id, s, first);
    if (arcs_.size() == arcs_before) {
      // Three mutually adjacent voxels: contractible, one voxel stands for it.
      nodes_[static_cast<std::size_t>(id)].kind = VertexKind::Isolated;
      for (std::size_t v : comp_) run_seen_[v] = 1;
    }
  }
}

std::size_t Builder::thinnestCut(const std::vector<std::size_t>& p, int variant) const {
  const std::size_t last = p.size() - 1;
  std::vector<double> r(p.size(), 0.0);
  for (std::size_t i = 1; i < last; ++i) r[i] = std::sqrt(dt2(p[i]));
  // The thinnest inner voxel, nearest the middle on ties.
  std::size_t m = p.size() / 2;
  double best = kInfinity, best_off = kInfinity;
  const double mid = 0.5 * static_cast<double>(last);
  for (std::size_t i = 1; i < last; ++i) {
    const double off = std::abs(static_cast<double>(i) - mid);
    if (r[i] < best || (r[i] == best && off < best_off)) {
      best = r[i];
      best_off = off;
      m = i;
    }
  }
  // The thin stretch around it (within one voxel of the thinnest), and the
  // mean thickness of its two sides: limbs taper towards their free end, so
  // the thinner side leads to where the limb rests on the body; cut there,
  // at the last thin voxel before the body.
  const double tau = best + 1.0;
  std::size_t ia = m, ib = m;
  while (ia > 1 && r[ia - 1] <= tau) --ia;
  while (ib + 1 < last && r[ib + 1] <= tau) ++ib;
  double sa = 0.0, sb = 0.0;
  for (std::size_t i = ia; i <= m; ++i) sa += r[i];
  for (std::size_t i = m; i <= ib; ++i) sb += r[i];
  if (variant == kCutNearA) return ia;
  if (variant == kCutThinnest) return m;
  if (variant == kCutNearB) return ib;
  const double mean_a = sa / static_cast<double>(m - ia + 1);
  const double mean_b = sb / static_cast<double>(ib - m + 1);
  if (mean_b + opt_.taper_margin < mean_a) return ib;
  if (mean_a + opt_.taper_margin < mean_b) return ia;
  return m;
}

void Builder::breakCycles() {
  const int rank = aliveArcs() - aliveNodes() + 1;
  if (rank <= 0) return;
  if (opt_.on_cycle == CyclePolicy::Abort) {
    tree_.has_cycle = true;
    return;
  }
  std::vector<Half> halves;
  for (int e : arcsClosingCycles()) cutArc(e, halves);
  if (hull_ && opt_.prune_cut_stumps) pruneCutStumps(halves);
}

// The arcs left out of a maximum spanning tree of the arcs, in index order.
std::vector<int> Builder::arcsClosingCycles() const {
  // Keys: the thickness of an arc (smallest distance to the background of its
  // inner voxels), or minus its length without a hull.
  const std::size_t narcs = arcs_.size();
  std::vector<double> key(narcs, 0.0);
  for (std::size_t e = 0; e < narcs; ++e) {
    const Arc& arc = arcs_[e];
    if (!arc.alive) continue;
    if (hull_) {
      double k = kInfinity;
      for (std::size_t i = 1; i + 1 < arc.path.size(); ++i) k = std::min(k, dt2(arc.path[i]));
      if (arc.path.size() <= 2) k = std::min(dt2(arc.path.front()), dt2(arc.path.back()));
      key[e] = k;
    } else {
      key[e] = -polylineLength(skel_, arc.path);
    }
  }
  std::vector<int> order;
  for (std::size_t e = 0; e < narcs; ++e)
    if (arcs_[e].alive) order.push_back(static_cast<int>(e));
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return key[static_cast<std::size_t>(x)] > key[static_cast<std::size_t>(y)];
  });
  // Maximum spanning tree (Kruskal): an arc left out is the thinnest arc of
  // the cycle it closes with the tree.
  std::vector<int> parent(nodes_.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  std::vector<int> cuts;
  for (int e : order) {
    const int ra = find(arcs_[static_cast<std::size_t>(e)].a);
    const int rb = find(arcs_[static_cast<std::size_t>(e)].b);
    if (ra == rb) {
      cuts.push_back(e);
    } else {
      parent[static_cast<std::size_t>(ra)] = rb;
    }
  }
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

// Cuts arc `e` at its thinnest voxel into two halves ending in cut endings
// (none on a side of fewer than two voxels), and counts the cycle broken.
void Builder::cutArc(int e, std::vector<Half>& halves) {
  const Arc arc = arcs_[static_cast<std::size_t>(e)];  // copy: arcs_ grows below
  killArc(e);
  ++tree_.cycles_broken;
  const std::vector<std::size_t>& p = arc.path;
  const std::size_t last = p.size() - 1;
  if (p.size() <= 2) {
    tree_.cycle_cuts.push_back(0.5 * (skel_.toWorld(p.front()) + skel_.toWorld(p.back())));
    return;
  }
  const std::size_t k = static_cast<std::size_t>(tree_.cycles_broken - 1);
  const std::size_t m = hull_ ? thinnestCut(p, k < variants_.size() ? variants_[k] : kCutDefault)
                              : p.size() / 2;
  tree_.cycle_cuts.push_back(skel_.toWorld(p[m]));
  if (m >= 2) {
    Node end;
    end.kind = VertexKind::Ending;
    end.cut = true;
    end.voxels = {p[m - 1]};
    const int id = addNode(std::move(end));
    const int h = addArc(arc.a, id, std::vector<std::size_t>(p.begin(), p.begin() + static_cast<long>(m)));
    halves.push_back({h, arc.a, id});
  }
  if (m + 2 <= last) {
    Node end;
    end.kind = VertexKind::Ending;
    end.cut = true;
    end.voxels = {p[m + 1]};
    const int id = addNode(std::move(end));
    std::vector<std::size_t> q(p.begin() + static_cast<long>(m) + 1, p.end());
    std::reverse(q.begin(), q.end());
    const int h = addArc(arc.b, id, std::move(q));
    halves.push_back({h, arc.b, id});
  }
}

// A half shorter than the radius of the junction it hangs from (times
// stump_factor) is a stump of the cut, not a limb: removed.
void Builder::pruneCutStumps(const std::vector<Half>& halves) {
  for (const Half& h : halves) {
    const Node& root = nodes_[static_cast<std::size_t>(h.root)];
    if (root.kind != VertexKind::Junction || root.anchor) continue;
    double r2 = 0.0;
    for (std::size_t v : root.voxels) r2 = std::max(r2, dt2(v));
    const double len = polylineLength(skel_, arcs_[static_cast<std::size_t>(h.arc)].path);
    if (len <= opt_.stump_factor * std::sqrt(r2) + 1.0) {
      killArc(h.arc);
      nodes_[static_cast<std::size_t>(h.end_node)].alive = false;
    }
  }
}

// A loop edge (a cycle through one vertex, left by CyclePolicy::Abort) is
// split at its middle voxel by a Linking vertex: trees never carry loops, and
// readers refuse an edge from a vertex to itself.
void Builder::splitLoops() {
  const std::size_t count = arcs_.size();
  for (std::size_t e = 0; e < count; ++e) {
    if (!arcs_[e].alive || arcs_[e].a != arcs_[e].b) continue;
    const Arc arc = arcs_[e];
    if (arc.path.size() < 3) continue;
    killArc(static_cast<int>(e));
    const std::size_t m = arc.path.size() / 2;
    Node mid;
    mid.kind = VertexKind::Linking;
    mid.voxels = {arc.path[m]};
    const int id = addNode(std::move(mid));
    addArc(arc.a, id, std::vector<std::size_t>(arc.path.begin(), arc.path.begin() + static_cast<long>(m) + 1));
    addArc(id, arc.b, std::vector<std::size_t>(arc.path.begin() + static_cast<long>(m), arc.path.end()));
  }
}

// Bumps (the rule is in the header): one branch at a time, the smallest
// against its junction first, since removing a branch may merge its
// junction away and change what its neighbours leave.
double Builder::bumpRatio(const Node& end, const Node& root, const Arc& arc,
                          PruneRules rules) const {
  if (rules.forks && nearCutFace(end.voxels.front())) return 0.0;
  double ratio = std::numeric_limits<double>::infinity();
  const double length = polylineLength(skel_, arc.path);
  if (rules.bumps && opt_.bump_factor > 0.0) {
    double r2 = 0.0;
    for (std::size_t v : root.voxels) r2 = std::max(r2, dt2(v));
    if (r2 > 0.0)
      ratio = (length + std::sqrt(dt2(end.voxels.front()))) / (opt_.bump_factor * std::sqrt(r2));
  }
  if (rules.stubs && opt_.end_slenderness > 0.0) {
    // The mean radius along the branch, its two end voxels left out when
    // there is more (the junction's voxel reads the body's radius).
    const std::size_t first = arc.path.size() > 2 ? 1 : 0;
    const std::size_t last = arc.path.size() > 2 ? arc.path.size() - 1 : arc.path.size();
    double sum = 0.0;
    for (std::size_t i = first; i < last; ++i) sum += std::sqrt(dt2(arc.path[i]));
    const double radius = last > first ? sum / static_cast<double>(last - first) : 0.0;
    if (radius > 0.0) ratio = std::min(ratio, length / (opt_.end_slenderness * radius));
  }
  return ratio;
}

// A limb that leaves the volume ends in a flat face on the hull's box, and
// thinning may leave spurs from the anchor's junction towards its rim.
bool Builder::nearCutFace(std::size_t skel_index) const {
  const Eigen::Vector3i h = skel_.coords(skel_index) + offset_;
  return std::any_of(faces_.begin(), faces_.end(), [&](const CutFace& f) {
    return std::abs(h[f.axis] - f.at) <= opt_.face_fork_voxels;
  });
}

void Builder::pruneBumps(PruneRules rules) {
  if (!bumpsMayGo()) return;
  for (;;) {
    int best_arc = -1, best_end = -1;
    double best_ratio = 1.0;
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const Node& end = nodes_[n];
      if (!end.alive || end.kind != VertexKind::Ending || end.anchor || end.cut) continue;
      if (inc_[n].size() != 1) continue;
      const int e = inc_[n].front();
      const Arc& arc = arcs_[static_cast<std::size_t>(e)];
      const std::size_t root_id = static_cast<std::size_t>(arc.a == static_cast<int>(n) ? arc.b : arc.a);
      const Node& root = nodes_[root_id];
      if (root.kind != VertexKind::Junction || root.anchor || inc_[root_id].size() < 3) continue;
      const double ratio = bumpRatio(end, root, arc, rules);
      if (ratio < best_ratio) best_ratio = ratio, best_arc = e, best_end = static_cast<int>(n);
    }
    if (best_arc < 0) return;
    killArc(best_arc);
    nodes_[static_cast<std::size_t>(best_end)].alive = false;
    ++tree_.bumps_pruned;
    mergeDegreeTwo();
  }
}

void Builder::mergeDegreeTwo() {
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      Node& node = nodes_[n];
      if (!node.alive || node.anchor) continue;
      const auto& l = inc_[n];
      if (node.kind == VertexKind::Junction && l.size() == 1 && !tree_.has_cycle) {
        node.kind = VertexKind::Ending;  // a junction whose other branches were stumps
        continue;
      }
      if (l.size() != 2 || l[0] == l[1]) continue;
      if (node.kind != VertexKind::Junction && node.kind != VertexKind::Linking) continue;
      const int e1 = l[0], e2 = l[1];
      const int self = static_cast<int>(n);
      const Arc& a1 = arcs_[static_cast<std::size_t>(e1)];
      const Arc& a2 = arcs_[static_cast<std::size_t>(e2)];
      const int x = a1.a == self ? a1.b : a1.a;
      const int y = a2.a == self ? a2.b : a2.a;
      std::vector<std::size_t> p1 = pathFrom(e1, self);
      std::reverse(p1.begin(), p1.end());  // now x ... n
      const std::vector<std::size_t> p2 = pathFrom(e2, self);  // n ... y
      std::vector<std::size_t> path = p1;
      path.insert(path.end(), p2.begin() + (p1.back() == p2.front() ? 1 : 0), p2.end());
      killArc(e1);
      killArc(e2);
      node.alive = false;
      addArc(x, y, std::move(path));
      changed = true;
    }
  }
}

// How far beyond a cut end (in radii: its distance to the background) its tip may be.
constexpr double kCutTipRadii = 2.0;

// Limb tips (the rules: docs/ALGORITHMS.md section 3, "The rules of the
// tree"): per free ending, its region of the hull, the geodesic distances
// through it from the branch point k voxels back, and the apex of the
// limb's cap seen from the limb's cross-section a few geodesic voxels
// before its farthest voxel.
void Builder::computeTips() {
  tips_.assign(nodes_.size(), std::nullopt);
  capped_.assign(nodes_.size(), false);
  if (!hull_) return;
  std::unordered_map<std::size_t, int> skel_owner;
  std::vector<EndInfo> ends = freeEnds(skel_owner);
  if (ends.empty()) return;
  growRegions(ends, skel_owner);
  for (const EndInfo& end : ends) placeTip(end);
}

// The hull voxel under a skeleton voxel, if the hull has one there.
std::optional<std::size_t> Builder::hullIndexOf(std::size_t skel_index) const {
  const Eigen::Vector3i h = skel_.coords(skel_index) + offset_;
  if (!hull_->contains(h) || !hull_->at(h)) return std::nullopt;
  return hull_->index(h);
}

// Every free ending (not an anchor, one arc) with a hull voxel under its
// run; `skel_owner` gets, for the voxels of each run, the ending's index.
std::vector<Builder::EndInfo> Builder::freeEnds(
    std::unordered_map<std::size_t, int>& skel_owner) const {
  std::vector<EndInfo> ends;
  // Owners: the last voxels of each free ending's branch; every other
  // skeleton voxel is a source too, owned by nobody (-1).
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    if (!node.alive || node.kind != VertexKind::Ending || node.anchor) continue;
    const auto& l = inc_[n];
    if (l.size() != 1) continue;
    const std::vector<std::size_t> p = pathFrom(l[0], static_cast<int>(n));
    const double r = std::sqrt(dt2(p.front()));
    const std::size_t k = static_cast<std::size_t>(
        std::max<double>(opt_.tip_direction_voxels, std::ceil(r)));
    EndInfo info;
    info.node = static_cast<int>(n);
    if (p.size() - 1 > k) {
      info.back = skel_.coords(p[k]).cast<double>();
    } else {
      const Arc& arc = arcs_[static_cast<std::size_t>(l[0])];
      const Node& far = nodes_[static_cast<std::size_t>(arc.a == static_cast<int>(n) ? arc.b : arc.a)];
      info.back = (nodePosition(far) - skel_.origin()) / skel_.voxelSize();
    }
    info.back += offset_.cast<double>();
    // The end voxel and the run up to k voxels back (not the far vertex).
    std::optional<std::size_t> root;
    for (std::size_t i = 0; i < p.size() && i <= k; ++i)
      if (i == 0 || node_of_[p[i]] < 0) {
        skel_owner[p[i]] = static_cast<int>(ends.size());
        if (const auto h = hullIndexOf(p[i])) root = *h;
      }
    if (!root) continue;  // a skeleton off its hull: no tip
    info.root = *root;
    ends.push_back(std::move(info));
  }
  return ends;
}

// Each end's region: the hull voxels nearer (breadth-first) to its run than
// to any other skeleton voxel.
void Builder::growRegions(std::vector<EndInfo>& ends,
                          const std::unordered_map<std::size_t, int>& skel_owner) const {
  // Breadth-first through the hull from every skeleton voxel at once, in
  // index order within a layer, so that the result is deterministic.
  // (buildTree works on the box of the hull: an array per hull voxel is cheap.)
  std::vector<int> owner(hull_->size(), -2);  // end; -1 nobody's; -2 unreached
  std::vector<std::size_t> frontier, next;
  for (std::size_t v : comp_) {
    const auto h = hullIndexOf(v);
    if (!h || owner[*h] != -2) continue;
    const auto it = skel_owner.find(v);
    owner[*h] = it == skel_owner.end() ? -1 : it->second;
    frontier.push_back(*h);
  }
  while (!frontier.empty()) {
    next.clear();
    for (std::size_t c : frontier) {
      const int who = owner[c];
      if (who >= 0) ends[static_cast<std::size_t>(who)].region.push_back(c);
      const Eigen::Vector3i p = hull_->coords(c);
      for (const auto& o : offsets26()) {
        const Eigen::Vector3i q = p + o;
        if (!hull_->contains(q)) continue;
        const std::size_t qi = hull_->index(q);
        if (!(*hull_)[qi] || owner[qi] != -2) continue;
        owner[qi] = who;
        next.push_back(qi);
      }
    }
    frontier.swap(next);
  }
}

// The tip of one end: the apex of its cap (a cut end's kept near it).
void Builder::placeTip(const EndInfo& end) {
  // The cross-section `tip_direction_voxels` geodesic voxels before the
  // farthest voxel, and the region's voxels within `tip_band_geodesic` of
  // that farthest distance (the cap).
  const std::vector<double> geo = geodesic(end.region, end.root);
  double gmax = 0.0;
  for (double d : geo)
    if (std::isfinite(d)) gmax = std::max(gmax, d);
  const double cut = gmax - opt_.tip_direction_voxels;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int n = 0;
  std::vector<std::size_t> cap;
  for (std::size_t k = 0; k < end.region.size(); ++k) {  // region order: deterministic sums
    if (!std::isfinite(geo[k])) continue;
    if (geo[k] >= gmax - opt_.tip_band_geodesic) cap.push_back(end.region[k]);
    if (std::abs(geo[k] - cut) <= 0.5) {
      centre += hull_->coords(end.region[k]).cast<double>();
      ++n;
    }
  }
  std::optional<Eigen::Vector3d> tip;
  if (cut > 0.0 && n > 0) tip = capTip(centre / n, cap);
  // A limb end too short for a cross-section: seen from the branch point.
  if (!tip) tip = capTip(end.back, end.region);
  if (!tip) return;
  Eigen::Vector3d world = hull_->origin() + hull_->voxelSize() * *tip;
  const Node& node = nodes_[static_cast<std::size_t>(end.node)];
  const Eigen::Vector3d from = nodePosition(node);
  if (node.cut) {
    // A cut end is where a limb touched the body: the hull beyond it may
    // be the body, through which the cap is found far away. A free limb
    // end's tip is 1-2 of its radii beyond the skeleton's end (measured on
    // hands, feet and heads): a cut end's is kept within 2.
    const double reach = kCutTipRadii * skel_.voxelSize() * std::sqrt(dt2(node.voxels.front()));
    const double d = (world - from).norm();
    if (d > reach) {
      world = from + (world - from) * (reach / d);
      capped_[static_cast<std::size_t>(end.node)] = true;
    }
  }
  {
    // A limb ends at or beyond its skeleton's end. A tip that turns back
    // from the branch's direction (its last k voxels) by more than
    // tip_max_turn_degrees was found in hull beside the limb (an arm
    // hanging against the body, fused with it in a visual hull of few
    // views): the limb's end is its skeleton's end. After the cut end's
    // reach, so that a cut end whose hull goes on past it is still capped.
    const Eigen::Vector3d along = from - (hull_->origin() + hull_->voxelSize() * end.back);
    const Eigen::Vector3d beyond = world - from;
    const double turn_cos = std::cos(opt_.tip_max_turn_degrees * EIGEN_PI / 180.0);
    if (along.norm() > 0.0 && beyond.norm() > 0.0 &&
        along.dot(beyond) < turn_cos * along.norm() * beyond.norm())
      world = from;
  }
  tips_[static_cast<std::size_t>(end.node)] = world;
}

// Dijkstra through `region` (hull voxels) from `root`, in steps to the 98
// voxels of the 5x5x5 cube around a voxel that are not a multiple of a
// shorter step (a long step only where the voxel half way is hull): the
// distance of every voxel it reaches. 26 neighbours alone overestimate
// oblique distances by up to 8%, enough to shift the cap of a round limb
// end (a head) by a voxel; these steps by under 2%.
std::vector<double> Builder::geodesic(const std::vector<std::size_t>& region,
                                      std::size_t root) const {
  std::vector<double> dist(region.size(), kInfinity);
  // The region's box, with the position in `region` of each of its voxels.
  Eigen::Vector3i lo = hull_->dims(), hi = Eigen::Vector3i::Constant(-1);
  for (std::size_t i : region) {
    lo = lo.cwiseMin(hull_->coords(i));
    hi = hi.cwiseMax(hull_->coords(i));
  }
  if (region.empty()) return dist;
  const Eigen::Vector3i box = hi - lo + Eigen::Vector3i::Ones();
  auto local = [&](const Eigen::Vector3i& v) -> long {
    const Eigen::Vector3i q = v - lo;
    if (q.minCoeff() < 0 || (q - box).maxCoeff() >= 0) return -1;
    return q.x() + static_cast<long>(box.x()) * (q.y() + static_cast<long>(box.y()) * q.z());
  };
  std::vector<int> slot(static_cast<std::size_t>(box.prod()), -1);
  int start = -1;
  for (std::size_t k = 0; k < region.size(); ++k) {
    slot[static_cast<std::size_t>(local(hull_->coords(region[k])))] = static_cast<int>(k);
    if (region[k] == root) start = static_cast<int>(k);
  }
  if (start < 0) return dist;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[static_cast<std::size_t>(start)] = 0.0;
  queue.push({0.0, start});
  while (!queue.empty()) {
    const auto [d, k] = queue.top();
    queue.pop();
    if (d > dist[static_cast<std::size_t>(k)]) continue;
    const Eigen::Vector3i p = hull_->coords(region[static_cast<std::size_t>(k)]);
    for (const Step& st : geodesicSteps()) {
      const long q = local(p + st.offset);
      if (q < 0 || slot[static_cast<std::size_t>(q)] < 0) continue;
      if (st.offset != st.half) {  // a long step: through the hull only
        const Eigen::Vector3i h = p + st.half;
        if (!hull_->contains(h) || !hull_->at(h)) continue;
      }
      const std::size_t j = static_cast<std::size_t>(slot[static_cast<std::size_t>(q)]);
      const double nd = d + st.length;
      if (nd < dist[j]) {
        dist[j] = nd;
        queue.push({nd, static_cast<int>(j)});
      }
    }
  }
  return dist;
}

// The apex of `cap` seen from `from` (hull lattice coordinates): the mean
// direction u of the cap's voxels within `tip_band` of the farthest distance
// from `from` (a cap's apex region is symmetric about the limb's axis, one
// voxel alone is not), and on the ray along u, the cap's extent along u plus
// half a voxel (the surface lies between the last centre inside and the
// first outside).
std::optional<Eigen::Vector3d> Builder::capTip(const Eigen::Vector3d& from,
                                               const std::vector<std::size_t>& cap) const {
  double best = -1.0;
  for (std::size_t i : cap) best = std::max(best, (hull_->coords(i).cast<double>() - from).norm());
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();
  for (std::size_t i : cap) {
    const Eigen::Vector3d d = hull_->coords(i).cast<double>() - from;
    const double len = d.norm();
    if (len >= best - opt_.tip_band && len > 1e-9) dir += d / len;
  }
  if (best < 0.0 || dir.norm() < 1e-9) return std::nullopt;
  const Eigen::Vector3d u = dir.normalized();
  double extent = -kInfinity;
  for (std::size_t i : cap) extent = std::max(extent, (hull_->coords(i).cast<double>() - from).dot(u));
  return from + (extent + 0.5) * u;
}

// The hull radius along a run (the rule is in the header): the distance to
// the background at the run's voxels strictly between its two vertex voxels
// (both vertex voxels for a run without any), its mean, and the mean over
// the third of those voxels nearest each end (at least one).
void Builder::setRadii(const std::vector<std::size_t>& path, TreeEdge& e) const {
  const std::size_t first = path.size() > 2 ? 1 : 0;
  const std::size_t end = path.size() > 2 ? path.size() - 1 : path.size();
  const std::size_t n = end - first;
  if (n == 0) return;
  const std::size_t k = std::max<std::size_t>(1, n / 3);
  double sum = 0.0, sum_a = 0.0, sum_b = 0.0;
  for (std::size_t i = first; i < end; ++i) {
    const double r = std::sqrt(dt2(path[i]));
    sum += r;
    if (i - first < k) sum_a += r;
    if (end - i <= k) sum_b += r;
  }
  const double s = skel_.voxelSize();
  e.radius = s * sum / static_cast<double>(n);
  e.radius_a = s * sum_a / static_cast<double>(k);
  e.radius_b = s * sum_b / static_cast<double>(k);
}

SkeletonTree Builder::output() const {
  // tips_ has one entry per node (computeTips ran last).
  SkeletonTree out;
  out.cycles_broken = tree_.cycles_broken;
  out.cycle_cuts = tree_.cycle_cuts;
  out.bumps_pruned = tree_.bumps_pruned;
  out.has_cycle = tree_.has_cycle;
  std::vector<int> id(nodes_.size(), -1);
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    if (!node.alive) continue;
    TreeVertex v;
    v.id = static_cast<int>(out.vertices.size());
    id[n] = v.id;
    v.position = nodePosition(node);
    v.kind = node.kind;
    v.anchor = node.anchor;
    v.cut = node.cut && node.kind == VertexKind::Ending;
    v.tip_capped = v.cut && n < capped_.size() && capped_[n];
    if (node.kind == VertexKind::Ending && !node.anchor) {
      v.tip = tips_[n] ? tips_[n] : std::optional<Eigen::Vector3d>(skel_.toWorld(node.voxels.front()));
    }
    out.vertices.push_back(v);
  }
  for (const Arc& arc : arcs_) {
    if (!arc.alive) continue;
    const Node& a = nodes_[static_cast<std::size_t>(arc.a)];
    const Node& b = nodes_[static_cast<std::size_t>(arc.b)];
    TreeEdge e;
    e.a = id[static_cast<std::size_t>(arc.a)];
    e.b = id[static_cast<std::size_t>(arc.b)];
    const double ends = (a.kind == VertexKind::Ending ? 1.0 : 0.0) +
                        (b.kind == VertexKind::Ending ? 1.0 : 0.0);
    e.weight = skel_.voxelSize() * (polylineLength(skel_, arc.path) + ends);
    e.infinite = a.anchor || b.anchor;
    if (hull_) setRadii(arc.path, e);
    out.edges.push_back(e);
  }
  return out;
}

SkeletonTree Builder::run(SkeletonTree* with_bumps, SkeletonTree* without_stubs) {
  if (opt_.hull) {
    hull_ = opt_.hull;
    offset_ = latticeOffset(skel_, *hull_);
  }
  kinds_ = classifySkeleton(skel_);
  selectComponent();
  if (comp_.empty()) {
    if (with_bumps) *with_bumps = {};
    if (without_stubs) *without_stubs = {};
    return {};
  }
  is_anchor_.assign(skel_.size(), 0);
  for (const Eigen::Vector3i& a : opt_.anchors)
    if (skel_.contains(a) && in_comp_[skel_.index(a)]) is_anchor_[skel_.index(a)] = 1;
  makeNodes();
  makeArcs();
  makeClosedCurves();
  breakCycles();
  mergeDegreeTwo();
  splitLoops();
  // Tips first: a bump's part of the hull stays its own, whether or not
  // its branch is pruned, so both trees put every limb's tip in one place.
  computeTips();
  // Forks of a cut face go from every tree (they are no limb's stub).
  pruneBumps({false, false, true});
  const int forks = tree_.bumps_pruned;
  SkeletonTree before;
  if (with_bumps && bumpsMayGo()) before = output();
  // Stubby ends asked for apart go in a second pass, on the tree as returned.
  pruneBumps({true, !without_stubs, false});
  SkeletonTree out = output();
  if (with_bumps) *with_bumps = tree_.bumps_pruned > forks ? std::move(before) : out;
  if (without_stubs) {
    const int pruned = tree_.bumps_pruned;
    pruneBumps({false, true, false});
    *without_stubs = tree_.bumps_pruned > pruned ? output() : out;
  }
  return out;
}

}  // namespace

const char* toString(VoxelKind kind) {
  switch (kind) {
    case VoxelKind::Empty: return "empty";
    case VoxelKind::Isolated: return "isolated";
    case VoxelKind::Ending: return "ending";
    case VoxelKind::Linking: return "linking";
    case VoxelKind::Intersection: return "intersection";
  }
  return "empty";
}

int countNeighbours26(const VoxelGrid& grid, const Eigen::Vector3i& v) {
  int n = 0;
  for (const auto& o : offsets26()) {
    const Eigen::Vector3i q = v + o;
    if (grid.get(q.x(), q.y(), q.z())) ++n;
  }
  return n;
}

std::vector<VoxelKind> classifySkeleton(const VoxelGrid& skeleton) {
  std::vector<VoxelKind> kinds(skeleton.size(), VoxelKind::Empty);
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    if (!skeleton[i]) continue;
    const int n = countNeighbours26(skeleton, skeleton.coords(i));
    kinds[i] = n == 0   ? VoxelKind::Isolated
               : n == 1 ? VoxelKind::Ending
               : n == 2 ? VoxelKind::Linking
                        : VoxelKind::Intersection;
  }
  return kinds;
}

Eigen::Vector3i latticeOffset(const VoxelGrid& from, const VoxelGrid& to) {
  const double s = from.voxelSize();
  if (std::abs(s - to.voxelSize()) > 1e-6 * s) {
    std::ostringstream msg;
    msg << "the hull's voxel size " << to.voxelSize() << " differs from the skeleton's " << s;
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Vector3d q = (from.origin() - to.origin()) / s;
  Eigen::Vector3i o;
  for (int i = 0; i < 3; ++i) {
    o[i] = static_cast<int>(std::lround(q[i]));
    if (std::abs(q[i] - o[i]) > 0.02) {
      std::ostringstream msg;
      msg << "the hull (origin " << to.origin().transpose() << ") and the skeleton (origin "
          << from.origin().transpose() << ") are not on one lattice of voxel size " << s;
      throw std::invalid_argument(msg.str());
    }
  }
  return o;
}

std::vector<Eigen::Vector3i> anchorsOnHullBox(const VoxelGrid& skeleton, const VoxelGrid& hull) {
  const Eigen::Vector3i off = latticeOffset(skeleton, hull);
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (std::size_t i = 0; i < hull.size(); ++i) {
    if (!hull[i]) continue;
    const Eigen::Vector3i c = hull.coords(i);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  std::vector<Eigen::Vector3i> anchors;
  if (lo.x() > hi.x()) return anchors;
  const std::vector<VoxelKind> kinds = classifySkeleton(skeleton);
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    if (kinds[i] != VoxelKind::Ending) continue;
    const Eigen::Vector3i v = skeleton.coords(i);
    const Eigen::Vector3i h = v + off;
    bool anchor = false;
    for (int axis = 0; axis < 3 && !anchor; ++axis) {
      if (h[axis] != lo[axis] && h[axis] != hi[axis]) continue;
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      bool full = true;
      for (int a = -1; a <= 1 && full; ++a)
        for (int b = -1; b <= 1 && full; ++b) {
          Eigen::Vector3i q = h;
          q[u] += a;
          q[w] += b;
          full = hull.contains(q) && hull.at(q) != 0;
        }
      anchor = full;
    }
    if (anchor) anchors.push_back(v);
  }
  return anchors;
}

namespace {

// Everything happens in the box of the skeleton and the hull plus one empty
// layer (all world positions are kept): the builder's per-voxel arrays then
// cost what the body does, not what its acquisition grid does. The box, and
// the hull's distance transform, serve every way of cutting the cycles.
class CroppedInput {
 public:
  CroppedInput(const VoxelGrid& skeleton, const TreeOptions& options) : options_(options) {
    Eigen::Vector3i lo, hi;
    const Eigen::Vector3i offset =
        options.hull ? latticeOffset(skeleton, *options.hull) : Eigen::Vector3i::Zero();
    if (!skeleton.occupiedBounds(lo, hi)) return;
    Eigen::Vector3i hlo, hhi;
    const bool hull_box = options.hull && options.hull->occupiedBounds(hlo, hhi);
    if (hull_box) {
      lo = lo.cwiseMin(hlo - offset);
      hi = hi.cwiseMax(hhi - offset);
    }
    lo -= Eigen::Vector3i::Ones();
    hi += Eigen::Vector3i::Ones();
    skel_ = skeleton.cropped(lo, hi);
    if (options.hull) {
      hull_ = options.hull->cropped(lo + offset, hi + offset);
      options_.hull = &hull_;
      dt2_ = squaredDistanceToBackground(hull_);
    }
    for (Eigen::Vector3i& a : options_.anchors) a -= lo;
    // The faces of the hull's box that anchors lie on (the cropped skeleton
    // and hull share one lattice).
    if (hull_box && options.face_fork_voxels > 0)
      for (const Eigen::Vector3i& a : options_.anchors) {
        if (!skel_.contains(a) || !skel_.at(a)) continue;  // not a skeleton voxel: ignored
        for (int i = 0; i < 3; ++i) {
          if (a[i] <= hlo[i] - offset[i] - lo[i] + 1) faces_.push_back({i, hlo[i] - offset[i] - lo[i]});
          if (a[i] >= hhi[i] - offset[i] - lo[i] - 1) faces_.push_back({i, hhi[i] - offset[i] - lo[i]});
        }
      }
  }

  SkeletonTree build(const std::vector<int>& variants = {}, SkeletonTree* with_bumps = nullptr,
                     SkeletonTree* without_stubs = nullptr) const {
    if (skel_.size() == 0) {  // an empty skeleton
      if (with_bumps) *with_bumps = {};
      if (without_stubs) *without_stubs = {};
      return {};
    }
    Builder builder(skel_, options_, dt2_, faces_, variants);
    return builder.run(with_bumps, without_stubs);
  }

 private:
  TreeOptions options_;
  VoxelGrid skel_, hull_;
  std::vector<std::uint32_t> dt2_;
  std::vector<CutFace> faces_;
};

bool sameCuts(const SkeletonTree& a, const SkeletonTree& b) {
  if (a.cycle_cuts.size() != b.cycle_cuts.size()) return false;
  for (std::size_t i = 0; i < a.cycle_cuts.size(); ++i)
    if ((a.cycle_cuts[i] - b.cycle_cuts[i]).norm() > 1e-9) return false;
  return true;
}

}  // namespace

SkeletonTree buildTree(const VoxelGrid& skeleton, const TreeOptions& options) {
  return CroppedInput(skeleton, options).build();
}

std::vector<SkeletonTree> buildTreeAlternatives(const VoxelGrid& skeleton,
                                                const TreeOptions& options, int max_trees,
                                                std::vector<SkeletonTree>* with_bumps,
                                                std::vector<SkeletonTree>* without_stubs) {
  const CroppedInput input(skeleton, options);
  SkeletonTree twin, bare;
  SkeletonTree* twin_out = with_bumps ? &twin : nullptr;
  SkeletonTree* bare_out = without_stubs ? &bare : nullptr;
  if (with_bumps) with_bumps->clear();
  if (without_stubs) without_stubs->clear();
  std::vector<SkeletonTree> out{input.build({}, twin_out, bare_out)};
  if (with_bumps) with_bumps->push_back(std::move(twin));
  if (without_stubs) without_stubs->push_back(std::move(bare));
  const int cuts = out.front().cycles_broken;
  if (cuts == 0 || !options.hull || options.on_cycle == CyclePolicy::Abort) return out;
  // Every combination of the three places per cut, while they are few. A
  // skeleton with more cuts comes from a hull full of small tunnels, where
  // which of them to vary would be arbitrary: the default tree alone.
  long combos = 1;
  for (int i = 0; i < cuts && combos <= max_trees; ++i) combos *= 3;
  if (combos > max_trees) return out;
  std::vector<std::vector<int>> plans;
  for (long c = 0; c < combos; ++c) {
    std::vector<int> plan;
    for (long r = c, i = 0; i < cuts; ++i, r /= 3) plan.push_back(kCutNearA + static_cast<int>(r % 3));
    plans.push_back(std::move(plan));
  }
  for (const auto& plan : plans) {
    if (static_cast<int>(out.size()) >= max_trees) break;
    SkeletonTree t = input.build(plan, twin_out, bare_out);
    const bool seen = std::any_of(out.begin(), out.end(), [&](const SkeletonTree& u) { return sameCuts(u, t); });
    if (seen) continue;
    out.push_back(std::move(t));
    if (with_bumps) with_bumps->push_back(std::move(twin));
    if (without_stubs) without_stubs->push_back(std::move(bare));
  }
  return out;
}

}  // namespace topopose::graph
