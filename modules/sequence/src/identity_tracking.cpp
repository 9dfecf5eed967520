#include "topopose/sequence/identity_tracking.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

namespace topopose::sequence {

namespace {

// The front is given for the first frame: its word outweighs any motion.
constexpr double kFrontWeight = 100.0;
// Without other evidence, a segment's first frame keeps its labelling.
constexpr double kStartSwapCost = 1e-9;
// A lifted frame puts each extremity within this (body sizes) of the path
// between its neighbours: the scoring tolerance of FORMATS.md section 4.
constexpr double kLiftNear = 0.1;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A take moves its parts less than this (body sizes per frame, median):
// real motion at 10 to 30 frames/s 0.03-0.09, independent poses 0.19-0.31
// (docs/ALGORITHMS.md section 7).
constexpr double kTakeMotion = 0.15;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Pair {
  int a, b;  // model part indices
};

// Where each model part is in one labelling of a frame (by part index).
struct Pose {
  std::vector<Eigen::Vector3d> at;
  std::vector<char> has;

  explicit Pose(std::size_t n = 0) : at(n, Eigen::Vector3d::Zero()), has(n, 0) {}

  Pose swapped(const std::vector<Pair>& pairs, unsigned pattern) const {
    Pose p = *this;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (pattern >> k & 1u) {
        std::swap(p.at[static_cast<std::size_t>(pairs[k].a)],
                  p.at[static_cast<std::size_t>(pairs[k].b)]);
        std::swap(p.has[static_cast<std::size_t>(pairs[k].a)],
                  p.has[static_cast<std::size_t>(pairs[k].b)]);
      }
    return p;
  }
  bool sameAs(const Pose& o) const {
    for (std::size_t i = 0; i < at.size(); ++i)
      if (has[i] != o.has[i] || (has[i] && (at[i] - o.at[i]).norm() > 1e-9)) return false;
    return true;
  }
  // The largest distance between two of its parts.
  double extent() const {
    double e = 0.0;
    for (std::size_t i = 0; i < at.size(); ++i)
      for (std::size_t j = i + 1; j < at.size(); ++j)
        if (has[i] && has[j]) e = std::max(e, (at[i] - at[j]).norm());
    return e;
  }
};

Pose poseOf(const std::vector<LabelledPart>& parts, const ModelTree& model) {
  Pose p(model.parts.size());
  for (const LabelledPart& part : parts) {
    const int m = model.partIndex(part.name);
    if (m < 0) continue;
    p.at[static_cast<std::size_t>(m)] = part.position;
    p.has[static_cast<std::size_t>(m)] = 1;
  }
  return p;
}

// One labelling a frame may report: its parts (without the extremities the
// frame's own labelling could not place) and its extra alignment cost.
struct Candidate {
  int labelling = 0;  // index into FrameResult::labellings (0 also when none)
  double align = 0.0;
  std::vector<LabelledPart> parts;
  Pose pose;
  bool current = false;  // the parts the frame reports now
};

// How a frame's message says the pass reports another of its labellings.
constexpr const char* kReportsNote = "; the sequence pass reports labelling ";

// The frame's candidates, the labelling it reports now first.
std::vector<Candidate> candidates(const FrameResult& r, const ModelTree& model, bool others) {
  const Pose now = poseOf(r.parts, model);
  std::vector<Candidate> out;
  // Whether the reported parts' labelling is known (from an earlier pass,
  // or as the first labelling they are).
  bool named = r.track.has_value();
  if (!r.parts.empty()) out.push_back({r.track ? r.track->labelling : 0, 0.0, r.parts, now, true});
  if (r.labellings.empty()) return out;
  const double own = r.labellings.front().distance;
  const std::size_t n = others || r.parts.empty() ? r.labellings.size() : 1;
  for (std::size_t k = 0; k < n; ++k) {
    Candidate c{static_cast<int>(k), r.labellings[k].distance - own, {}, Pose(), false};
    for (const LabelledPart& p : r.labellings[k].parts)
      if (std::find(r.missing.begin(), r.missing.end(), p.name) == r.missing.end())
        c.parts.push_back(p);
    if (c.parts.empty()) continue;
    c.pose = poseOf(c.parts, model);
    bool seen = false;
    for (Candidate& o : out)
      if (o.pose.sameAs(c.pose)) {
        // The reported parts are this labelling: it says which it is.
        if (&o == &out.front() && !r.parts.empty() && !named) {
          o.labelling = c.labelling;
          named = true;
        }
        if (!o.current) o.align = std::min(o.align, c.align);
        seen = true;
      }
    if (!seen) out.push_back(std::move(c));
  }
  // What the reported parts cost: their labelling's (a pass over its own
  // output weighs the frame's labellings as the first pass did).
  if (!r.parts.empty()) {
    const auto k = static_cast<std::size_t>(out.front().labelling);
    out.front().align = k < r.labellings.size() ? r.labellings[k].distance - own : 0.0;
  }
  return out;
}

// Where each part was last seen on the best path into a state, and how fast
// it moved there: a part a frame does not label keeps its place, so that
// naming a part the last frame missed is not free (a partial frame with one
// hand would otherwise give that hand either name at no cost).
struct Trail {
  Pose last;
  std::vector<Eigen::Vector3d> velocity;  // per frame number
  std::vector<int> seen;                  // frame number

  explicit Trail(std::size_t n = 0)
      : last(n), velocity(n, Eigen::Vector3d::Zero()), seen(n, 0) {}

  // `from` followed by the pose `here` of frame `frame`.
  void extend(const Trail& from, const Pose& here, int frame) {
    *this = from;
    for (std::size_t i = 0; i < here.at.size(); ++i) {
      if (!here.has[i]) continue;
      if (from.last.has[i])
        velocity[i] = (here.at[i] - from.last.at[i]) / static_cast<double>(frame - from.seen[i]);
      last.at[i] = here.at[i];
      last.has[i] = 1;
      seen[i] = frame;
    }
  }
  // Each part's distance from where it should be at `frame` (its last place
  // plus `share` of its last velocity times the frames since), per frame
  // number since.
  double motion(const Pose& here, int frame, double share) const {
    double d = 0.0;
    for (std::size_t i = 0; i < here.at.size(); ++i) {
      if (!here.has[i] || !last.has[i]) continue;
      const double gap = static_cast<double>(frame - seen[i]);
      d += (here.at[i] - (last.at[i] + share * gap * velocity[i])).norm() / gap;
    }
    return d;
  }
};

std::string renamed(const std::string& name, const ModelTree& model,
                    const std::vector<Pair>& pairs, unsigned pattern) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(pattern >> k & 1u)) continue;
    const std::string& a = model.parts[static_cast<std::size_t>(pairs[k].a)];
    const std::string& b = model.parts[static_cast<std::size_t>(pairs[k].b)];
    if (name == a) return b;
    if (name == b) return a;
  }
  return name;
}

void rename(FrameResult& r, const ModelTree& model, const std::vector<Pair>& pairs,
            unsigned pattern) {
  for (LabelledPart& p : r.parts) p.name = renamed(p.name, model, pairs, pattern);
  for (std::string& m : r.missing) m = renamed(m, model, pairs, pattern);
  for (Labelling& l : r.labellings)
    for (LabelledPart& p : l.parts) p.name = renamed(p.name, model, pairs, pattern);
}

// The frame now reports candidate c: its parts, with the confidence of the
// part they replace where it held the same vertex.
void reportCandidate(FrameResult& r, const Candidate& c, const ModelTree& model) {
  std::vector<LabelledPart> parts = c.parts;
  const auto deg = model.degrees();
  std::optional<double> frame;
  bool every = true;
  for (LabelledPart& p : parts) {
    p.confidence.reset();
    for (const LabelledPart& o : r.parts)
      if (o.vertex == p.vertex && o.vertex >= 0) p.confidence = o.confidence;
    const int m = model.partIndex(p.name);
    if (m < 0 || deg[static_cast<std::size_t>(m)] != 1) continue;
    if (!p.confidence) every = false;
    else frame = frame ? std::min(*frame, *p.confidence) : *p.confidence;
  }
  r.parts = std::move(parts);
  r.confidence = every ? frame : std::nullopt;
  if (c.labelling < static_cast<int>(r.labellings.size()))
    r.distance = r.labellings[static_cast<std::size_t>(c.labelling)].distance;
}

// The subject's left in a frame as its facing parts show it: up x the sum
// of their tips' horizontal offsets from the ends of their skeleton limbs.
std::optional<Eigen::Vector3d> facingLeft(const std::vector<LabelledPart>& parts,
                                          const ModelTree& model, const Eigen::Vector3d& up) {
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  for (int f : model.facing)
    for (const LabelledPart& p : parts)
      if (p.name == model.parts[static_cast<std::size_t>(f)]) {
        const Eigen::Vector3d d = p.position - p.skeleton_position;
        forward += d - d.dot(up) * up;
      }
  const Eigen::Vector3d left = up.cross(forward);
  if (!(left.norm() > 1e-9)) return std::nullopt;
  return left.normalized();
}

// How far the pairs `which` of a pose have their left part on the right of
// `left`: the sum of the lateral overlaps (0 when on their sides).
double wrongSide(const Pose& at, const ModelTree& model, const std::vector<Pair>& pairs,
                 unsigned which, const Eigen::Vector3d& left) {
  double cost = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!(which >> k & 1u)) continue;
    const std::string& a = model.parts[static_cast<std::size_t>(pairs[k].a)];
    const std::string& b = model.parts[static_cast<std::size_t>(pairs[k].b)];
    const bool a_left = &leftOf(a, b) == &a;
    const auto l = static_cast<std::size_t>(a_left ? pairs[k].a : pairs[k].b);
    const auto r = static_cast<std::size_t>(a_left ? pairs[k].b : pairs[k].a);
    if (!at.has[l] || !at.has[r]) continue;
    cost += std::max(0.0, -(at.at[l] - at.at[r]).dot(left));
  }
  return cost;
}

int swaps(unsigned s) { return static_cast<int>(std::bitset<32>(s).count()); }

// Where each part lies on the straight path from `a` (frame fa) to `b`
// (frame fb) at frame f, for the parts both hold.
Pose between(const Pose& a, int fa, const Pose& b, int fb, int f) {
  Pose p(a.at.size());
  const double t = static_cast<double>(f - fa) / static_cast<double>(fb - fa);
  for (std::size_t i = 0; i < a.at.size(); ++i)
    if (a.has[i] && b.has[i]) {
      p.at[i] = a.at[i] + t * (b.at[i] - a.at[i]);
      p.has[i] = 1;
    }
  return p;
}

// The sum of the distances of the parts both hold.
double offBy(const Pose& here, const Pose& path) {
  double d = 0.0;
  for (std::size_t i = 0; i < here.at.size(); ++i)
    if (here.has[i] && path.has[i]) d += (here.at[i] - path.at[i]).norm();
  return d;
}

// One pass over a take: its phases, in the order run() calls them.
class Pass {
 public:
  Pass(std::vector<FrameResult>& results, const ModelTree& model, const TrackOptions& options)
      : results_(results), model_(model), options_(options), deg_(model.degrees()),
        up_(options.up.normalized()) {
    for (const auto& g : model.symmetric)
      if (g.size() == 2) pairs_.push_back({g[0], g[1]});
    pairs_.resize(std::min<std::size_t>(pairs_.size(), 8));  // 256 patterns at most
    patterns_ = 1u << pairs_.size();
    // The subject's left, across up, when the front is known.
    if (options.front) {
      const Eigen::Vector3d l = up_.cross(*options.front - options.front->dot(up_) * up_);
      if (l.norm() > 1e-9) left_ = l.normalized();
    }
  }

  TrackReport run() {
    std::stable_sort(results_.begin(), results_.end(),
                     [](const FrameResult& a, const FrameResult& b) { return a.frame < b.frame; });
    forgetLifts();
    report_.frames.resize(results_.size());
    for (std::size_t i = 0; i < results_.size(); ++i) {
      report_.frames[i].frame = results_[i].frame;
      report_.frames[i].why = "no parts";
      if (results_[i].track) report_.frames[i].labelling = results_[i].track->labelling;
    }
    applied_.assign(results_.size(), 0);
    findSegments();
    for (std::size_t g = 0; g < segments_.size(); ++g) chooseLabellings(g);
    if (options_.jump > 0) flagJumps();
    liftAmbiguous();
    settle();
    return report_;
  }

 private:
  // A frame an earlier pass lifted is ambiguous again: lifted or not, anew.
  void forgetLifts() {
    for (FrameResult& r : results_)
      if (r.track && r.track->lifted && !r.labellings.empty()) {
        r.parts.clear();
        r.matched = r.partial = false;
        r.reason = AbortReason::Ambiguous;
        r.message =
            "ambiguous: labellings of nearly the same cost, and the sequence pass did not lift it";
        r.distance = r.labellings.front().distance;
        r.track->labelling = 0;
      }
  }

  // Segments of labelled frames whose gaps are at most max_gap.
  void findSegments() {
    segment_of_.assign(results_.size(), -1);
    int last = std::numeric_limits<int>::min();
    for (std::size_t i = 0; i < results_.size(); ++i) {
      if (results_[i].parts.empty()) continue;
      if (segments_.empty() || results_[i].frame - last > options_.max_gap) segments_.emplace_back();
      segments_.back().push_back(i);
      segment_of_[i] = static_cast<int>(segments_.size()) - 1;
      last = results_[i].frame;
    }
    report_.segments = static_cast<int>(segments_.size());
    body_of_.assign(segments_.size(), 1.0);
    take_of_.assign(segments_.size(), 1);
  }

  // The Viterbi programme over one segment, whose states are (candidate,
  // swap pattern); applies the best path.
  void chooseLabellings(std::size_t g) {
    const auto& seg = segments_[g];
    const bool others = options_.alignment_weight > 0;
    // Candidates of each frame, and their poses under every swap pattern;
    // the frame's own labelling (the matching's), which a pass over its
    // own output sees as the first pass did.
    std::vector<std::vector<Candidate>> cand(seg.size());
    std::vector<std::vector<Pose>> pose(seg.size());
    std::vector<const Candidate*> own(seg.size());
    std::vector<double> extents;
    for (std::size_t t = 0; t < seg.size(); ++t) {
      cand[t] = candidates(results_[seg[t]], model_, others);
      own[t] = &cand[t].front();
      for (const Candidate& c : cand[t])
        if (c.labelling == 0) own[t] = &c;
      extents.push_back(own[t]->pose.extent());
    }
    std::vector<int> frames;
    for (std::size_t i : seg) frames.push_back(results_[i].frame);
    const double body = median(extents) > 1e-9 ? median(extents) : 1.0;
    body_of_[g] = body;
    // Frames that do not move like a take (independent poses, frames far
    // apart in time): the motion says nothing, each frame keeps its own
    // labelling and only the facing cue and the front name its sides.
    const bool take = motionPerFrame(own, frames, body) < kTakeMotion;
    take_of_[g] = take;
    for (std::size_t t = 0; t < seg.size(); ++t) {
      if (!take) {
        const Candidate keep = *own[t];
        cand[t] = {keep};
        own[t] = &cand[t].front();
      }
      for (const Candidate& c : cand[t])
        for (unsigned s = 0; s < patterns_; ++s) pose[t].push_back(c.pose.swapped(pairs_, s));
    }
    // At the first frame where a pair is labelled whole, the front names it
    // (heavy: the front is given for it); in every frame, the facing cue
    // from the frame's own labelling's feet.
    std::vector<unsigned> front_pairs(seg.size(), 0);
    if (left_)
      for (std::size_t k = 0; k < pairs_.size(); ++k)
        for (std::size_t t = 0; t < seg.size(); ++t) {
          const Pose& p = own[t]->pose;
          if (p.has[static_cast<std::size_t>(pairs_[k].a)] &&
              p.has[static_cast<std::size_t>(pairs_[k].b)]) {
            front_pairs[t] |= 1u << k;
            break;
          }
        }
    std::vector<std::optional<Eigen::Vector3d>> cue(seg.size());
    if (options_.facing_weight > 0 && !model_.facing.empty())
      for (std::size_t t = 0; t < seg.size(); ++t) cue[t] = facingLeft(own[t]->parts, model_, up_);
    const auto path = bestPath(pose, frames, take ? body : kInf, [&](std::size_t t, std::size_t state) {
      const Pose& here = pose[t][state];
      double u = options_.alignment_weight * cand[t][state / patterns_].align;
      if (front_pairs[t])
        u += kFrontWeight * wrongSide(here, model_, pairs_, front_pairs[t], *left_) / body;
      if (cue[t])
        u += options_.facing_weight * wrongSide(here, model_, pairs_, patterns_ - 1, *cue[t]) / body;
      return u;
    });
    for (std::size_t t = 0; t < seg.size(); ++t) {
      const std::size_t i = seg[t];
      const std::size_t c = path[t] / patterns_;
      const unsigned pattern = static_cast<unsigned>(path[t] % patterns_);
      FrameTrack& ft = report_.frames[i];
      ft.why = !take ? (front_pairs[t] ? "front" : cue[t] ? "facing" : "independent")
               : t > 0 ? "motion"
               : left_ ? "front"
               : cue[0] ? "facing"
                        : "segment start";
      ft.labelling = cand[t][c].labelling;
      if (!cand[t][c].current) {
        reportCandidate(results_[i], cand[t][c], model_);
        // The message says which labelling the frame reports when it is not
        // its own (an earlier pass's note replaced).
        std::string& message = results_[i].message;
        const std::size_t earlier = message.find(kReportsNote);
        if (earlier != std::string::npos) message.erase(earlier);
        if (cand[t][c].labelling != 0) {
          std::ostringstream note;
          note.precision(4);
          note << kReportsNote << cand[t][c].labelling << " (distance "
               << results_[i].distance.value_or(0.0) << ")";
          message += note.str();
        }
      }
      if (pattern != 0) rename(results_[i], model_, pairs_, pattern);
      applied_[i] = pattern;
    }
  }

  // The states of least total cost, one per frame: cost[s] is that of the
  // best path so far ending in state s (unary + motion in body sizes).
  // Without a cue or a front the first frame keeps its own labelling (a
  // swap there costs a hair more). Ties: the lower state, fewer swaps.
  template <class Unary>
  std::vector<std::size_t> bestPath(const std::vector<std::vector<Pose>>& pose,
                                    const std::vector<int>& frames, double body,
                                    const Unary& unary) const {
    const std::size_t parts = model_.parts.size();
    std::vector<std::vector<std::size_t>> back(pose.size());
    std::vector<double> cost(pose[0].size());
    std::vector<Trail> prev(pose[0].size(), Trail(parts));
    for (std::size_t s = 0; s < pose[0].size(); ++s) {
      prev[s].extend(Trail(parts), pose[0][s], frames[0]);
      cost[s] = unary(0, s) + kStartSwapCost * swaps(static_cast<unsigned>(s % patterns_));
    }
    for (std::size_t t = 1; t < pose.size(); ++t) {
      const std::size_t n = pose[t].size();
      back[t].assign(n, 0);
      std::vector<Trail> cur(n, Trail(parts));
      std::vector<double> next(n, kInf);
      for (std::size_t s = 0; s < n; ++s) {
        const double u = unary(t, s);
        for (std::size_t q = 0; q < cost.size(); ++q) {
          if (cost[q] == kInf) continue;
          const double c =
              cost[q] + prev[q].motion(pose[t][s], frames[t], options_.velocity) / body + u;
          if (c < next[s] - 1e-12) {
            next[s] = c;
            back[t][s] = q;
          }
        }
        if (next[s] < kInf) cur[s].extend(prev[back[t][s]], pose[t][s], frames[t]);
      }
      cost.swap(next);
      prev.swap(cur);
    }
    std::size_t best = 0;
    for (std::size_t s = 1; s < cost.size(); ++s) {
      const unsigned ps = static_cast<unsigned>(s % patterns_);
      const unsigned pb = static_cast<unsigned>(best % patterns_);
      if (cost[s] < cost[best] - 1e-12 ||
          (std::abs(cost[s] - cost[best]) <= 1e-12 && s / patterns_ == best / patterns_ &&
           swaps(ps) < swaps(pb)))
        best = s;
    }
    std::vector<std::size_t> path(pose.size());
    for (std::size_t t = pose.size(); t-- > 0;) {
      path[t] = best;
      best = back[t].empty() ? 0 : back[t][best];
    }
    return path;
  }

  // How far the parts of consecutive frames move, in body sizes per frame
  // number: the median over the pairs of the mean over the parts of each
  // one's distance to the nearer of itself and its pair's other part in
  // the frame before (0 for a single frame).
  double motionPerFrame(const std::vector<const Candidate*>& own, const std::vector<int>& frames,
                        double body) const {
    std::vector<int> partner(model_.parts.size(), -1);
    for (const Pair& p : pairs_) {
      partner[static_cast<std::size_t>(p.a)] = p.b;
      partner[static_cast<std::size_t>(p.b)] = p.a;
    }
    std::vector<double> per_pair;
    for (std::size_t t = 1; t < own.size(); ++t) {
      const Pose &a = own[t - 1]->pose, &b = own[t]->pose;
      double sum = 0.0;
      int n = 0;
      for (std::size_t m = 0; m < b.has.size(); ++m) {
        if (!b.has[m]) continue;
        double d = a.has[m] ? (b.at[m] - a.at[m]).norm() : kInf;
        const int q = partner[m];
        if (q >= 0 && a.has[static_cast<std::size_t>(q)])
          d = std::min(d, (b.at[m] - a.at[static_cast<std::size_t>(q)]).norm());
        if (d == kInf) continue;
        sum += d;
        ++n;
      }
      if (n > 0) per_pair.push_back(sum / n / body / (frames[t] - frames[t - 1]));
    }
    return per_pair.empty() ? 0.0 : median(per_pair);
  }

  // The labelled frames before and after frame i in its segment (or the
  // segment either side of an unlabelled frame, when it is the same one),
  // when the segment is a take.
  std::optional<std::pair<std::size_t, std::size_t>> neighbours(std::size_t i) const {
    std::optional<std::size_t> a, b;
    for (std::size_t j = i; j-- > 0;)
      if (!results_[j].parts.empty()) {
        a = j;
        break;
      }
    for (std::size_t j = i + 1; j < results_.size(); ++j)
      if (!results_[j].parts.empty()) {
        b = j;
        break;
      }
    if (!a || !b || segment_of_[*a] < 0 || segment_of_[*a] != segment_of_[*b]) return std::nullopt;
    if (segment_of_[i] >= 0 && segment_of_[i] != segment_of_[*a]) return std::nullopt;
    // Between independent poses there is no path to be near.
    if (!take_of_[static_cast<std::size_t>(segment_of_[*a])]) return std::nullopt;
    return std::make_pair(*a, *b);
  }

  // Where the parts lie at frame i on the straight path between the
  // labelled frames either side.
  Pose pathAt(std::size_t i, const std::pair<std::size_t, std::size_t>& nb) const {
    return between(poseOf(results_[nb.first].parts, model_), results_[nb.first].frame,
                   poseOf(results_[nb.second].parts, model_), results_[nb.second].frame,
                   results_[i].frame);
  }

  // The extremities of `p` farther than `reach` from `path`.
  std::vector<std::string> offPath(const Pose& p, const Pose& path, double reach) const {
    std::vector<std::string> off;
    for (std::size_t m = 0; m < p.has.size(); ++m)
      if (deg_[m] == 1 && p.has[m] && path.has[m] && (p.at[m] - path.at[m]).norm() > reach)
        off.push_back(model_.parts[m]);
    return off;
  }

  // Jumps: an extremity far from the straight path between the frames
  // either side of it.
  void flagJumps() {
    for (std::size_t i = 0; i < results_.size(); ++i) {
      if (results_[i].parts.empty()) continue;
      if (const auto nb = neighbours(i))
        report_.frames[i].jumps =
            offPath(poseOf(results_[i].parts, model_), pathAt(i, *nb),
                    options_.jump * body_of_[static_cast<std::size_t>(segment_of_[i])]);
    }
  }

  // Ambiguous frames: lifted when one labelling lies clearly nearest the
  // path between the labelled frames either side, every extremity near it.
  void liftAmbiguous() {
    for (std::size_t i = 0; i < results_.size(); ++i) {
      FrameResult& r = results_[i];
      if (!r.parts.empty() || r.reason != AbortReason::Ambiguous || r.labellings.empty()) continue;
      FrameTrack& ft = report_.frames[i];
      ft.why = "ambiguous";
      const auto nb = neighbours(i);
      if (!nb || !(options_.lift_margin > 0)) continue;
      const Pose path = pathAt(i, *nb);
      const double body = body_of_[static_cast<std::size_t>(segment_of_[nb->first])];
      const std::vector<Candidate> cand = candidates(r, model_, true);
      std::size_t best_c = 0;
      unsigned best_s = 0;
      double best = kInf, second = kInf;
      std::vector<double> of(cand.size(), kInf);  // each candidate's best
      for (std::size_t c = 0; c < cand.size(); ++c)
        for (unsigned s = 0; s < patterns_; ++s) {
          const double v = options_.alignment_weight * cand[c].align +
                           offBy(cand[c].pose.swapped(pairs_, s), path) / body;
          of[c] = std::min(of[c], v);
          if (v < best - 1e-12) {
            best = v;
            best_c = c;
            best_s = s;
          }
        }
      for (std::size_t c = 0; c < cand.size(); ++c)
        if (c != best_c) second = std::min(second, of[c]);
      if (!offPath(cand[best_c].pose.swapped(pairs_, best_s), path, kLiftNear * body).empty() ||
          !(second - best >= options_.lift_margin))
        continue;
      reportCandidate(r, cand[best_c], model_);
      r.reason = AbortReason::None;
      r.matched = r.missing.empty();
      r.partial = !r.matched;
      std::string names;
      for (const std::string& m : r.missing) names += (names.empty() ? "" : ", ") + m;
      r.message = std::string(r.matched ? "matched" : "partial: " + names + " not found") +
                  ": labelled by the sequence pass (ambiguous alone; labelling " +
                  std::to_string(cand[best_c].labelling) + " lies nearest the path from frame " +
                  std::to_string(results_[nb->first].frame) + " to frame " +
                  std::to_string(results_[nb->second].frame) + ")";
      if (best_s != 0) rename(r, model_, pairs_, best_s);
      applied_[i] = best_s;
      ft.labelling = cand[best_c].labelling;
      ft.lifted = true;
    }
  }

  std::string pairName(std::size_t k) const {
    return model_.parts[static_cast<std::size_t>(pairs_[k].a)] + "/" +
           model_.parts[static_cast<std::size_t>(pairs_[k].b)];
  }

  // What each frame now is against the matching's own output: an earlier
  // pass's swaps composed with this one's (so that a pass over its own
  // output changes nothing); the counts; every result's `track`.
  void settle() {
    for (std::size_t i = 0; i < results_.size(); ++i) {
      FrameTrack& ft = report_.frames[i];
      unsigned was = 0;
      if (const auto& old = results_[i].track)
        for (std::size_t k = 0; k < pairs_.size(); ++k)
          if (std::find(old->swapped.begin(), old->swapped.end(), pairName(k)) != old->swapped.end())
            was |= 1u << k;
      const unsigned now = was ^ applied_[i];
      for (std::size_t k = 0; k < pairs_.size(); ++k)
        if (now >> k & 1u) ft.swapped.push_back(pairName(k));
      if (ft.lifted) ft.why = "lifted";
      ft.changed = now != 0 || ft.labelling != 0 || ft.lifted;
      report_.changed += ft.changed;
      report_.relabelled += ft.labelling != 0;
      report_.lifted += ft.lifted;
      report_.jumps += !ft.jumps.empty();
      results_[i].track = ft;
    }
  }

  std::vector<FrameResult>& results_;
  const ModelTree& model_;
  const TrackOptions& options_;
  std::vector<int> deg_;
  Eigen::Vector3d up_;
  std::vector<Pair> pairs_;
  unsigned patterns_ = 1;
  std::optional<Eigen::Vector3d> left_;
  TrackReport report_;
  std::vector<std::vector<std::size_t>> segments_;
  std::vector<int> segment_of_;   // per result: its segment, -1 without parts
  std::vector<double> body_of_;   // per segment: the body size
  std::vector<char> take_of_;     // per segment: it moves like a take
  std::vector<unsigned> applied_;  // per result: the swaps this pass made
};

}  // namespace

const std::string& leftOf(const std::string& a, const std::string& b) {
  if (!a.empty() && !b.empty() && a.back() == 'r' && b.back() == 'l') return b;
  return a;
}

TrackReport trackIdentities(std::vector<FrameResult>& results, const ModelTree& model,
                            const TrackOptions& options) {
  return Pass(results, model, options).run();
}

}  // namespace topopose::sequence
