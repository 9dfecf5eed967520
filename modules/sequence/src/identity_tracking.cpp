#include "topopose/sequence/identity_tracking.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

namespace topopose::sequence {

namespace {

// The front is given for the first frame: its word outweighs any motion.
constexpr double kFrontWeight = 100.0;
// Without other evidence, a segment's first frame keeps its labelling.
constexpr double kStartSwapCost = 1e-9;

struct Pair {
  std::string a, b;
};

// Where each part of a frame is once the pairs of `pattern` are swapped.
std::map<std::string, Eigen::Vector3d> positions(const FrameResult& r,
                                                 const std::vector<Pair>& pairs, unsigned pattern) {
  std::map<std::string, Eigen::Vector3d> at;
  for (const LabelledPart& p : r.parts) at[p.name] = p.position;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(pattern >> k & 1u)) continue;
    auto ia = at.find(pairs[k].a), ib = at.find(pairs[k].b);
    std::optional<Eigen::Vector3d> pa, pb;
    if (ia != at.end()) pa = ia->second;
    if (ib != at.end()) pb = ib->second;
    at.erase(pairs[k].a);
    at.erase(pairs[k].b);
    if (pa) at[pairs[k].b] = *pa;
    if (pb) at[pairs[k].a] = *pb;
  }
  return at;
}

// Where each part was last seen on the best path into a state, and how fast
// it moved there: a part a frame does not label keeps its place, so that
// naming a part the last frame missed is not free (a partial frame with one
// hand would otherwise give that hand either name at no cost).
struct Trail {
  std::map<std::string, Eigen::Vector3d> at, velocity;  // velocity: per frame number
  std::map<std::string, int> seen;                      // frame number

  // `from` followed by the parts `here` of frame `frame`.
  void extend(const Trail& from, const std::map<std::string, Eigen::Vector3d>& here, int frame) {
    *this = from;
    for (const auto& [name, p] : here) {
      const auto was = from.at.find(name);
      if (was != from.at.end())
        velocity[name] = (p - was->second) / static_cast<double>(frame - from.seen.at(name));
      at[name] = p;
      seen[name] = frame;
    }
  }
  // Where the parts should be at `frame`: the last place plus `share` of
  // the last velocity times the frames since.
  std::map<std::string, Eigen::Vector3d> predict(int frame, double share) const {
    std::map<std::string, Eigen::Vector3d> out = at;
    for (auto& [name, p] : out) {
      const auto v = velocity.find(name);
      if (v != velocity.end()) p += share * static_cast<double>(frame - seen.at(name)) * v->second;
    }
    return out;
  }
};

double motion(const std::map<std::string, Eigen::Vector3d>& from,
              const std::map<std::string, Eigen::Vector3d>& to) {
  double d = 0.0;
  for (const auto& [name, p] : to) {
    auto it = from.find(name);
    if (it != from.end()) d += (p - it->second).norm();
  }
  return d;
}

std::string renamed(const std::string& name, const std::vector<Pair>& pairs, unsigned pattern) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(pattern >> k & 1u)) continue;
    if (name == pairs[k].a) return pairs[k].b;
    if (name == pairs[k].b) return pairs[k].a;
  }
  return name;
}

void apply(FrameResult& r, const std::vector<Pair>& pairs, unsigned pattern) {
  for (LabelledPart& p : r.parts) p.name = renamed(p.name, pairs, pattern);
  for (std::string& m : r.missing) m = renamed(m, pairs, pattern);
  for (Labelling& l : r.labellings)
    for (LabelledPart& p : l.parts) p.name = renamed(p.name, pairs, pattern);
}

// The subject's left in frame r as its facing parts show it: up x the sum
// of their tips' horizontal offsets from the ends of their skeleton limbs.
std::optional<Eigen::Vector3d> facingLeft(const FrameResult& r, const ModelTree& model,
                                          const Eigen::Vector3d& up) {
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  for (int f : model.facing)
    for (const LabelledPart& p : r.parts)
      if (p.name == model.parts[static_cast<std::size_t>(f)]) {
        const Eigen::Vector3d d = p.position - p.skeleton_position;
        forward += d - d.dot(up) * up;
      }
  const Eigen::Vector3d left = up.cross(forward);
  if (!(left.norm() > 1e-9)) return std::nullopt;
  return left.normalized();
}

// How far the pairs `which` of a frame (positions `at`) have their left part
// on the right of `left`: the sum of the lateral overlaps (0 when on their sides).
double wrongSide(const std::map<std::string, Eigen::Vector3d>& at, const std::vector<Pair>& pairs,
                 unsigned which, const Eigen::Vector3d& left) {
  double cost = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(which >> k & 1u)) continue;
    const std::string& l = leftOf(pairs[k].a, pairs[k].b);
    const std::string& r = &l == &pairs[k].a ? pairs[k].b : pairs[k].a;
    const auto pl = at.find(l), pr = at.find(r);
    if (pl == at.end() || pr == at.end()) continue;
    cost += std::max(0.0, -(pl->second - pr->second).dot(left));
  }
  return cost;
}

}  // namespace

const std::string& leftOf(const std::string& a, const std::string& b) {
  if (!a.empty() && !b.empty() && a.back() == 'r' && b.back() == 'l') return b;
  return a;
}

TrackReport trackIdentities(std::vector<FrameResult>& results, const ModelTree& model,
                            const TrackOptions& options) {
  std::stable_sort(results.begin(), results.end(),
                   [](const FrameResult& a, const FrameResult& b) { return a.frame < b.frame; });
  std::vector<Pair> pairs;
  for (const auto& g : model.symmetric)
    if (g.size() == 2)
      pairs.push_back({model.parts[static_cast<std::size_t>(g[0])],
                       model.parts[static_cast<std::size_t>(g[1])]});
  pairs.resize(std::min<std::size_t>(pairs.size(), 8));  // 256 patterns at most
  const unsigned patterns = 1u << pairs.size();

  TrackReport report;
  report.frames.resize(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    report.frames[i].frame = results[i].frame;
    report.frames[i].why = "no parts";
  }
  // Segments of labelled frames whose gaps are at most max_gap.
  std::vector<std::vector<std::size_t>> segments;
  int last = std::numeric_limits<int>::min();
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].parts.empty()) continue;
    if (segments.empty() || results[i].frame - last > options.max_gap) segments.emplace_back();
    segments.back().push_back(i);
    last = results[i].frame;
  }
  report.segments = static_cast<int>(segments.size());
  const Eigen::Vector3d up = options.up.normalized();
  // The subject's left, across up, when the front is known.
  std::optional<Eigen::Vector3d> left;
  if (options.front) {
    const Eigen::Vector3d l = up.cross(*options.front - options.front->dot(up) * up);
    if (l.norm() > 1e-9) left = l.normalized();
  }
  const bool facing = options.facing_weight > 0 && !model.facing.empty();
  const unsigned all_pairs = patterns - 1;
  auto swaps = [](unsigned s) { return static_cast<int>(std::bitset<32>(s).count()); };
  for (const auto& seg : segments) {
    // Per frame, the cost of each pattern apart from motion: the facing
    // cue's wrong-side overlap, and at the first frame where a pair is
    // labelled whole, the front's (heavy: the front is given for it).
    std::vector<unsigned> front_pairs(seg.size(), 0);
    if (left) {
      for (std::size_t k = 0; k < pairs.size(); ++k)
        for (std::size_t t = 0; t < seg.size(); ++t) {
          const auto at = positions(results[seg[t]], pairs, 0);
          if (at.count(pairs[k].a) && at.count(pairs[k].b)) {
            front_pairs[t] |= 1u << k;
            break;
          }
        }
    }
    std::vector<std::optional<Eigen::Vector3d>> cue(seg.size());
    if (facing)
      for (std::size_t t = 0; t < seg.size(); ++t) cue[t] = facingLeft(results[seg[t]], model, up);
    auto unary = [&](std::size_t t, const std::map<std::string, Eigen::Vector3d>& here) {
      double c = 0.0;
      if (front_pairs[t]) c += kFrontWeight * wrongSide(here, pairs, front_pairs[t], *left);
      if (cue[t]) c += options.facing_weight * wrongSide(here, pairs, all_pairs, *cue[t]);
      return c;
    };
    // Viterbi: cost[s] of the best labelling of the segment so far that
    // ends with pattern s. Without a cue or a front the segment's first
    // frame keeps its own labelling (a swap there costs a hair more).
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<std::vector<unsigned>> back(seg.size(), std::vector<unsigned>(patterns, 0));
    std::vector<double> cost(patterns, inf);
    std::vector<Trail> prev(patterns);
    for (unsigned s = 0; s < patterns; ++s) {
      const auto here = positions(results[seg[0]], pairs, s);
      prev[s].extend(Trail{}, here, results[seg[0]].frame);
      cost[s] = unary(0, here) + kStartSwapCost * swaps(s);
    }
    for (std::size_t t = 1; t < seg.size(); ++t) {
      const int frame = results[seg[t]].frame;
      std::vector<std::map<std::string, Eigen::Vector3d>> predicted(patterns);
      for (unsigned q = 0; q < patterns; ++q)
        if (cost[q] < inf) predicted[q] = prev[q].predict(frame, options.velocity);
      std::vector<Trail> cur(patterns);
      std::vector<double> next(patterns, inf);
      for (unsigned s = 0; s < patterns; ++s) {
        const auto here = positions(results[seg[t]], pairs, s);
        const double u = unary(t, here);
        for (unsigned q = 0; q < patterns; ++q) {
          if (cost[q] == inf) continue;
          const double c = cost[q] + motion(predicted[q], here) + u;
          if (c < next[s] - 1e-12) {
            next[s] = c;
            back[t][s] = q;
          }
        }
        if (next[s] < inf) cur[s].extend(prev[back[t][s]], here, frame);
      }
      cost.swap(next);
      prev.swap(cur);
    }
    unsigned best = 0;
    for (unsigned s = 1; s < patterns; ++s)
      if (cost[s] < cost[best] - 1e-12 ||
          (std::abs(cost[s] - cost[best]) <= 1e-12 && swaps(s) < swaps(best)))
        best = s;
    std::vector<unsigned> path(seg.size());
    for (std::size_t t = seg.size(); t-- > 0;) {
      path[t] = best;
      best = back[t][best];
    }
    for (std::size_t t = 0; t < seg.size(); ++t) {
      const std::size_t i = seg[t];
      const unsigned pattern = path[t];
      FrameTrack& ft = report.frames[i];
      ft.why = t > 0 ? "motion" : left ? "front" : cue[0] ? "facing" : "segment start";
      if (pattern != 0) {
        ft.changed = true;
        ++report.changed;
        for (std::size_t k = 0; k < pairs.size(); ++k)
          if (pattern >> k & 1u) ft.swapped.push_back(pairs[k].a + "/" + pairs[k].b);
        apply(results[i], pairs, pattern);
      }
    }
  }
  return report;
}

}  // namespace topopose::sequence
