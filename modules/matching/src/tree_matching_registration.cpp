#include "topopose/matching/tree_matching_registration.h"

#include "topopose/common/error.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace topopose::matching {

namespace {

// Alignments run for the orders the between rules keep, at most.
constexpr std::size_t kMaxOrderRuns = 24;

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

// Model paths: parent[c][x] = neighbour of x towards c.
std::vector<std::vector<int>> pathParents(const ModelTree& m) {
  const std::size_t n = m.parts.size();
  std::vector<std::vector<int>> adj(n);
  for (const ModelEdge& e : m.edges) {
    adj[static_cast<std::size_t>(e.a)].push_back(e.b);
    adj[static_cast<std::size_t>(e.b)].push_back(e.a);
  }
  std::vector<std::vector<int>> parent(n, std::vector<int>(n, -1));
  for (std::size_t c = 0; c < n; ++c) {
    std::vector<int> stack{static_cast<int>(c)};
    parent[c][c] = static_cast<int>(c);
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (int y : adj[static_cast<std::size_t>(x)])
        if (parent[c][static_cast<std::size_t>(y)] < 0) {
          parent[c][static_cast<std::size_t>(y)] = x;
          stack.push_back(y);
        }
    }
  }
  return parent;
}

// Edge lengths by (a, b) and (b, a); infinite edges are inf.
using EdgeLengths = std::map<std::pair<int, int>, double>;

EdgeLengths edgeLengths(const ModelTree& m) {
  EdgeLengths out;
  for (const ModelEdge& e : m.edges)
    out[{e.a, e.b}] = out[{e.b, e.a}] =
        e.infinite ? std::numeric_limits<double>::infinity() : e.length;
  return out;
}

EdgeLengths edgeLengths(const SkeletonTree& t) {
  EdgeLengths out;
  for (const TreeEdge& e : t.edges)
    out[{e.a, e.b}] = out[{e.b, e.a}] =
        e.infinite ? std::numeric_limits<double>::infinity() : e.weight;
  return out;
}

double pathLength(const EdgeLengths& len, const std::vector<int>& path) {
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) sum += len.at({path[k], path[k + 1]});
  return sum;
}

double finiteTotal(const ModelTree& m) {
  double sum = 0.0;
  for (const ModelEdge& e : m.edges)
    if (!e.infinite) sum += e.length;
  return sum;
}

double finiteTotal(const SkeletonTree& t) {
  double sum = 0.0;
  for (const TreeEdge& e : t.edges)
    if (!e.infinite) sum += e.weight;
  return sum;
}

// The displacement (world units) a coordinate constraint needs: its margin x
// the share of the model's length of the edge between its two parts x the
// data tree's length (none when the parts are not adjacent).
double constraintNeed(const CoordinateConstraint& cc, const EdgeLengths& model_lengths,
                      double model_total, double data_total) {
  const auto len = model_lengths.find({cc.part, cc.of});
  const double share = len != model_lengths.end() && model_total > 0 && std::isfinite(len->second)
                           ? len->second / model_total
                           : 0.0;
  return cc.margin * share * data_total;
}

}  // namespace

bool dropsRestingEnds(const MatchingParameters& params, const ModelTree& model) {
  return params.resting_ends == RestingEnds::Model ? model.drop_resting_ends
                                                   : params.resting_ends == RestingEnds::Drop;
}

TreeMatchingRegistration::BranchStart TreeMatchingRegistration::branchStart(
    const SkeletonTree& tree, int vertex) {
  const auto inc = tree.incidentEdges();
  BranchStart out;
  out.junction = tree.vertices[static_cast<std::size_t>(vertex)].position;
  if (inc[static_cast<std::size_t>(vertex)].size() != 1) return out;
  auto other = [&](int e, int x) {
    const TreeEdge& te = tree.edges[static_cast<std::size_t>(e)];
    return te.a == x ? te.b : te.a;
  };
  int prev = vertex;
  int cur = other(inc[static_cast<std::size_t>(vertex)][0], vertex);
  int steps = 0;
  while (inc[static_cast<std::size_t>(cur)].size() == 2 &&
         steps++ < static_cast<int>(tree.vertices.size())) {
    const auto& ce = inc[static_cast<std::size_t>(cur)];
    const int nxt = other(ce[0], cur) == prev ? other(ce[1], cur) : other(ce[0], cur);
    prev = cur;
    cur = nxt;
  }
  out.junction = tree.vertices[static_cast<std::size_t>(cur)].position;
  const Eigen::Vector3d d = tree.vertices[static_cast<std::size_t>(prev)].position - out.junction;
  out.length = d.norm();
  if (out.length > 0) out.direction = d / out.length;
  return out;
}

Eigen::Vector3d TreeMatchingRegistration::tipOf(int d) const {
  const TreeVertex& v = tree_.vertices[static_cast<std::size_t>(d)];
  return v.tip ? *v.tip : v.position;
}

HomeomorphicAlignment::PairFilter TreeMatchingRegistration::constraintFilter() const {
  if (model_.coordinate_constraints.empty()) return {};
  // For every ordered model pair (a, c): the constraints whose two parts lie
  // on the path a..c, with the sign of their order along it and the
  // displacement they need (constraint_need_).
  const int n = static_cast<int>(model_.parts.size());
  const auto parent = pathParents(model_);
  struct Need {
    double sign;
    Eigen::Vector3d dir;
    double min;
  };
  auto at = std::make_shared<std::vector<std::vector<Need>>>(static_cast<std::size_t>(n * n));
  for (int a = 0; a < n; ++a)
    for (int c = 0; c < n; ++c) {
      if (a == c) continue;
      std::vector<int> order(static_cast<std::size_t>(n), -1);
      int k = 0;
      for (int x = a;; x = parent[static_cast<std::size_t>(c)][static_cast<std::size_t>(x)]) {
        order[static_cast<std::size_t>(x)] = k++;
        if (x == c) break;
      }
      for (std::size_t i = 0; i < model_.coordinate_constraints.size(); ++i) {
        const CoordinateConstraint& cc = model_.coordinate_constraints[i];
        const int op = order[static_cast<std::size_t>(cc.part)];
        const int oq = order[static_cast<std::size_t>(cc.of)];
        if (op < 0 || oq < 0) continue;
        (*at)[static_cast<std::size_t>(a * n + c)].push_back(
            {oq < op ? 1.0 : -1.0, cc.resolve(params_.up).normalized(), constraint_need_[i]});
      }
    }
  std::vector<Eigen::Vector3d> pos;
  for (const TreeVertex& v : tree_.vertices) pos.push_back(v.position);
  return [at, pos, n](int a, int c, int b, int d) {
    for (const Need& need : (*at)[static_cast<std::size_t>(a * n + c)])
      if (need.sign *
              (pos[static_cast<std::size_t>(d)] - pos[static_cast<std::size_t>(b)]).dot(need.dir) <=
          need.min)
        return false;
    return true;
  };
}

HomeomorphicAlignment::Status TreeMatchingRegistration::run(
    const std::vector<int>& pins, bool constrained, Alignment& out, std::string& why,
    const std::vector<std::vector<int>>& forbidden) const {
  HomeomorphicAlignment ha;
  ha.setModel(weighted_model_);
  ha.setData(weighted_data_);
  ha.setLimits(params_.limits);
  ha.setPins(pins);
  ha.setForbidden(forbidden);
  ha.setExtremityRule(params_.extremities_on_endings, params_.extremities_on_endings && keep_all_);
  ha.setThicknessWeight(params_.thickness_weight);
  if (constrained) ha.setPairFilter(constraint_filter_);
  auto status = ha.compute(out);
  why = ha.message();
  if (!constrained || model_.coordinate_constraints.empty()) return status;
  // The filter measures a constraint from the data vertex where the model
  // path leaves. Past a contracted data edge (a split junction) that is not
  // always where the part is reported (nor, for a part inside a merged
  // path, the place along it where it is put), and a labelling could break
  // a constraint where the user sees its parts. Such a labelling is not
  // kept: the two parts are forbidden on their vertices and the alignment
  // is computed again; after kConstraintRetries, there is none.
  std::vector<std::vector<int>> more = forbidden;
  more.resize(model_.parts.size());
  for (int attempt = 0; status == HomeomorphicAlignment::Status::Ok && std::isfinite(out.distance);
       ++attempt) {
    bool broken = false;
    std::vector<const LabelledPart*> at(model_.parts.size(), nullptr);
    const std::vector<LabelledPart> parts = partsOf(out);
    for (const LabelledPart& p : parts) at[static_cast<std::size_t>(model_.partIndex(p.name))] = &p;
    for (std::size_t k = 0; k < model_.coordinate_constraints.size(); ++k) {
      const CoordinateConstraint& cc = model_.coordinate_constraints[k];
      const LabelledPart* lp = at[static_cast<std::size_t>(cc.part)];
      const LabelledPart* lq = at[static_cast<std::size_t>(cc.of)];
      if (!lp || !lq) continue;
      const int dp = lp->vertex, dq = lq->vertex;
      const Eigen::Vector3d shift = lp->skeleton_position - lq->skeleton_position;
      if (shift.dot(cc.resolve(params_.up).normalized()) > constraint_need_[k]) continue;
      broken = true;
      more[static_cast<std::size_t>(cc.part)].push_back(dp);
      more[static_cast<std::size_t>(cc.of)].push_back(dq);
    }
    if (!broken) break;
    if (attempt == kConstraintRetries) {
      out = Alignment{};
      break;
    }
    ha.setForbidden(more);
    status = ha.compute(out);
    why = ha.message();
  }
  return status;
}

TreeMatchingRegistration::ChainGeometry TreeMatchingRegistration::chainGeometry(
    const std::vector<int>& m2d, const std::vector<int>& data) const {
  ChainGeometry geo;
  std::map<int, BranchStart> starts;
  double mean_len = 0;
  for (int d : data) {
    starts[d] = branchStart(tree_, d);
    mean_len += starts[d].length;
    geo.tip[d] = tipOf(d);
  }
  const double delta =
      params_.base_fraction * mean_len / static_cast<double>(std::max<std::size_t>(1, data.size()));
  for (int d : data) geo.base[d] = starts[d].junction + delta * starts[d].direction;
  // The wrist: the data vertex of the model's infinite limb end.
  const auto deg = model_.degrees();
  int ref = -1;
  for (const ModelEdge& e : model_.edges)
    if (e.infinite) ref = deg[static_cast<std::size_t>(e.a)] == 1 ? e.a : e.b;
  if (ref < 0 || m2d[static_cast<std::size_t>(ref)] < 0 || data.empty()) return geo;
  geo.wrist = tree_.vertices[static_cast<std::size_t>(m2d[static_cast<std::size_t>(ref)])].position;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int d : data) mean += geo.base[d];
  mean /= static_cast<double>(data.size());
  if ((mean - geo.wrist).norm() <= 0) return geo;
  geo.axis = (mean - geo.wrist).normalized();
  geo.has_axis = true;
  // The palm side: where the inner chain members' tips bend off the axis.
  const auto& chain = model_.between_constraints.front();
  Eigen::Vector3d bend = Eigen::Vector3d::Zero();
  double total = 0;
  for (std::size_t i = 1; i + 1 < chain.size(); ++i) {
    const int d = m2d[static_cast<std::size_t>(chain[i])];
    if (d < 0 || !geo.base.count(d)) continue;
    const Eigen::Vector3d v = geo.tip[d] - geo.base[d];
    bend += v - v.dot(geo.axis) * geo.axis;
    total += v.norm();
  }
  if (total <= 0 || bend.norm() < params_.palm_side_min * total) return geo;
  geo.normal = bend.normalized();
  geo.has_normal = true;
  // Base points on the palm plane: flexion scatters them towards the palm.
  const Eigen::Vector3d n = geo.normal;
  for (int d : data) {
    const BranchStart& s = starts[d];
    const Eigen::Vector3d L = s.junction - (s.junction - geo.wrist).dot(n) * n;
    Eigen::Vector3d u = s.direction - s.direction.dot(n) * n;
    if (u.norm() > 1e-9) u.normalize();
    geo.base[d] = L + delta * u;
  }
  return geo;
}

bool TreeMatchingRegistration::chainsHold(const ChainGeometry& geo,
                                          const std::vector<int>& m2d) const {
  for (const auto& chain : model_.between_constraints) {
    std::vector<Eigen::Vector3d> p;
    for (int m : chain) {
      const int d = m2d[static_cast<std::size_t>(m)];
      if (d < 0) continue;
      auto it = geo.base.find(d);
      p.push_back(it != geo.base.end() ? it->second : branchStart(tree_, d).junction);
    }
    for (std::size_t i = 1; i + 1 < p.size(); ++i)
      if ((p[i - 1] - p[i]).dot(p[i + 1] - p[i]) >= 0) return false;
  }
  return true;
}

double TreeMatchingRegistration::branchRadius(int d) const {
  const auto inc = tree_.incidentEdges();
  double sum = 0, len = 0;
  int prev = -1, cur = d;
  for (std::size_t steps = 0; steps <= tree_.vertices.size(); ++steps) {
    const auto& es = inc[static_cast<std::size_t>(cur)];
    if (prev >= 0 && es.size() != 2) break;  // the junction
    int next = -1;
    for (int e : es) {
      const TreeEdge& te = tree_.edges[static_cast<std::size_t>(e)];
      const int o = te.a == cur ? te.b : te.a;
      if (o == prev) continue;
      if (!te.infinite && te.weight > 0) {
        sum += te.radius * te.weight;
        len += te.weight;
      }
      next = o;
      break;
    }
    if (next < 0) break;
    prev = cur;
    cur = next;
  }
  return len > 0 ? sum / len : 0.0;
}

std::vector<std::vector<int>> TreeMatchingRegistration::fanOrders(
    const ChainGeometry& geo, const std::vector<int>& from, const std::vector<int>& members,
    const std::vector<int>& data, std::vector<int>& unclear) const {
  const auto& chain = model_.between_constraints.front();
  std::vector<int> rest_m;  // the matched members after the first, in chain order
  for (int m : chain)
    if (m != chain.front() && std::find(members.begin(), members.end(), m) != members.end())
      rest_m.push_back(m);
  const bool has_first = std::find(members.begin(), members.end(), chain.front()) != members.end();
  auto base = [&](int d) {
    auto it = geo.base.find(d);
    return it != geo.base.end() ? it->second : branchStart(tree_, d).junction;
  };
  // 1. The first: the base nearest the root along the hand's axis, and the
  // thickest (by rank; ties to the nearer base).
  std::map<int, double> radius;
  for (int d : data) radius[d] = branchRadius(d);
  int first = -1;
  std::vector<int> others = data;
  if (has_first) {
    auto h = [&](int d) { return (base(d) - geo.wrist).dot(geo.axis); };
    // A branch's rank: how many are strictly nearer the wrist, plus how many
    // are strictly thicker (equal radii, or none known, rank alike).
    auto rank = [&](int d) {
      int k = 0;
      for (int o : data) k += (h(o) < h(d)) + (radius[o] > radius[d]);
      return k;
    };
    for (int d : data)
      if (first < 0 || rank(d) < rank(first) || (rank(d) == rank(first) && h(d) < h(first))) first = d;
    others.erase(std::find(others.begin(), others.end(), first));
  }
  // 2. The others across the palm. Flexion turns a finger in its own plane,
  // across the palm's line of knuckles, so a branch's mean point keeps its
  // place along that line, w, where its base (the bases' principal
  // direction off the axis, in the palm plane when its normal is known)
  // and its tip may not.
  auto flat = [&](Eigen::Vector3d v) {
    v -= v.dot(geo.axis) * geo.axis;
    if (geo.has_normal) v -= v.dot(geo.normal) * geo.normal;
    return v;
  };
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  if (others.size() >= 2) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int d : others) mean += flat(base(d) - geo.wrist);
    mean /= static_cast<double>(others.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int d : others) {
      const Eigen::Vector3d v = flat(base(d) - geo.wrist) - mean;
      cov += v * v.transpose();
    }
    w = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
  }
  std::vector<std::vector<int>> out;
  if (!(w.norm() > 0)) return out;
  std::map<int, double> at;
  for (int d : data) at[d] = branchMean(d).dot(w);
  std::sort(others.begin(), others.end(), [&](int x, int y) { return at[x] < at[y]; });
  // Neighbours closer than fan_min_gap of their radii: no order between them.
  for (std::size_t i = 0; i + 1 < others.size(); ++i) {
    const int x = others[i], y = others[i + 1];
    const double r = 0.5 * (radius[x] + radius[y]);
    if (params_.fan_min_gap > 0 && r > 0 && at[y] - at[x] < params_.fan_min_gap * r)
      for (int d : {x, y})
        if (std::find(unclear.begin(), unclear.end(), d) == unclear.end()) unclear.push_back(d);
  }
  // 3. The direction: from the first's side (the end nearer it along w);
  // without the first, both.
  std::vector<std::vector<int>> orders;
  if (first >= 0) {
    if (std::abs(at[first] - at[others.back()]) < std::abs(at[first] - at[others.front()]))
      std::reverse(others.begin(), others.end());
    orders.push_back(others);
  } else {
    orders.push_back(others);
    orders.push_back(std::vector<int>(others.rbegin(), others.rend()));
  }
  for (const auto& order : orders) {
    std::vector<int> m2d = from;
    if (first >= 0) m2d[static_cast<std::size_t>(chain.front())] = first;
    for (std::size_t i = 0; i < rest_m.size() && i < order.size(); ++i)
      m2d[static_cast<std::size_t>(rest_m[i])] = order[i];
    out.push_back(std::move(m2d));
  }
  return out;
}

Eigen::Vector3d TreeMatchingRegistration::branchMean(int d) const {
  const auto inc = tree_.incidentEdges();
  Eigen::Vector3d sum = tipOf(d);
  int n = 1, prev = -1, cur = d;
  for (std::size_t steps = 0; steps <= tree_.vertices.size(); ++steps) {
    const auto& es = inc[static_cast<std::size_t>(cur)];
    if (prev >= 0 && es.size() != 2) break;  // the junction
    sum += tree_.vertices[static_cast<std::size_t>(cur)].position;
    ++n;
    int next = -1;
    for (int e : es) {
      const TreeEdge& te = tree_.edges[static_cast<std::size_t>(e)];
      const int o = te.a == cur ? te.b : te.a;
      if (o != prev) {
        next = o;
        break;
      }
    }
    if (next < 0) break;
    prev = cur;
    cur = next;
  }
  return sum / n;
}

int TreeMatchingRegistration::palmSide(const ChainGeometry& geo,
                                       const std::vector<int>& m2d) const {
  const Chirality chir =
      params_.chirality != Chirality::None ? params_.chirality : model_.chirality;
  if (chir == Chirality::None || !geo.has_axis || !geo.has_normal) return 0;
  std::vector<Eigen::Vector3d> B;
  for (int m : model_.between_constraints.front()) {
    const int d = m2d[static_cast<std::size_t>(m)];
    if (d >= 0 && geo.base.count(d)) B.push_back(geo.base.at(d));
  }
  if (B.size() < 3) return 0;
  // The chain's direction: least squares of base point against rank.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& b : B) mean += b;
  mean /= static_cast<double>(B.size());
  const double mid = 0.5 * static_cast<double>(B.size() - 1);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < B.size(); ++i) x += (static_cast<double>(i) - mid) * (B[i] - mean);
  const double c = x.cross(geo.axis).dot(geo.normal);
  if (std::abs(c) <= 1e-12 * std::max(1e-12, x.norm())) return 0;
  const bool negative_for_right = true;
  return ((c < 0) == negative_for_right) == (chir == Chirality::Right) ? 1 : -1;
}

std::vector<int> TreeMatchingRegistration::chainMembers(const std::vector<int>& m2d) const {
  std::vector<int> members;
  for (const auto& chain : model_.between_constraints)
    for (int m : chain)
      if (m2d[static_cast<std::size_t>(m)] >= 0 &&
          std::find(members.begin(), members.end(), m) == members.end())
        members.push_back(m);
  return members;
}

std::vector<TreeMatchingRegistration::ChainOrder> TreeMatchingRegistration::keptOrders(
    const std::vector<int>& m2d0, const std::vector<int>& members, BetweenReport& report) const {
  std::vector<int> data;
  for (int m : members) data.push_back(m2d0[static_cast<std::size_t>(m)]);
  const ChainGeometry geo = chainGeometry(m2d0, data);
  std::vector<ChainOrder> kept;
  if (model_.between_rule == ModelTree::BetweenRule::Fan && geo.has_axis) {
    for (std::vector<int>& m2d : fanOrders(geo, m2d0, members, data, report.unclear)) {
      ++report.orders_tried;
      const int side = palmSide(geo, m2d);
      if (side < 0) {
        ++report.palm_side_rejected;
        continue;
      }
      const bool identity = m2d == m2d0;
      kept.push_back({std::move(m2d), side, identity});
    }
  } else {
    std::vector<std::size_t> perm(members.size());
    std::iota(perm.begin(), perm.end(), 0);
    do {
      std::vector<int> m2d = m2d0;
      bool identity = true;
      for (std::size_t i = 0; i < members.size(); ++i) {
        m2d[static_cast<std::size_t>(members[i])] = data[perm[i]];
        identity &= perm[i] == i;
      }
      ++report.orders_tried;
      if (!chainsHold(geo, m2d)) continue;
      const int side = palmSide(geo, m2d);
      if (side < 0) {
        ++report.palm_side_rejected;
        continue;
      }
      kept.push_back({std::move(m2d), side, identity});
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
  report.orders_kept = static_cast<int>(kept.size());
  // A conclusive palm side beats an unknown one.
  if (std::any_of(kept.begin(), kept.end(), [](const ChainOrder& c) { return c.side > 0; }))
    kept.erase(
        std::remove_if(kept.begin(), kept.end(), [](const ChainOrder& c) { return c.side <= 0; }),
        kept.end());
  return kept;
}

bool TreeMatchingRegistration::orderAdmissible(const std::vector<int>& m2d) const {
  if (!between_.applied) return true;
  const std::vector<int> members = chainMembers(m2d);
  if (members.size() < 2 || members.size() > 7) return true;
  BetweenReport scratch;
  const std::vector<ChainOrder> kept = keptOrders(m2d, members, scratch);
  return std::any_of(kept.begin(), kept.end(), [](const ChainOrder& c) { return c.identity; });
}

Alignment TreeMatchingRegistration::cheapestOrder(
    const std::vector<ChainOrder>& kept, const std::vector<int>& members,
    const std::vector<std::vector<int>>& forbidden) const {
  Alignment best;
  for (std::size_t k = 0; k < kept.size() && k < kMaxOrderRuns; ++k) {
    std::vector<int> pins(model_.parts.size(), -1);
    for (int m : members) pins[static_cast<std::size_t>(m)] = kept[k].m2d[static_cast<std::size_t>(m)];
    Alignment a;
    std::string why;
    if (run(pins, params_.coordinate_constraints, a, why, forbidden) ==
            HomeomorphicAlignment::Status::Ok &&
        a.distance < best.distance)
      best = std::move(a);
  }
  return best;
}

bool TreeMatchingRegistration::settleAlternative(
    Alignment& alt, const std::vector<std::vector<int>>& forbidden) const {
  const std::vector<int> members = chainMembers(alt.model_to_data);
  BetweenReport scratch;
  const std::vector<ChainOrder> kept = keptOrders(alt.model_to_data, members, scratch);
  Alignment best = cheapestOrder(kept, members, forbidden);
  if (!std::isfinite(best.distance)) return false;
  alt = std::move(best);
  return true;
}

void TreeMatchingRegistration::settleBetween(FrameResult& result) {
  if (!params_.between_constraints || model_.between_constraints.empty()) return;
  const std::vector<int> members = chainMembers(alignment_.model_to_data);
  if (members.size() < 2 || members.size() > 7) return;
  between_.applied = true;
  const std::vector<ChainOrder> kept = keptOrders(alignment_.model_to_data, members, between_);
  for (const ChainOrder& c : kept)
    if (c.identity) return;  // the optimum itself satisfies everything
  Alignment best = cheapestOrder(kept, members, {});
  const double limit = std::min(alignment_.distance + params_.between_tolerance, params_.threshold);
  if (std::isfinite(best.distance) && best.distance <= limit) {
    alignment_ = std::move(best);
    between_.changed = true;
    return;
  }
  between_.satisfied = false;
  const std::string why =
      "no order of the between-constrained parts satisfies the chain" +
      std::string(between_.palm_side_rejected ? " on the palm side of the declared chirality"
                                              : "") +
      " within " + fmt(params_.between_tolerance) + " of the optimal distance " +
      fmt(alignment_.distance) + " (" + std::to_string(between_.orders_tried) + " orders tried, " +
      std::to_string(kept.size()) + " kept" +
      (kept.empty() ? std::string()
       : std::isfinite(best.distance)
           ? ", the best of them at distance " + fmt(best.distance) +
                 (best.distance > params_.threshold ? ", above the threshold" : "")
           : ", none of them alignable") +
      ")";
  if (params_.keep_best_when_unsatisfiable) {
    result.message = why + "; kept the optimal alignment";
  } else {
    result.abort(AbortReason::ConstraintsUnsatisfiable, why);
  }
}

void TreeMatchingRegistration::settleSymmetric() {
  for (const auto& group : model_.symmetric) {
    std::vector<int> ids;
    bool all = true;
    for (int m : group) {
      const int d = alignment_.model_to_data[static_cast<std::size_t>(m)];
      all &= d >= 0;
      ids.push_back(d);
    }
    if (!all) continue;
    std::vector<int> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    if (sorted == ids) continue;
    std::vector<int> pins(model_.parts.size(), -1);
    if (between_.applied)
      for (const auto& chain : model_.between_constraints)
        for (int m : chain)
          pins[static_cast<std::size_t>(m)] = alignment_.model_to_data[static_cast<std::size_t>(m)];
    for (std::size_t i = 0; i < group.size(); ++i)
      pins[static_cast<std::size_t>(group[i])] = sorted[i];
    Alignment a;
    std::string why;
    if (run(pins, params_.coordinate_constraints, a, why) == HomeomorphicAlignment::Status::Ok &&
        a.distance <= alignment_.distance + 1e-9)
      alignment_ = std::move(a);
  }
}

void TreeMatchingRegistration::fillParts(FrameResult& result) const {
  result.parts = partsOf(alignment_);
}

std::vector<LabelledPart> TreeMatchingRegistration::partsOf(const Alignment& alignment) const {
  std::vector<LabelledPart> parts;
  const auto deg = model_.degrees();
  const EdgeLengths model_len = edgeLengths(model_);
  const EdgeLengths data_len = edgeLengths(tree_);
  auto vpos = [&](int d) { return tree_.vertices[static_cast<std::size_t>(d)].position; };
  for (std::size_t m = 0; m < model_.parts.size(); ++m) {
    LabelledPart part;
    part.name = model_.parts[m];
    const int d = alignment.model_to_data[m];
    if (d >= 0) {
      part.vertex = d;
      part.skeleton_position = vpos(d);
      part.position = deg[m] == 1 ? tipOf(d) : vpos(d);
      parts.push_back(part);
      continue;
    }
    // Inside a merged model path: the same fraction of length along the data path.
    for (const MergedEdge& me : alignment.merged) {
      auto it = std::find(me.model_path.begin() + 1, me.model_path.end() - 1, static_cast<int>(m));
      if (me.model_path.size() < 3 || it == me.model_path.end() - 1) continue;
      double before = 0, total = 0;
      for (std::size_t k = 0; k + 1 < me.model_path.size(); ++k) {
        const double l = model_len.at({me.model_path[k], me.model_path[k + 1]});
        if (me.model_path.begin() + static_cast<long>(k) < it) before += l;
        total += l;
      }
      const double dtotal = pathLength(data_len, me.data_path);
      if (!std::isfinite(total) || !std::isfinite(dtotal) || total <= 0) break;
      const double target = dtotal * before / total;
      double acc = 0;
      for (std::size_t k = 0; k + 1 < me.data_path.size(); ++k) {
        const double l = data_len.at({me.data_path[k], me.data_path[k + 1]});
        if (acc + l >= target || k + 2 == me.data_path.size()) {
          const double t = l > 0 ? std::clamp((target - acc) / l, 0.0, 1.0) : 0.0;
          const int a = me.data_path[k], b = me.data_path[k + 1];
          part.skeleton_position = vpos(a) + t * (vpos(b) - vpos(a));
          part.position = part.skeleton_position;
          part.vertex = t < 0.5 ? a : b;
          parts.push_back(part);
          break;
        }
        acc += l;
      }
      break;
    }
  }
  return parts;
}

bool TreeMatchingRegistration::align(FrameResult& result) {
  result.model = model_.name;
  result.threshold = params_.threshold;
  result.tree = tree_;
  result.cycles_broken = tree_.cycles_broken;
  result.bumps_pruned = tree_.bumps_pruned;
  result.parts.clear();
  result.distance.reset();
  result.matched = false;
  result.reason = AbortReason::None;
  result.message.clear();
  alignment_ = Alignment{};
  between_ = BetweenReport{};
  keep_all_ = true;
  result.partial = false;
  result.missing.clear();
  result.confidence.reset();
  const std::string problem = model_.check();
  if (!problem.empty()) throw InputError("model \"" + model_.name + "\": " + problem);
  // What every alignment of this frame shares: both trees and the constraint filter.
  weighted_model_ = WeightedTree::fromModel(model_);
  weighted_data_ = WeightedTree::fromSkeleton(tree_);
  constraint_need_.clear();
  const EdgeLengths model_lengths = edgeLengths(model_);
  for (const CoordinateConstraint& cc : model_.coordinate_constraints)
    constraint_need_.push_back(
        constraintNeed(cc, model_lengths, finiteTotal(model_), finiteTotal(tree_)));
  constraint_filter_ = constraintFilter();
  if (tree_.vertices.empty()) {
    result.abort(AbortReason::EmptyHull, "the data tree is empty");
    return false;
  }
  if (tree_.has_cycle || (!tree_.isTree() && tree_.edges.size() >= tree_.vertices.size())) {
    result.abort(AbortReason::SkeletonHasCycle,
                 "the skeleton has a cycle: its graph is not a tree");
    return false;
  }
  if (!tree_.isTree()) {
    result.abort(AbortReason::InputError, "the data tree is not connected");
    return false;
  }
  Alignment a;
  std::string why;
  const auto status = run({}, params_.coordinate_constraints, a, why);
  if (status == HomeomorphicAlignment::Status::TooLarge) {
    result.abort(AbortReason::TreeTooLarge, why);
    return false;
  }
  if (status != HomeomorphicAlignment::Status::Ok) {
    result.abort(AbortReason::InputError, why);
    return false;
  }
  if (!std::isfinite(a.distance) && params_.extremities_on_endings && params_.allow_partial) {
    // No alignment keeps every extremity: the best one that keeps some.
    keep_all_ = false;
    Alignment p;
    if (run({}, params_.coordinate_constraints, p, why) == HomeomorphicAlignment::Status::Ok &&
        std::isfinite(p.distance))
      a = std::move(p);
  }
  if (!std::isfinite(a.distance)) {
    keep_all_ = false;
    Alignment free;
    std::string w2;
    if (params_.coordinate_constraints && !model_.coordinate_constraints.empty() &&
        run({}, false, free, w2) == HomeomorphicAlignment::Status::Ok &&
        std::isfinite(free.distance)) {
      result.abort(AbortReason::ConstraintsUnsatisfiable,
                   "no alignment satisfies the coordinate constraints of model \"" + model_.name +
                       "\" with up = (" + fmt(params_.up.x()) + ", " + fmt(params_.up.y()) + ", " +
                       fmt(params_.up.z()) + ")");
    } else {
      result.abort(AbortReason::DistanceAboveThreshold,
                   "no alignment of finite cost: the infinite limbs of the model and of the data "
                   "tree (border anchors) do not correspond");
    }
    return false;
  }
  result.distance = a.distance;
  if (a.distance > params_.threshold) {
    result.abort(AbortReason::DistanceAboveThreshold,
                 "distance " + fmt(a.distance) + " above the threshold " + fmt(params_.threshold));
    return false;
  }
  alignment_ = std::move(a);
  settleBetween(result);
  if (result.reason == AbortReason::ConstraintsUnsatisfiable) return false;
  settleSymmetric();
  result.distance = alignment_.distance;
  fillParts(result);
  const auto deg = model_.degrees();
  const std::vector<std::string> stubs = dropStubs(result);
  const std::vector<std::string> resting = dropRestingEnds(result);
  auto listed = [](const std::vector<std::string>& l, const std::string& n) {
    return std::find(l.begin(), l.end(), n) != l.end();
  };
  for (std::size_t m = 0; m < model_.parts.size(); ++m)
    if (deg[m] == 1 && (alignment_.model_to_data[m] < 0 || listed(stubs, model_.parts[m]) ||
                        listed(resting, model_.parts[m])))
      result.missing.push_back(model_.parts[m]);
  std::string msg;
  // Every extremity labelled, yet far from the model: on real motion from
  // few views such labellings were mostly wrong (T_c, ALGORITHMS.md section 7).
  if (result.missing.empty() && params_.complete_threshold < params_.threshold &&
      alignment_.distance > params_.complete_threshold) {
    result.abort(AbortReason::DistanceAboveThreshold,
                 "every extremity labelled, but at distance " + fmt(alignment_.distance) +
                     " above the complete threshold " + fmt(params_.complete_threshold) +
                     ": a whole labelling this unlike the model is more often wrong than right");
    return false;
  }
  if (result.missing.empty()) {
    result.matched = true;
    msg =
        "matched: distance " + fmt(alignment_.distance) + " <= threshold " + fmt(params_.threshold);
  } else {
    result.partial = true;
    int endings = 0, extremities = 0;
    for (std::size_t v = 0; v < tree_.vertices.size(); ++v)
      endings += tree_.vertices[v].kind == VertexKind::Ending;
    for (int d : deg) extremities += d == 1;
    std::string names;
    for (const std::string& n : result.missing) names += (names.empty() ? "" : ", ") + n;
    msg = "partial: " + names + " not found: ";
    if (!stubs.empty())
      msg += "the branch labelled so is shorter than " + fmt(params_.min_limb_ratio) +
             " of the model's limb (a stub: the limb may lie along the body)";
    else if (!resting.empty())
      msg +=
          "the branch labelled so ends where a loop of the skeleton was cut, and the hull "
          "goes on past it (the limb rests on the body: where it ends is unknown)";
    else if (endings < extremities)
      msg += "the data tree has " + std::to_string(endings) + " endings for the model's " +
             std::to_string(extremities) +
             " extremities (a limb lying along the body or against another one merges into it)";
    else
      msg +=
          "no alignment puts every extremity on an ending of the data tree within the "
          "constraints";
    msg += "; distance " + fmt(alignment_.distance);
  }
  result.reason = AbortReason::None;
  if (between_.changed) msg += "; order of the between-constrained parts fixed by the constraints";
  result.message = result.message.empty() ? msg : msg + "; " + result.message;
  if (params_.confidence) {
    computeConfidence(result);
    if (result.confidence && *result.confidence < params_.min_confidence) {
      const double c = *result.confidence;
      result.abort(AbortReason::Ambiguous,
                   "ambiguous: another labelling costs nearly the same (confidence " + fmt(c) +
                       " < " + fmt(params_.min_confidence) + ", distance " +
                       fmt(alignment_.distance) + ")");
      result.confidence = c;
      return false;
    }
    dropAmbiguousParts(result);
  }
  dropUnclearOrder(result);
  dropIncompleteFan(result);
  return result.matched;
}

void TreeMatchingRegistration::dropIncompleteFan(FrameResult& result) const {
  if (!params_.fan_whole || !between_.applied || !(result.matched || result.partial) ||
      model_.between_rule != ModelTree::BetweenRule::Fan)
    return;
  const auto& chain = model_.between_constraints.front();
  auto reported = [&](int m) {
    const std::string& name = model_.parts[static_cast<std::size_t>(m)];
    return std::any_of(result.parts.begin(), result.parts.end(),
                       [&](const LabelledPart& p) { return p.name == name; });
  };
  std::vector<std::string> named, lacking;
  for (std::size_t i = 0; i < chain.size(); ++i)
    if (i > 0 && reported(chain[i]))
      named.push_back(model_.parts[static_cast<std::size_t>(chain[i])]);
    else if (!reported(chain[i]))
      lacking.push_back(model_.parts[static_cast<std::size_t>(chain[i])]);
  if (named.empty() || lacking.empty()) return;
  const std::optional<double> frame = moveToMissing(result, named);
  std::string names, without;
  for (const std::string& n : named) names += (names.empty() ? "" : ", ") + n;
  for (const std::string& n : lacking) without += (without.empty() ? "" : ", ") + n;
  demoteToPartial(result, names + ": not named, since the fan's names come from its order " +
                              "across the palm from " +
                              model_.parts[static_cast<std::size_t>(chain.front())] +
                              " and the fan lacks " + without);
  if (result.confidence) result.confidence = frame;
}

void TreeMatchingRegistration::dropUnclearOrder(FrameResult& result) const {
  if (between_.unclear.empty() || !(result.matched || result.partial)) return;
  std::vector<std::string> dropped;
  for (const LabelledPart& p : result.parts)
    if (std::find(between_.unclear.begin(), between_.unclear.end(), p.vertex) != between_.unclear.end())
      dropped.push_back(p.name);
  if (dropped.empty()) return;
  const std::optional<double> frame = moveToMissing(result, dropped);
  std::string names;
  for (const std::string& n : dropped) names += (names.empty() ? "" : ", ") + n;
  const std::string why = names + ": closer across the palm than " + fmt(params_.fan_min_gap) +
                          " finger radii to a neighbour, so their order is not clear";
  demoteToPartial(result, why);
  if (result.confidence) result.confidence = frame;
}

void TreeMatchingRegistration::keepAgreedExtremities(FrameResult& result, const FrameResult& other,
                                                     double tolerance, const std::string& why) const {
  if (!(result.matched || result.partial) || !(other.matched || other.partial)) return;
  const auto deg = model_.degrees();
  std::vector<std::string> dropped;
  for (const LabelledPart& p : result.parts) {
    const int m = model_.partIndex(p.name);
    if (m < 0 || deg[static_cast<std::size_t>(m)] != 1) continue;
    // A part of a symmetric group may carry its partner's name in the
    // other (left and right cost the same): the group's parts count alike.
    std::vector<int> alike{m};
    for (const std::vector<int>& group : model_.symmetric)
      if (std::find(group.begin(), group.end(), m) != group.end()) alike = group;
    const bool agreed = std::any_of(other.parts.begin(), other.parts.end(), [&](const LabelledPart& o) {
      return std::find(alike.begin(), alike.end(), model_.partIndex(o.name)) != alike.end() &&
             (o.position - p.position).norm() <= tolerance;
    });
    if (!agreed) dropped.push_back(p.name);
  }
  if (dropped.empty()) return;
  const std::optional<double> frame = moveToMissing(result, dropped);
  std::string names;
  for (const std::string& n : dropped) names += (names.empty() ? "" : ", ") + n;
  demoteToPartial(result, names + ": " + why);
  if (result.confidence) result.confidence = frame;
}

void TreeMatchingRegistration::demoteToPartial(FrameResult& result, const std::string& why) const {
  if (result.matched) {
    result.matched = false;
    result.partial = true;
    result.message = "partial: " + why + "; distance " + fmt(alignment_.distance);
  } else {
    result.message += "; " + why;
  }
}

std::optional<double> TreeMatchingRegistration::moveToMissing(
    FrameResult& result, const std::vector<std::string>& dropped) const {
  result.parts.erase(std::remove_if(result.parts.begin(), result.parts.end(),
                                    [&](const LabelledPart& p) {
                                      return std::find(dropped.begin(), dropped.end(), p.name) !=
                                             dropped.end();
                                    }),
                     result.parts.end());
  result.missing.insert(result.missing.end(), dropped.begin(), dropped.end());
  // The frame's confidence is now that of the extremities it still labels.
  const auto deg = model_.degrees();
  std::optional<double> frame;
  for (const LabelledPart& p : result.parts) {
    const int m = model_.partIndex(p.name);
    if (m >= 0 && deg[static_cast<std::size_t>(m)] == 1 && p.confidence)
      frame = frame ? std::min(*frame, *p.confidence) : *p.confidence;
  }
  return frame;
}

void TreeMatchingRegistration::dropAmbiguousParts(FrameResult& result) const {
  if (!(params_.min_part_confidence > 0) && !(params_.min_cut_end_confidence > 0)) return;
  const auto deg = model_.degrees();
  // Extremities below the confidence every extremity needs, and those on
  // cut ends below the one a cut end needs.
  std::vector<std::string> dropped, loose, on_cut;
  for (const LabelledPart& p : result.parts) {
    const int m = model_.partIndex(p.name);
    if (m < 0 || deg[static_cast<std::size_t>(m)] != 1 || !p.confidence) continue;
    const bool cut = p.vertex >= 0 && static_cast<std::size_t>(p.vertex) < tree_.vertices.size() &&
                     tree_.vertices[static_cast<std::size_t>(p.vertex)].cut;
    if (*p.confidence < params_.min_part_confidence)
      loose.push_back(p.name);
    else if (cut && *p.confidence < params_.min_cut_end_confidence)
      on_cut.push_back(p.name);
    else
      continue;
    dropped.push_back(p.name);
  }
  if (dropped.empty()) return;
  auto ambiguous = [](const std::vector<std::string>& parts, const std::string& where,
                      double below) {
    if (parts.empty()) return std::string();
    std::string names;
    for (const std::string& n : parts) names += (names.empty() ? "" : ", ") + n;
    return names + where + " ambiguous: another labelling puts " +
           (parts.size() == 1 ? "it" : "them") +
           " elsewhere at nearly the same cost (confidence below " + fmt(below) + ")";
  };
  std::string why = ambiguous(loose, "", params_.min_part_confidence);
  const std::string cut_why = ambiguous(
      on_cut, " on a cut end (a loop of the skeleton was cut there, where a limb touched the body),",
      params_.min_cut_end_confidence);
  if (!cut_why.empty()) why += (why.empty() ? "" : "; ") + cut_why;
  const std::optional<double> frame = moveToMissing(result, dropped);
  if (!frame) {
    // An ambiguous frame's `missing` keeps only what its labelling could not
    // place: the sequence pass may label the ambiguous parts from the take.
    result.missing.resize(result.missing.size() - dropped.size());
    result.abort(AbortReason::Ambiguous, "ambiguous: " + why);
    return;
  }
  result.confidence = frame;
  demoteToPartial(result, why);
}

std::vector<std::string> TreeMatchingRegistration::dropStubs(FrameResult& result) const {
  std::vector<std::string> stubs;
  if (!(params_.min_limb_ratio > 0)) return stubs;
  // Shares of each tree's finite length.
  const double mt = finiteTotal(model_), dt = finiteTotal(tree_);
  if (!(mt > 0) || !(dt > 0)) return stubs;
  const auto deg = model_.degrees();
  const EdgeLengths mlen = edgeLengths(model_), dlen = edgeLengths(tree_);
  for (const MergedEdge& me : alignment_.merged) {
    const int leaf = me.model_path.back();
    if (deg[static_cast<std::size_t>(leaf)] != 1) continue;
    const double ml = pathLength(mlen, me.model_path);
    double dl = pathLength(dlen, me.data_path);
    if (!std::isfinite(ml) || !std::isfinite(dl) || !(ml > 0)) continue;
    // The model's limb reaches the surface; the skeleton's branch stops about
    // a radius short of it: the limb is measured to its tip.
    const std::string& name = model_.parts[static_cast<std::size_t>(leaf)];
    for (const LabelledPart& p : result.parts)
      if (p.name == name) dl += (p.position - p.skeleton_position).norm();
    if ((dl / dt) / (ml / mt) >= params_.min_limb_ratio) continue;
    stubs.push_back(name);
    result.parts.erase(
        std::remove_if(result.parts.begin(), result.parts.end(),
                       [&](const LabelledPart& p) { return p.name == stubs.back(); }),
        result.parts.end());
  }
  return stubs;
}

std::vector<std::string> TreeMatchingRegistration::dropRestingEnds(FrameResult& result) const {
  std::vector<std::string> resting;
  if (!dropsRestingEnds(params_, model_)) return resting;
  const auto deg = model_.degrees();
  for (const LabelledPart& p : result.parts) {
    const int m = model_.partIndex(p.name);
    if (m < 0 || deg[static_cast<std::size_t>(m)] != 1 || p.vertex < 0 ||
        static_cast<std::size_t>(p.vertex) >= tree_.vertices.size())
      continue;
    if (tree_.vertices[static_cast<std::size_t>(p.vertex)].tip_capped) resting.push_back(p.name);
  }
  result.parts.erase(std::remove_if(result.parts.begin(), result.parts.end(),
                                    [&](const LabelledPart& p) {
                                      return std::find(resting.begin(), resting.end(), p.name) !=
                                             resting.end();
                                    }),
                     result.parts.end());
  return resting;
}

void TreeMatchingRegistration::keepSymmetricNames(Alignment& alt) const {
  for (const auto& g : model_.symmetric) {
    std::vector<int> free;  // the alternative's data vertices of the group
    for (int p : g) free.push_back(alt.model_to_data[static_cast<std::size_t>(p)]);
    std::vector<int> named(g.size(), -2);
    for (std::size_t i = 0; i < g.size(); ++i) {
      const int own = alignment_.model_to_data[static_cast<std::size_t>(g[i])];
      const auto it = std::find(free.begin(), free.end(), own);
      if (own >= 0 && it != free.end()) {
        named[i] = own;
        free.erase(it);
      }
    }
    for (std::size_t i = 0, f = 0; i < g.size(); ++i)
      if (named[i] == -2) named[i] = free[f++];
    for (std::size_t i = 0; i < g.size(); ++i)
      alt.model_to_data[static_cast<std::size_t>(g[i])] = named[i];
  }
}

bool TreeMatchingRegistration::reordersChain(const std::vector<int>& m2d) const {
  if (!params_.between_constraints) return false;
  for (const auto& chain : model_.between_constraints)
    for (int p : chain)
      for (int q : chain) {
        const int there = m2d[static_cast<std::size_t>(p)];
        if (p != q && there >= 0 && there == alignment_.model_to_data[static_cast<std::size_t>(q)])
          return true;
      }
  return false;
}

void TreeMatchingRegistration::computeConfidence(FrameResult& result) const {
  // The parts a part may trade places with without being "elsewhere": its
  // symmetric group, or its between chain (whose order the chain decides).
  const std::size_t n = model_.parts.size();
  std::vector<std::vector<int>> peers(n);
  for (std::size_t m = 0; m < n; ++m) peers[m] = {static_cast<int>(m)};
  auto join = [&](const std::vector<int>& group) {
    for (int m : group) peers[static_cast<std::size_t>(m)] = group;
  };
  for (const auto& g : model_.symmetric) join(g);
  if (params_.between_constraints)
    for (const auto& c : model_.between_constraints) join(c);
  // "Elsewhere" is farther than a tenth of the tree's extent (the scoring
  // tolerance of FORMATS.md section 4): a labelling that moves a part by
  // less is the same labelling.
  const std::size_t nv = tree_.vertices.size();
  std::vector<Eigen::Vector3d> where(nv);
  double extent = 0.0;
  for (std::size_t v = 0; v < nv; ++v) where[v] = tipOf(static_cast<int>(v));
  for (std::size_t a = 0; a < nv; ++a)
    for (std::size_t b = a + 1; b < nv; ++b)
      extent = std::max(extent, (where[a] - where[b]).norm());
  const double near = 0.1 * extent;
  const auto deg = model_.degrees();
  const double d = alignment_.distance;
  std::optional<double> frame;
  // The labellings weighed, told apart up to swaps within symmetric groups.
  auto key = [&](const Alignment& al) {
    std::vector<int> k = al.model_to_data;
    for (const auto& g : model_.symmetric) {
      std::vector<int> vs;
      for (int p : g) vs.push_back(k[static_cast<std::size_t>(p)]);
      std::sort(vs.begin(), vs.end());
      for (std::size_t i = 0; i < g.size(); ++i) k[static_cast<std::size_t>(g[i])] = vs[i];
    }
    return k;
  };
  std::vector<std::pair<std::vector<int>, Labelling>> weighed{
      {key(alignment_), Labelling{d, partsOf(alignment_)}}};
  for (LabelledPart& part : result.parts) {
    const int m = model_.partIndex(part.name);
    if (m < 0 || alignment_.model_to_data[static_cast<std::size_t>(m)] < 0) continue;
    std::vector<std::vector<int>> forbidden(n);
    for (int p : peers[static_cast<std::size_t>(m)]) {
      const int dp = alignment_.model_to_data[static_cast<std::size_t>(p)];
      if (dp < 0) continue;
      for (std::size_t v = 0; v < nv; ++v)
        if ((where[v] - where[static_cast<std::size_t>(dp)]).norm() <= near)
          forbidden[static_cast<std::size_t>(m)].push_back(static_cast<int>(v));
    }
    Alignment alt;
    std::string why;
    double c = 1.0;
    if (run({}, params_.coordinate_constraints, alt, why, forbidden) ==
            HomeomorphicAlignment::Status::Ok &&
        std::isfinite(alt.distance)) {
      // An alternative whose fingers are out of order is settled as the
      // frame's own alignment was (the cheapest order the between rules
      // keep, the part still elsewhere): the sequence pass may report a
      // listed labelling, and an unsettled one would undo settleBetween().
      // Unsettled, it is not listed; nor is one that names a chain part's
      // own branch by another part of the chain (the order is the between
      // rules' to decide, from the geometry, not the motion's). Unlisted,
      // it only bounds the confidence.
      const bool admissible =
          orderAdmissible(alt.model_to_data) || settleAlternative(alt, forbidden);
      c = alt.distance > 0 ? std::clamp(1.0 - d / alt.distance, 0.0, 1.0) : 0.0;
      std::vector<int> k = key(alt);
      if (admissible && !reordersChain(alt.model_to_data) &&
          std::none_of(weighed.begin(), weighed.end(),
                       [&](const auto& w) { return w.first == k; })) {
        keepSymmetricNames(alt);
        weighed.push_back({std::move(k), Labelling{alt.distance, partsOf(alt)}});
      }
    }
    part.confidence = c;
    if (deg[static_cast<std::size_t>(m)] == 1) frame = frame ? std::min(*frame, c) : c;
  }
  result.confidence = frame;
  std::stable_sort(weighed.begin() + 1, weighed.end(), [](const auto& a, const auto& b) {
    return a.second.distance < b.second.distance;
  });
  if (weighed.size() > kMaxLabellings) weighed.resize(kMaxLabellings);
  result.labellings.clear();
  for (auto& w : weighed) result.labellings.push_back(std::move(w.second));
}

}  // namespace topopose::matching
