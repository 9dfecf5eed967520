#include "topopose/evaluation/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

namespace topopose::evaluation {

namespace {

const LabelledPart* findPart(const FrameResult& r, const std::string& name) {
  for (const auto& p : r.parts)
    if (p.name == name) return &p;
  return nullptr;
}

// Best assignment within a group: the permutation of the results over the
// truth names that minimises the largest error, then the sum.
void assignGroup(const std::vector<std::string>& group, const FrameResult& result,
                 const io::Truth& truth, std::map<std::string, double>& errors) {
  std::vector<std::string> truth_names, result_names;
  for (const auto& n : group) {
    if (truth.parts.count(n)) truth_names.push_back(n);
    if (findPart(result, n)) result_names.push_back(n);
  }
  if (truth_names.empty() || result_names.empty()) return;
  // Pad the shorter list with "" (no partner) so every permutation is tried.
  const std::size_t n = std::max(truth_names.size(), result_names.size());
  truth_names.resize(n);
  result_names.resize(n);
  std::sort(result_names.begin(), result_names.end());
  double best_max = std::numeric_limits<double>::infinity(), best_sum = best_max;
  std::map<std::string, double> best;
  do {
    std::map<std::string, double> e;
    double mx = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (truth_names[i].empty() || result_names[i].empty()) continue;
      const double d =
          (findPart(result, result_names[i])->position - truth.parts.at(truth_names[i])).norm();
      e[truth_names[i]] = d;
      mx = std::max(mx, d);
      sum += d;
    }
    // Prefer assignments that pair more parts, then smaller errors.
    const bool better = e.size() > best.size() ||
                        (e.size() == best.size() && (mx < best_max - 1e-12 ||
                                                     (std::abs(mx - best_max) <= 1e-12 && sum < best_sum)));
    if (better) {
      best = e;
      best_max = mx;
      best_sum = sum;
    }
  } while (std::next_permutation(result_names.begin(), result_names.end()));
  for (const auto& [k, v] : best) errors[k] = v;
}

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::map<std::string, double> partErrors(const FrameResult& result, const io::Truth& truth,
                                         const ScoringSpec& spec) {
  std::map<std::string, double> errors;
  std::set<std::string> grouped;
  for (const auto& g : spec.symmetric) {
    assignGroup(g, result, truth, errors);
    grouped.insert(g.begin(), g.end());
  }
  for (const auto& [name, pos] : truth.parts) {
    if (grouped.count(name)) continue;
    if (const LabelledPart* p = findPart(result, name)) errors[name] = (p->position - pos).norm();
  }
  return errors;
}

double frameTolerance(const io::Truth& truth, const EvalOptions& options) {
  if (options.tolerance) return *options.tolerance;
  double extent = 0.0;
  for (auto a = truth.parts.begin(); a != truth.parts.end(); ++a)
    for (auto b = std::next(a); b != truth.parts.end(); ++b)
      extent = std::max(extent, (a->second - b->second).norm());
  return 0.1 * extent;
}

EvalReport evaluate(const std::vector<FrameResult>& results, const std::map<int, io::Truth>& truth,
                    const ScoringSpec& spec, const EvalOptions& options) {
  EvalReport report;
  std::map<std::string, std::vector<double>> errors_by_part;
  for (const FrameResult& r : results) {
    ++report.frames;
    if (r.partial) {
      // Counted apart: how many of the extremities it labels are right.
      ++report.partial;
      auto t = truth.find(r.frame);
      if (t == truth.end()) continue;
      const double tol = frameTolerance(t->second, options);
      for (const auto& [name, err] : partErrors(r, t->second, spec)) {
        if (!spec.extremities.count(name)) continue;
        ++report.partial_extremities_labelled;
        if (err <= tol) ++report.partial_extremities_right;
      }
      continue;
    }
    if (!r.matched) {
      report.aborted_by_reason[toString(r.reason)]++;
      continue;
    }
    ++report.matched;
    auto t = truth.find(r.frame);
    if (t == truth.end()) {
      ++report.without_truth;
      continue;
    }
    const double tol = frameTolerance(t->second, options);
    const auto errors = partErrors(r, t->second, spec);
    bool out_of_place = false;
    for (const auto& [name, pos] : t->second.parts) {
      (void)pos;
      const bool decides = spec.extremities.count(name) || options.all_parts;
      PartStats& st = report.parts[name];
      auto e = errors.find(name);
      if (e == errors.end()) {
        ++st.missing;
        if (decides) out_of_place = true;
        continue;
      }
      ++st.frames;
      errors_by_part[name].push_back(e->second);
      if (e->second <= tol) ++st.within_tolerance;
      else if (decides) out_of_place = true;
    }
    if (out_of_place) {
      ++report.false_positives;
      report.false_positive_frames.push_back(r.frame);
    }
  }
  for (auto& [name, v] : errors_by_part) {
    PartStats& st = report.parts[name];
    st.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    st.median = median(v);
    st.max = *std::max_element(v.begin(), v.end());
  }
  return report;
}

nlohmann::ordered_json reportToJson(const EvalReport& r, const EvalOptions& options) {
  nlohmann::ordered_json j;
  j["frames"] = r.frames;
  j["matched"] = r.matched;
  j["matching_rate"] = r.matchingRate();
  j["false_positives"] = r.false_positives;
  j["false_positive_rate"] = r.falsePositiveRate();
  j["false_positive_frames"] = r.false_positive_frames;
  j["matched_without_truth"] = r.without_truth;
  j["partial"] = r.partial;
  j["partial_extremities_labelled"] = r.partial_extremities_labelled;
  j["partial_extremities_right"] = r.partial_extremities_right;
  j["scored"] = r.scored();
  j["right"] = r.scored() - r.false_positives;
  j["tolerance"] = options.tolerance ? nlohmann::ordered_json(*options.tolerance)
                                     : nlohmann::ordered_json(nullptr);
  j["tolerance_rule"] = options.tolerance ? "fixed" : "10% of the truth extent per frame";
  j["all_parts"] = options.all_parts;
  j["sides"] = options.sides;
  nlohmann::ordered_json reasons = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.aborted_by_reason) reasons[k] = v;
  j["aborted_by_reason"] = reasons;
  nlohmann::ordered_json parts = nlohmann::ordered_json::object();
  for (const auto& [name, st] : r.parts)
    parts[name] = {{"frames", st.frames},        {"missing", st.missing},
                   {"mean_error", st.mean},      {"median_error", st.median},
                   {"max_error", st.max},        {"within_tolerance", st.within_tolerance}};
  j["parts"] = parts;
  return j;
}

std::string reportToText(const EvalReport& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line,
                "frames %d, matched %d (%.1f%%), false positives %d (%.1f%% of %d scored)\n",
                r.frames, r.matched, 100.0 * r.matchingRate(), r.false_positives,
                100.0 * r.falsePositiveRate(), r.scored());
  out << line;
  if (r.partial) {
    std::snprintf(line, sizeof line,
                  "  partial %d (%.1f%%): %d of %d labelled extremities within tolerance\n",
                  r.partial, r.frames ? 100.0 * r.partial / r.frames : 0.0,
                  r.partial_extremities_right, r.partial_extremities_labelled);
    out << line;
  }
  for (const auto& [k, v] : r.aborted_by_reason) out << "  aborted, " << k << ": " << v << "\n";
  if (r.without_truth) out << "  matched frames without a truth file (not scored): " << r.without_truth << "\n";
  std::snprintf(line, sizeof line, "%-12s %7s %7s %10s %10s %10s %8s\n", "part", "frames", "missing",
                "mean err", "median", "max", "in tol");
  out << line;
  for (const auto& [name, st] : r.parts) {
    std::snprintf(line, sizeof line, "%-12s %7d %7d %10.4f %10.4f %10.4f %8d\n", name.c_str(),
                  st.frames, st.missing, st.mean, st.median, st.max, st.within_tolerance);
    out << line;
  }
  return out.str();
}

ScoringSpec scoringSpec(const ModelTree& model) {
  ScoringSpec spec;
  const std::vector<int> degree = model.degrees();
  for (std::size_t p = 0; p < model.parts.size(); ++p) {
    if (degree[p] != 1) continue;
    bool infinite = false;
    for (const ModelEdge& e : model.edges)
      if ((e.a == static_cast<int>(p) || e.b == static_cast<int>(p)) && e.infinite) infinite = true;
    if (!infinite) spec.extremities.insert(model.parts[p]);
  }
  for (const auto& group : model.symmetric) {
    std::vector<std::string> names;
    for (int i : group) names.push_back(model.parts[static_cast<std::size_t>(i)]);
    spec.symmetric.push_back(names);
  }
  return spec;
}

}  // namespace topopose::evaluation
