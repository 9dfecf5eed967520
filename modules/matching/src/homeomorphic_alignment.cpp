#include "topopose/matching/homeomorphic_alignment.h"

#include <cmath>
#include <algorithm>
#include <functional>
#include <numeric>

namespace topopose::matching {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int lowestBit(int mask) { return __builtin_ctz(static_cast<unsigned>(mask)); }

}  // namespace

WeightedTree WeightedTree::fromSkeleton(const SkeletonTree& tree) {
  WeightedTree t;
  t.vertex_count = static_cast<int>(tree.vertices.size());
  for (const TreeEdge& e : tree.edges) t.edges.push_back({e.a, e.b, e.weight, e.infinite, e.radius});
  return t;
}

WeightedTree WeightedTree::fromModel(const ModelTree& model) {
  WeightedTree t;
  t.vertex_count = static_cast<int>(model.parts.size());
  for (const ModelEdge& e : model.edges)
    t.edges.push_back({e.a, e.b, e.length, e.infinite, e.thickness});
  return t;
}

int WeightedTree::maxDegree() const {
  std::vector<int> deg(static_cast<std::size_t>(std::max(vertex_count, 0)), 0);
  int best = 0;
  for (const Edge& e : edges)
    for (int x : {e.a, e.b})
      if (x >= 0 && x < vertex_count) best = std::max(best, ++deg[static_cast<std::size_t>(x)]);
  return best;
}

bool WeightedTree::isTree() const {
  if (vertex_count <= 0 || edges.size() != static_cast<std::size_t>(vertex_count - 1)) return false;
  std::vector<int> parent(static_cast<std::size_t>(vertex_count));
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) {
    return parent[static_cast<std::size_t>(x)] == x
               ? x
               : parent[static_cast<std::size_t>(x)] = find(parent[static_cast<std::size_t>(x)]);
  };
  for (const Edge& e : edges) {
    if (e.a < 0 || e.b < 0 || e.a >= vertex_count || e.b >= vertex_count) return false;
    if (!e.infinite && !(e.weight >= 0 && std::isfinite(e.weight))) return false;
    const int ra = find(e.a), rb = find(e.b);
    if (ra == rb) return false;
    parent[static_cast<std::size_t>(ra)] = rb;
  }
  return true;
}

bool WeightedTree::hasThickness() const {
  bool any = false;
  for (const Edge& e : edges) {
    if (e.infinite) continue;
    if (!(e.thickness > 0)) return false;
    any = true;
  }
  return any;
}

void HomeomorphicAlignment::Side::build(const WeightedTree& t, bool normalize,
                                        const std::vector<int>* pins, double lambda) {
  n = t.vertex_count;
  const auto N = static_cast<std::size_t>(n);
  adj.assign(N, {});
  double total = 0.0;
  for (const auto& e : t.edges)
    if (!e.infinite) total += e.weight;
  const double scale = normalize && total > 0 ? 1.0 / total : 1.0;
  // The second attribute: length x thickness, scaled to sum to 1 over the
  // finite edges, times lambda (0 when the term is off).
  double volume = 0.0;
  for (const auto& e : t.edges)
    if (!e.infinite) volume += e.weight * e.thickness;
  const double tscale = lambda > 0 && volume > 0 ? lambda / volume : 0.0;
  w.clear();
  len.clear();
  tau.clear();
  for (std::size_t k = 0; k < t.edges.size(); ++k) {
    const auto& e = t.edges[k];
    len.push_back(e.infinite ? 0.0 : e.weight * scale);
    tau.push_back(e.infinite ? 0.0 : e.weight * e.thickness * tscale);
    w.push_back(e.infinite ? kInf : len.back() + tau.back());
    adj[static_cast<std::size_t>(e.a)].push_back({e.b, static_cast<int>(k)});
    adj[static_cast<std::size_t>(e.b)].push_back({e.a, static_cast<int>(k)});
  }
  leaf.assign(N, 0);
  for (std::size_t x = 0; x < N; ++x) leaf[x] = adj[x].size() == 1;
  nbr_index.assign(N * N, -1);
  for (int x = 0; x < n; ++x)
    for (std::size_t i = 0; i < adj[static_cast<std::size_t>(x)].size(); ++i)
      nbr_index[static_cast<std::size_t>(x * n + adj[static_cast<std::size_t>(x)][i].first)] =
          static_cast<int>(i);
  // Paths: one traversal from every target y gives next[x][y] and path[x][y].
  next.assign(N * N, -1);
  path.assign(N * N, 0.0);
  path_inf.assign(N * N, 0);
  tpath.assign(N * N, 0.0);
  std::vector<int> stack;
  for (int y = 0; y < n; ++y) {
    next[static_cast<std::size_t>(y * n + y)] = y;
    stack.assign(1, y);
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (const auto& [z, e] : adj[static_cast<std::size_t>(x)]) {
        if (next[static_cast<std::size_t>(z * n + y)] >= 0) continue;
        next[static_cast<std::size_t>(z * n + y)] = x;
        const double we = w[static_cast<std::size_t>(e)];
        path[static_cast<std::size_t>(z * n + y)] =
            path[static_cast<std::size_t>(x * n + y)] + len[static_cast<std::size_t>(e)];
        path_inf[static_cast<std::size_t>(z * n + y)] =
            path_inf[static_cast<std::size_t>(x * n + y)] || std::isinf(we);
        tpath[static_cast<std::size_t>(z * n + y)] =
            tpath[static_cast<std::size_t>(x * n + y)] + tau[static_cast<std::size_t>(e)];
        stack.push_back(z);
      }
    }
  }
  slot.assign(N + 1, 0);
  mask_off.assign(N + 1, 0);
  for (std::size_t x = 0; x < N; ++x) {
    slot[x + 1] = slot[x] + static_cast<int>(adj[x].size());
    mask_off[x + 1] = mask_off[x] + (1 << adj[x].size());
  }
  mask_total = mask_off[N];
  branch.assign(static_cast<std::size_t>(slot[N]), -1.0);
  pinned_beyond.assign(static_cast<std::size_t>(slot[N]), 0);
  // branch(x, i) = w(x, y) + everything beyond y; memoised recursion.
  std::function<void(int, int)> fill = [&](int x, int i) {
    const auto s = static_cast<std::size_t>(slot[static_cast<std::size_t>(x)] + i);
    if (branch[s] >= 0) return;
    const auto [y, e] = adj[static_cast<std::size_t>(x)][static_cast<std::size_t>(i)];
    double sum = w[static_cast<std::size_t>(e)];
    char pinned = pins && static_cast<std::size_t>(y) < pins->size() &&
                  (*pins)[static_cast<std::size_t>(y)] >= 0;
    for (std::size_t k = 0; k < adj[static_cast<std::size_t>(y)].size(); ++k) {
      if (adj[static_cast<std::size_t>(y)][k].first == x) continue;
      fill(y, static_cast<int>(k));
      const auto sk = static_cast<std::size_t>(slot[static_cast<std::size_t>(y)]) + k;
      sum += branch[sk];
      pinned |= pinned_beyond[sk];
    }
    branch[s] = sum;
    pinned_beyond[s] = pinned;
  };
  for (int x = 0; x < n; ++x)
    for (std::size_t i = 0; i < adj[static_cast<std::size_t>(x)].size(); ++i)
      fill(x, static_cast<int>(i));
}

double HomeomorphicAlignment::Side::diff(int x, int y, const Side& o, int b, int d) const {
  const auto k1 = static_cast<std::size_t>(x * n + y);
  const auto k2 = static_cast<std::size_t>(b * o.n + d);
  if (path_inf[k1] != o.path_inf[k2]) return kInf;
  return std::abs(path[k1] - o.path[k2]) + std::abs(tpath[k1] - o.tpath[k2]);
}

bool HomeomorphicAlignment::pinOk(int m, int d) const {
  if (pins_.empty()) return true;
  const int p = pins_[static_cast<std::size_t>(m)];
  return p < 0 || p == d;
}

bool HomeomorphicAlignment::pairOk(int m, int d) const {
  if (!pinOk(m, d)) return false;
  if (on_endings_ && m_.isLeaf(m) && !d_.isLeaf(d)) return false;
  if (static_cast<std::size_t>(m) < forbidden_.size()) {
    const auto& f = forbidden_[static_cast<std::size_t>(m)];
    if (std::find(f.begin(), f.end(), d) != f.end()) return false;
  }
  return true;
}

double HomeomorphicAlignment::del1(int a, int c) const {
  if (keep_all_) return kInf;  // every model branch holds an extremity
  const int cp = m_.nx(c, a);
  const int i = m_.ix(cp, c);
  if (!pins_.empty() &&
      m_.pinned_beyond[static_cast<std::size_t>(m_.slot[static_cast<std::size_t>(cp)] + i)])
    return kInf;
  return m_.P(a, cp) + m_.br(cp, i);
}

double HomeomorphicAlignment::del2(int b, int d) const {
  const int dp = d_.nx(d, b);
  return d_.P(b, dp) + d_.br(dp, d_.ix(dp, d));
}

double HomeomorphicAlignment::sumDel1(int u, int S) const {
  double sum = 0.0;
  for (int m = S; m; m &= m - 1) sum += del1(u, m_.nb(u, lowestBit(m)));
  return sum;
}

double HomeomorphicAlignment::sumDel2(int v, int R) const {
  double sum = 0.0;
  for (int m = R; m; m &= m - 1) sum += d_.br(v, lowestBit(m));
  return sum;
}

// FD(u,S | v,R): align the model branches of u through S with the data
// branches of v through R, u and v being identified. Branching on the fate
// of the lowest branch s0 of S (deleted, paired with a data branch, its edge
// contracted taking data branches R' along, or taken along by the
// contraction of a data edge v-r) enumerates the same partitions as the
// recurrence of ALGORITHMS.md section 4 without its redundant orders.
double HomeomorphicAlignment::fd(int u, int S, int v, int R) {
  if (S == 0) return sumDel2(v, R);
  if (R == 0) return sumDel1(u, S);
  const std::size_t idx = fdIndex(u, S, v, R);
  if (!std::isnan(fd_val_[idx])) return fd_val_[idx];
  const int i0 = lowestBit(S);
  const int s0 = m_.nb(u, i0);
  const int S1 = S & ~(1 << i0);
  double best = kInf;
  std::uint32_t choice = 0;
  auto consider = [&](double c, std::uint32_t ch) {
    if (c < best) {
      best = c;
      choice = ch;
    }
  };
  // 1: delete the model branch s0.
  {
    const double first = del1(u, s0);
    if (first < best) consider(first + fd(u, S1, v, R), 1);
  }
  // 2: pair s0 with a data branch r.
  for (int m = R; m; m &= m - 1) {
    const int j = lowestBit(m);
    const double first = td(u, s0, v, d_.nb(v, j));
    if (first < best) consider(first + fd(u, S1, v, R & ~(1 << j)), 2u | static_cast<std::uint32_t>(j) << 3);
  }
  // 3: contract the model edge u-s0; the data branches R' go with s0's children.
  const double wus = m_.we(u, i0);
  // A contracted leaf edge would put an extremity on a junction.
  // A coordinate constraint on the edge fails on a zero-length path.
  if (std::isfinite(wus) && pairOk(s0, v) && !(on_endings_ && (m_.isLeaf(u) || m_.isLeaf(s0))) &&
      (!filter_ || filter_(u, s0, v, v))) {
    const int chs = m_.full(s0) & ~(1 << m_.ix(s0, u));
    for (int Rp = R;; Rp = (Rp - 1) & R) {
      const double first = wus + fd(s0, chs, v, Rp);
      if (first < best) consider(first + fd(u, S1, v, R & ~Rp), 3u | static_cast<std::uint32_t>(Rp) << 8);
      if (Rp == 0) break;
    }
  }
  // 4: contract a data edge v-r; the model branches S' (with s0) go with r's children.
  for (int m = on_endings_ && m_.isLeaf(u) ? 0 : R; m; m &= m - 1) {
    const int j = lowestBit(m);
    const double wvr = d_.we(v, j);
    if (!std::isfinite(wvr)) continue;
    const int r = d_.nb(v, j);
    const int chr = d_.full(r) & ~(1 << d_.ix(r, v));
    const int R1 = R & ~(1 << j);
    for (int Sp = S1;; Sp = (Sp - 1) & S1) {
      const int Sf = Sp | (1 << i0);
      const double first = wvr + fd(u, Sf, r, chr);
      if (first < best)
        consider(first + fd(u, S & ~Sf, v, R1),
                 4u | static_cast<std::uint32_t>(j) << 3 | static_cast<std::uint32_t>(Sf) << 8);
      if (Sp == 0) break;
    }
  }
  fd_val_[idx] = best;
  fd_choice_[idx] = choice;
  ++fd_filled_;
  return best;
}

// TD(a->c | b->d): the model path a..c merged into one edge and what lies
// beyond c, against the data path b..d and what lies beyond d (a ~ b).
double HomeomorphicAlignment::td(int a, int c, int b, int d) {
  const std::uint64_t key = td_flat_ ? 0 : tdKey(a, c, b, d);
  const std::size_t flat = td_flat_ ? tdIndex(a, c, b, d) : 0;
  if (td_flat_) {
    if (!std::isnan(td_val_[flat])) return td_val_[flat];
  } else if (auto it = td_.find(key); it != td_.end()) {
    return it->second.first;
  }
  const int p = m_.nx(c, a), q = d_.nx(d, b);
  const int ch1 = m_.full(c) & ~(1 << m_.ix(c, p));
  const int ch2 = d_.full(d) & ~(1 << d_.ix(d, q));
  double best = del1(a, c) + del2(b, d);
  std::uint32_t choice = 0;
  // 1: c and d matched.
  if (pairOk(c, d) && (!filter_ || filter_(a, c, b, d))) {
    const double diff = m_.diff(a, c, d_, b, d);
    if (diff < best) {
      const double cost = diff + fd(c, ch1, d, ch2);
      if (cost < best) {
        best = cost;
        choice = 1;
      }
    }
  }
  // 2: merge through d: keep one child d', delete the others.
  for (int m = ch2; m; m &= m - 1) {
    const int j = lowestBit(m);
    const double others = sumDel2(d, ch2 & ~(1 << j));
    if (others >= best) continue;
    const double cost = others + td(a, c, b, d_.nb(d, j));
    if (cost < best) {
      best = cost;
      choice = 2u | static_cast<std::uint32_t>(j) << 3;
    }
  }
  // 3: merge through c (never through a pinned model vertex).
  if (pins_.empty() || pins_[static_cast<std::size_t>(c)] < 0) {
    for (int m = ch1; m; m &= m - 1) {
      const int j = lowestBit(m);
      const double others = sumDel1(c, ch1 & ~(1 << j));
      if (others >= best) continue;
      const double cost = others + td(a, m_.nb(c, j), b, d);
      if (cost < best) {
        best = cost;
        choice = 3u | static_cast<std::uint32_t>(j) << 3;
      }
    }
  }
  if (td_flat_) {
    td_val_[flat] = best;
    td_choice_[flat] = choice;
  } else {
    td_[key] = {best, choice};
  }
  ++td_filled_;
  return best;
}

HomeomorphicAlignment::Status HomeomorphicAlignment::compute(Alignment& out) {
  out = Alignment{};
  message_.clear();
  if (!model_.isTree() || !data_.isTree()) {
    message_ = !model_.isTree() ? "the model is not a tree with non-negative weights"
                                : "the data is not a tree with non-negative weights";
    return Status::NotATree;
  }
  const int md = model_.maxDegree(), dd = data_.maxDegree();
  if (data_.vertex_count > limits_.max_data_vertices || dd > limits_.max_data_degree ||
      model_.vertex_count > limits_.max_model_vertices || md > limits_.max_model_degree ||
      dd > 8 || md > 8) {
    message_ = "tree too large for the alignment: data " + std::to_string(data_.vertex_count) +
               " vertices, degree " + std::to_string(dd) + " (limits " +
               std::to_string(limits_.max_data_vertices) + ", " +
               std::to_string(limits_.max_data_degree) + "); model " +
               std::to_string(model_.vertex_count) + " vertices, degree " + std::to_string(md) +
               " (limits " + std::to_string(limits_.max_model_vertices) + ", " +
               std::to_string(limits_.max_model_degree) + ")";
    return Status::TooLarge;
  }
  if (!pins_.empty()) pins_.resize(static_cast<std::size_t>(model_.vertex_count), -1);
  const double lambda =
      thickness_weight_ > 0 && model_.hasThickness() && data_.hasThickness() ? thickness_weight_ : 0.0;
  m_.build(model_, normalize_, pins_.empty() ? nullptr : &pins_, lambda);
  d_.build(data_, normalize_, nullptr, lambda);
  const std::size_t cells = static_cast<std::size_t>(m_.mask_total) *
                            static_cast<std::size_t>(d_.mask_total);
  fd_val_.assign(cells, std::numeric_limits<double>::quiet_NaN());
  fd_choice_.assign(cells, 0);
  fd_filled_ = 0;
  td_.clear();
  td_filled_ = 0;
  const std::size_t td_cells = static_cast<std::size_t>(m_.n) * static_cast<std::size_t>(m_.n) *
                               static_cast<std::size_t>(d_.n) * static_cast<std::size_t>(d_.n);
  td_flat_ = td_cells <= kFlatTdLimit;
  if (td_flat_) {
    td_val_.assign(td_cells, std::numeric_limits<double>::quiet_NaN());
    td_choice_.assign(td_cells, 0);
  } else {
    td_val_.clear();
    td_choice_.clear();
    td_.reserve(4096);
  }

  double best = kInf;
  int bp = -1, bq = -1;
  for (int p = 0; p < m_.n; ++p)
    for (int q = 0; q < d_.n; ++q) {
      if (!pairOk(p, q)) continue;
      const double c = fd(p, m_.full(p), q, d_.full(q));
      if (c < best || bp < 0) {
        best = c;
        bp = p;
        bq = q;
      }
    }
  out.distance = best;
  out.model_to_data.assign(static_cast<std::size_t>(m_.n), -1);
  out.data_to_model.assign(static_cast<std::size_t>(d_.n), -1);
  if (std::isfinite(best) && bp >= 0) {
    out.matched.push_back({bp, bq});
    out.model_to_data[static_cast<std::size_t>(bp)] = bq;
    out.data_to_model[static_cast<std::size_t>(bq)] = bp;
    traceFD(bp, m_.full(bp), bq, d_.full(bq), out);
  }
  return Status::Ok;
}

void HomeomorphicAlignment::deleteBeyond1(int x, int y, Alignment& out) {
  const int e = m_.adj[static_cast<std::size_t>(x)][static_cast<std::size_t>(m_.ix(x, y))].second;
  out.deleted_model_edges.push_back(e);
  out.deletion_cost += m_.w[static_cast<std::size_t>(e)];
  for (const auto& [z, ez] : m_.adj[static_cast<std::size_t>(y)])
    if (z != x) deleteBeyond1(y, z, out);
}

void HomeomorphicAlignment::deleteBeyond2(int x, int y, Alignment& out) {
  const int e = d_.adj[static_cast<std::size_t>(x)][static_cast<std::size_t>(d_.ix(x, y))].second;
  out.deleted_data_edges.push_back(e);
  out.deletion_cost += d_.w[static_cast<std::size_t>(e)];
  for (const auto& [z, ez] : d_.adj[static_cast<std::size_t>(y)])
    if (z != x) deleteBeyond2(y, z, out);
}

void HomeomorphicAlignment::traceDelete1(int a, int c, Alignment& out) {
  // The path a..c (its inner side branches are already gone) and all beyond c.
  int x = c;
  const int cp = m_.nx(c, a);
  for (int y = cp; x != a; x = y, y = m_.nx(y, a)) {
    if (x != c) {
      const int e = m_.adj[static_cast<std::size_t>(x)][static_cast<std::size_t>(m_.ix(x, y))].second;
      out.deleted_model_edges.push_back(e);
      out.deletion_cost += m_.w[static_cast<std::size_t>(e)];
    }
    if (y == a) break;
  }
  deleteBeyond1(cp, c, out);
}

void HomeomorphicAlignment::traceDelete2(int b, int d, Alignment& out) {
  int x = d;
  const int dp = d_.nx(d, b);
  for (int y = dp; x != b; x = y, y = d_.nx(y, b)) {
    if (x != d) {
      const int e = d_.adj[static_cast<std::size_t>(x)][static_cast<std::size_t>(d_.ix(x, y))].second;
      out.deleted_data_edges.push_back(e);
      out.deletion_cost += d_.w[static_cast<std::size_t>(e)];
    }
    if (y == b) break;
  }
  deleteBeyond2(dp, d, out);
}

void HomeomorphicAlignment::traceFD(int u, int S, int v, int R, Alignment& out) {
  if (S == 0) {
    for (int m = R; m; m &= m - 1) deleteBeyond2(v, d_.nb(v, lowestBit(m)), out);
    return;
  }
  if (R == 0) {
    for (int m = S; m; m &= m - 1) deleteBeyond1(u, m_.nb(u, lowestBit(m)), out);
    return;
  }
  const std::uint32_t ch = fd_choice_[fdIndex(u, S, v, R)];
  const int i0 = lowestBit(S);
  const int s0 = m_.nb(u, i0);
  const int S1 = S & ~(1 << i0);
  const int j = static_cast<int>((ch >> 3) & 7u);
  const int mask = static_cast<int>(ch >> 8);
  switch (ch & 7u) {
    case 1:
      deleteBeyond1(u, s0, out);
      traceFD(u, S1, v, R, out);
      break;
    case 2:
      traceTD(u, s0, v, d_.nb(v, j), out);
      traceFD(u, S1, v, R & ~(1 << j), out);
      break;
    case 3: {
      const int e = m_.adj[static_cast<std::size_t>(u)][static_cast<std::size_t>(i0)].second;
      out.deleted_model_edges.push_back(e);
      out.deletion_cost += m_.w[static_cast<std::size_t>(e)];
      out.model_to_data[static_cast<std::size_t>(s0)] = v;
      traceFD(s0, m_.full(s0) & ~(1 << m_.ix(s0, u)), v, mask, out);
      traceFD(u, S1, v, R & ~mask, out);
      break;
    }
    case 4: {
      const int r = d_.nb(v, j);
      const int e = d_.adj[static_cast<std::size_t>(v)][static_cast<std::size_t>(j)].second;
      out.deleted_data_edges.push_back(e);
      out.deletion_cost += d_.w[static_cast<std::size_t>(e)];
      out.data_to_model[static_cast<std::size_t>(r)] = u;
      traceFD(u, mask, r, d_.full(r) & ~(1 << d_.ix(r, v)), out);
      traceFD(u, S & ~mask, v, R & ~(1 << j), out);
      break;
    }
    default: break;
  }
}

void HomeomorphicAlignment::traceTD(int a, int c, int b, int d, Alignment& out) {
  const std::uint32_t ch =
      td_flat_ ? td_choice_[tdIndex(a, c, b, d)] : td_.at(tdKey(a, c, b, d)).second;
  const int p = m_.nx(c, a), q = d_.nx(d, b);
  const int ch1 = m_.full(c) & ~(1 << m_.ix(c, p));
  const int ch2 = d_.full(d) & ~(1 << d_.ix(d, q));
  const int j = static_cast<int>((ch >> 3) & 7u);
  switch (ch & 7u) {
    case 0:
      traceDelete1(a, c, out);
      traceDelete2(b, d, out);
      break;
    case 1: {
      MergedEdge me;
      for (int x = a;; x = m_.nx(x, c)) {
        me.model_path.push_back(x);
        if (x == c) break;
      }
      for (int x = b;; x = d_.nx(x, d)) {
        me.data_path.push_back(x);
        if (x == d) break;
      }
      me.cost = m_.diff(a, c, d_, b, d);
      out.resize_cost += me.cost;
      out.merged.push_back(std::move(me));
      out.matched.push_back({c, d});
      out.model_to_data[static_cast<std::size_t>(c)] = d;
      out.data_to_model[static_cast<std::size_t>(d)] = c;
      traceFD(c, ch1, d, ch2, out);
      break;
    }
    case 2:
      for (int m = ch2 & ~(1 << j); m; m &= m - 1) deleteBeyond2(d, d_.nb(d, lowestBit(m)), out);
      traceTD(a, c, b, d_.nb(d, j), out);
      break;
    case 3:
      for (int m = ch1 & ~(1 << j); m; m &= m - 1) deleteBeyond1(c, m_.nb(c, lowestBit(m)), out);
      traceTD(a, m_.nb(c, j), b, d, out);
      break;
    default: break;
  }
}

}  // namespace topopose::matching
