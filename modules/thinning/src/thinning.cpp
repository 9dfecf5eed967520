// ACK3a: asymmetric parallel curvilinear thinning on critical kernels.
// G. Bertrand, "On critical kernels", C. R. Acad. Sci. Paris 2007;
// G. Bertrand, M. Couprie, "Three-dimensional parallel thinning algorithms
// based on critical kernels" (2010) and "Asymmetric parallel 3D thinning
// scheme and algorithms based on isthmuses", Pattern Recognition Letters
// 2016. Semantics: ALGORITHMS.md section 2.
#include "topopose/thinning/thinning.h"

#include "topopose/thinning/topology_tables.h"

#include "topopose/common/distance_transform.h"
#include "topopose/common/parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace topopose::thinning {
namespace {

// --- 2D simple points (8-adjacency for the object, 4 for the background) ---
// The 8 in-plane neighbours (i, j) in {-1,0,1}^2 minus the centre, bit
// (i+1) + 3 (j+1) with the centre 4 squeezed out.
constexpr int bit2(int i, int j) {
  const int k = (i + 1) + 3 * (j + 1);
  return k < 4 ? k : k - 1;
}

std::array<bool, 256> makeSimple2D() {
  std::array<bool, 256> table{};
  for (int w = 0; w < 256; ++w) {
    bool in[9] = {};
    for (int k = 0; k < 9; ++k)
      if (k != 4) in[k] = (w >> (k < 4 ? k : k - 1)) & 1;
    // Components of `set` among the 3x3 (centre excluded), 8- or 4-adjacent;
    // with `touching`, only those 4-adjacent to the centre count.
    auto count = [](const bool* set, bool eight, bool touching) {
      int label[9];
      std::fill(label, label + 9, -1);
      int n = 0, counted = 0;
      for (int s = 0; s < 9; ++s) {
        if (!set[s] || label[s] >= 0) continue;
        int stack[9], top = 0;
        stack[top++] = s;
        label[s] = n;
        bool touches = false;
        while (top) {
          const int p = stack[--top];
          if (p == 1 || p == 3 || p == 5 || p == 7) touches = true;
          for (int q = 0; q < 9; ++q) {
            if (!set[q] || label[q] >= 0) continue;
            const int di = std::abs(p % 3 - q % 3), dj = std::abs(p / 3 - q / 3);
            if (eight ? std::max(di, dj) == 1 : di + dj == 1) {
              label[q] = n;
              stack[top++] = q;
            }
          }
        }
        ++n;
        if (!touching || touches) ++counted;
      }
      return counted;
    };
    bool bg[9] = {};
    for (int k = 0; k < 9; ++k) bg[k] = k != 4 && !in[k];
    table[w] = count(in, true, false) == 1 && count(bg, false, true) == 1;
  }
  return table;
}

const std::array<bool, 256>& simple2D() {
  static const std::array<bool, 256> table = makeSimple2D();
  return table;
}

// --- a small deterministic parallel-for over contiguous chunks ---
template <typename F>
void parallelChunks(std::size_t n, int threads, F&& f) {
  // Below this size a thread costs more than it saves.
  constexpr std::size_t kMinPerThread = 2048;
  const int t = static_cast<int>(
      std::max<std::size_t>(1, std::min<std::size_t>(threads, n / kMinPerThread)));
  runOnChunks(t, n, f);
}

// --- the thinning engine on a grid padded by one empty voxel ---
enum Flag : std::uint8_t {
  kCand = 1,    // simple and not in K (this iteration)
  kSel = 2,     // selected into Y by a critical clique (this iteration)
  kKeep = 4,    // in K: anchors and accumulated isthmuses
  kListed = 8,  // in the border list
  kAnchor = 16, // given by the caller: never removed
};

class Engine {
 public:
  // Works on the bounding box of the occupied voxels plus one empty voxel on
  // every side (the index order there is the grid's raster order).
  Engine(const VoxelGrid& grid, const ThinningOptions& opts)
      : opts_(opts), tables_(TopologyTables::instance()) {
    if (!grid.occupiedBounds(lo_, hi_)) {  // empty: a 0-sized box
      hi_ = Eigen::Vector3i::Constant(-1);
      lo_ = Eigen::Vector3i::Zero();
    }
    w_ = hi_.x() - lo_.x() + 3;
    h_ = hi_.y() - lo_.y() + 3;
    l_ = hi_.z() - lo_.z() + 3;
    sy_ = w_;
    sz_ = static_cast<std::ptrdiff_t>(w_) * h_;
    const std::size_t n = static_cast<std::size_t>(w_) * h_ * l_;
    obj_.assign(n, 0);
    flags_.assign(n, 0);
    for (int z = lo_.z(); z <= hi_.z(); ++z)
      for (int y = lo_.y(); y <= hi_.y(); ++y)
        for (int x = lo_.x(); x <= hi_.x(); ++x)
          if (grid.at(x, y, z)) obj_[inner(x, y, z)] = 1;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx || dy || dz) off_[neighbourBit(dx, dy, dz)] = dx + dy * sy_ + dz * sz_;
    if (opts_.selection == SelectionRule::MaxDistance) dist_ = squaredDistanceTransform(obj_.data(), w_, h_, l_);
    if (opts_.persistence > 0) birth_.assign(n, 0);
    threads_ = threadCount(opts_.threads);
  }

  /** Working index of grid voxel (x, y, z), which must lie in the box. */
  std::size_t inner(int x, int y, int z) const {
    return static_cast<std::size_t>(x - lo_.x() + 1) +
           static_cast<std::size_t>(w_) * (static_cast<std::size_t>(y - lo_.y() + 1) +
                                           static_cast<std::size_t>(h_) * (z - lo_.z() + 1));
  }

  void anchor(std::size_t i) { flags_[i] |= kKeep | kAnchor; }

  ThinningResult run() {
    ThinningResult res;
    buildList();
    std::vector<std::vector<std::size_t>> per_thread(threads_);
    std::vector<std::size_t> cand, removed;
    for (int iter = 1;; ++iter) {
      res.iterations = iter;
      phaseA(iter, per_thread, cand);
      for (int d = 2; d >= 0; --d) cliquePass(d, cand, per_thread);
      removed.clear();
      for (std::size_t v : cand)
        if (!(flags_[v] & kSel)) removed.push_back(v);
      for (std::size_t v : removed) obj_[v] = 0;
      res.removed += removed.size();
      if (removed.empty() || (opts_.max_iterations > 0 && iter >= opts_.max_iterations)) break;
      updateList(removed);
    }
    if (opts_.strict_thinness) res.leftovers = removeLeftovers();
    return res;
  }

  // Outside the box the grid is empty already; returns the voxels left.
  std::size_t writeBack(VoxelGrid& grid) const {
    std::size_t left = 0;
    for (int z = lo_.z(); z <= hi_.z(); ++z)
      for (int y = lo_.y(); y <= hi_.y(); ++y)
        for (int x = lo_.x(); x <= hi_.x(); ++x) {
          const std::uint8_t b = obj_[inner(x, y, z)];
          grid.set(x, y, z, b);
          left += b;
        }
    return left;
  }

 private:
  std::uint32_t mask(std::size_t v) const {
    std::uint32_t m = 0;
    for (int b = 0; b < 26; ++b) m |= static_cast<std::uint32_t>(obj_[v + off_[b]]) << b;
    return m;
  }

  // Sequential removal of the simple voxels that are neither ending points
  // nor anchors; deterministic (raster order, repeated until stable).
  std::size_t removeLeftovers() {
    std::vector<std::size_t> skel;
    for (std::size_t v = 0; v < obj_.size(); ++v)
      if (obj_[v] && !(flags_[v] & kAnchor)) skel.push_back(v);
    std::size_t removed = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t v : skel) {
        if (!obj_[v]) continue;
        const std::uint32_t m = mask(v);
        if ((m & (m - 1)) != 0 && tables_.simple(m)) {  // more than one neighbour
          obj_[v] = 0;
          ++removed;
          changed = true;
        }
      }
    }
    return removed;
  }

  bool border(std::size_t v) const {
    return !obj_[v - 1] || !obj_[v + 1] || !obj_[v - sy_] || !obj_[v + sy_] || !obj_[v - sz_] ||
           !obj_[v + sz_];
  }

  // Interior voxels are never simple (T6b = 0) and never isthmuses (T26 = 1),
  // so only the voxels with a background face neighbour are examined; voxels
  // in K never change again and leave the list.
  void buildList() {
    list_.clear();
    for (std::size_t v = 0; v < obj_.size(); ++v)
      if (obj_[v] && !(flags_[v] & kKeep) && border(v)) {
        list_.push_back(v);
        flags_[v] |= kListed;
      }
  }

  void updateList(const std::vector<std::size_t>& removed) {
    std::vector<std::size_t> added;
    const std::ptrdiff_t face[6] = {-1, 1, -sy_, sy_, -sz_, sz_};
    for (std::size_t r : removed)
      for (std::ptrdiff_t o : face) {
        const std::size_t q = r + o;
        if (obj_[q] && !(flags_[q] & (kListed | kKeep))) {
          flags_[q] |= kListed;
          added.push_back(q);
        }
      }
    std::sort(added.begin(), added.end());
    std::vector<std::size_t> kept;
    kept.reserve(list_.size() + added.size());
    for (std::size_t v : list_) {
      if (obj_[v] && !(flags_[v] & kKeep)) {
        kept.push_back(v);
      } else {
        flags_[v] &= static_cast<std::uint8_t>(~kListed);
      }
    }
    list_.clear();
    std::merge(kept.begin(), kept.end(), added.begin(), added.end(), std::back_inserter(list_));
  }

  // Phase A: accumulate the isthmuses into K, mark the candidates.
  void phaseA(int iter, std::vector<std::vector<std::size_t>>& per_thread,
              std::vector<std::size_t>& cand) {
    for (auto& p : per_thread) p.clear();
    parallelChunks(list_.size(), threads_, [&](int t, std::size_t a, std::size_t b) {
      auto& out = per_thread[t];
      for (std::size_t k = a; k < b; ++k) {
        const std::size_t v = list_[k];
        const std::uint32_t m = mask(v);
        std::uint8_t f = flags_[v] & static_cast<std::uint8_t>(~(kCand | kSel));
        if (tables_.curveIsthmus(m)) {
          if (opts_.persistence <= 0) {
            f |= kKeep;
          } else {
            if (birth_[v] == 0) birth_[v] = iter;
            if (iter - birth_[v] >= opts_.persistence) f |= kKeep;
          }
        } else if (!(f & kKeep) && tables_.simple(m)) {
          f |= kCand;
          out.push_back(v);
        }
        flags_[v] = f;
      }
    });
    cand.clear();
    for (const auto& p : per_thread) cand.insert(cand.end(), p.begin(), p.end());
  }

  bool isFree(std::size_t v) const { return (flags_[v] & (kCand | kSel)) == kCand; }

  std::size_t select(const std::size_t* c, int n) const {
    std::size_t best = c[0];
    for (int i = 1; i < n; ++i) {
      if (opts_.selection == SelectionRule::MaxDistance) {
        if (dist_[c[i]] > dist_[best] || (dist_[c[i]] == dist_[best] && c[i] < best)) best = c[i];
      } else if (c[i] < best) {
        best = c[i];
      }
    }
    return best;
  }

  // One pass of phase B over the d-cliques made only of free candidates;
  // the selected voxels join Y after the pass (order-independent).
  void cliquePass(int d, const std::vector<std::size_t>& cand,
                  std::vector<std::vector<std::size_t>>& per_thread) {
    for (auto& p : per_thread) p.clear();
    const std::ptrdiff_t axis[3] = {1, sy_, sz_};
    const auto& s2 = simple2D();
    parallelChunks(cand.size(), threads_, [&](int t, std::size_t a, std::size_t b) {
      auto& out = per_thread[t];
      for (std::size_t k = a; k < b; ++k) {
        const std::size_t c = cand[k];
        if (!isFree(c)) continue;
        if (d == 2) {
          // 2-cliques {c, c + e}: critical iff the projection of the 2x3x3
          // block on the face plane is not a 2D simple configuration.
          for (int ax = 0; ax < 3; ++ax) {
            const std::size_t q = c + axis[ax];
            if (!obj_[q] || !isFree(q)) continue;
            const std::ptrdiff_t u = axis[(ax + 1) % 3], v = axis[(ax + 2) % 3];
            unsigned w = 0;
            for (int j = -1; j <= 1; ++j)
              for (int i = -1; i <= 1; ++i) {
                if (!i && !j) continue;
                const std::ptrdiff_t o = i * u + j * v;
                if (obj_[c + o] | obj_[q + o]) w |= 1u << bit2(i, j);
              }
            if (!s2[w]) {
              const std::size_t pair[2] = {c, q};
              out.push_back(select(pair, 2));
            }
          }
        } else if (d == 1) {
          // 1-cliques: X ∩ the 4 voxels around an edge, with a diagonal
          // pair; critical iff the 2x2 blocks before and after the edge are
          // both empty or both not. Evaluated once, from its first voxel.
          for (int ax = 0; ax < 3; ++ax) {
            const std::ptrdiff_t e = axis[ax], u = axis[(ax + 1) % 3], v = axis[(ax + 2) % 3];
            for (int iv = 0; iv <= 1; ++iv)
              for (int iu = 0; iu <= 1; ++iu) {
                const std::size_t p00 = c - iu * u - iv * v;
                const std::size_t sq[4] = {p00, p00 + u, p00 + v, p00 + u + v};
                if (!((obj_[sq[0]] && obj_[sq[3]]) || (obj_[sq[1]] && obj_[sq[2]]))) continue;
                std::size_t members[4];
                int n = 0;
                bool ok = true;
                for (std::size_t s : sq) {
                  if (!obj_[s]) continue;
                  if (!isFree(s) || s < c) {
                    ok = false;
                    break;
                  }
                  members[n++] = s;
                }
                if (!ok) continue;
                bool before = false, after = false;
                for (std::size_t s : sq) {
                  before = before || obj_[s - e];
                  after = after || obj_[s + e];
                }
                if (before == after) out.push_back(select(members, n));
              }
          }
        } else {
          // 0-cliques: X ∩ a 2x2x2 cube whose voxels meet only in its centre
          // vertex (both layers occupied along every axis); always critical
          // (the core of an essential vertex is empty). This is wider than
          // "contains an antipodal pair": three voxels pairwise sharing an
          // edge, e.g. (1,0,0), (0,1,0), (0,0,1), also meet in one vertex
          // only, and with the antipodal rule alone such a set (and some
          // balls) vanishes in one iteration.
          for (int iz = 0; iz <= 1; ++iz)
            for (int iy = 0; iy <= 1; ++iy)
              for (int ix = 0; ix <= 1; ++ix) {
                const std::size_t p0 = c - ix * axis[0] - iy * axis[1] - iz * axis[2];
                std::size_t members[8];
                int n = 0;
                unsigned lo = 0, hi = 0;  // per axis: bit set if that layer is occupied
                bool ok = true;
                for (int k = 0; k < 8 && ok; ++k) {
                  const int bx = k & 1, by = (k >> 1) & 1, bz = k >> 2;
                  const std::size_t s = p0 + bx * axis[0] + by * axis[1] + bz * axis[2];
                  if (!obj_[s]) continue;
                  if (!isFree(s) || s < c) ok = false;
                  members[n++] = s;
                  lo |= (bx ? 0u : 1u) | (by ? 0u : 2u) | (bz ? 0u : 4u);
                  hi |= (bx ? 1u : 0u) | (by ? 2u : 0u) | (bz ? 4u : 0u);
                }
                if (ok && lo == 7u && hi == 7u) out.push_back(select(members, n));
              }
        }
      }
    });
    for (const auto& p : per_thread)
      for (std::size_t v : p) flags_[v] |= kSel;
  }

  ThinningOptions opts_;
  const TopologyTables& tables_;
  Eigen::Vector3i lo_, hi_;  // bounding box of the object in the grid
  int w_ = 0, h_ = 0, l_ = 0;
  std::ptrdiff_t sy_ = 0, sz_ = 0;
  std::ptrdiff_t off_[26] = {};
  int threads_ = 1;
  std::vector<std::uint8_t> obj_, flags_;
  std::vector<std::uint32_t> dist_;
  std::vector<int> birth_;
  std::vector<std::size_t> list_;
};

}  // namespace

std::uint32_t neighbourhoodMask(const VoxelGrid& grid, int x, int y, int z) {
  std::uint32_t m = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx || dy || dz) && grid.get(x + dx, y + dy, z + dz))
          m |= 1u << neighbourBit(dx, dy, dz);
  return m;
}

ThinningResult thinACK3a(VoxelGrid& grid, const ThinningOptions& opts) {
  Engine engine(grid, opts);
  std::vector<Eigen::Vector3i> anchors;
  for (const auto& a : opts.anchors)
    if (grid.contains(a) && grid.at(a)) anchors.push_back(a);
  if (opts.border_anchors) {
    for (const auto& a : borderAnchors(grid)) anchors.push_back(a);
  }
  for (const auto& a : anchors) engine.anchor(engine.inner(a.x(), a.y(), a.z()));
  ThinningResult res = engine.run();
  res.remaining = engine.writeBack(grid);
  res.anchors = std::move(anchors);
  return res;
}

VoxelGrid skeletonize(const VoxelGrid& grid, const ThinningOptions& opts, ThinningResult* result) {
  VoxelGrid out = grid;
  ThinningResult r = thinACK3a(out, opts);
  if (result) *result = std::move(r);
  return out;
}

}  // namespace topopose::thinning
