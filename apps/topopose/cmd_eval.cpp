// topopose eval: score a run's results against ground truth (FORMATS.md 4).
#include "batch.h"
#include "cli_util.h"
#include "command.h"
#include "model_spec.h"
#include "run_job.h"

#include "topopose/common/error.h"
#include "topopose/evaluation/evaluation.h"
#include "topopose/io/result_io.h"
#include "topopose/io/truth_io.h"

#include "topopose/io/model_io.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace topopose::app {

using evaluation::EvalOptions;
using evaluation::EvalReport;
using evaluation::ScoringSpec;
using evaluation::evaluate;
using evaluation::reportToJson;
using evaluation::reportToText;
using evaluation::scoringSpec;


namespace {

// A result as it would be at a lower threshold: the alignment distance does
// not depend on the threshold, so one run at an unbounded threshold serves
// every threshold of a sweep.
std::vector<FrameResult> atThreshold(std::vector<FrameResult> results, double threshold) {
  for (FrameResult& r : results) {
    r.threshold = threshold;
    if (r.matched && r.distance && *r.distance > threshold)
      r.abort(AbortReason::DistanceAboveThreshold, "distance above threshold");
  }
  return results;
}

// The model the results were made with: the one named in them (one name
// only), or --model, which may differ (a note says so). A name that is not
// built in needs its file.
std::string resultsModel(const std::vector<FrameResult>& results, const std::string& dir,
                         const std::string& given) {
  std::set<std::string> names;
  for (const auto& r : results)
    if (!r.model.empty()) names.insert(r.model);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + ("\"" + n + "\"");
  if (!given.empty()) {
    const std::string name = loadModel(given).name;
    if (!names.empty() && !names.count(name))
      std::cerr << "eval: note: scoring results of model " << list << " with model \"" << name
                << "\" (--model " << given << ")\n";
    return given;
  }
  if (names.empty()) throw InputError(dir + ": the results name no model: give --model");
  if (names.size() > 1)
    throw InputError(dir + ": the results were made with several models (" + list +
                     "): give --model to score them with one");
  const std::string& name = *names.begin();
  const auto& builtin = io::builtinModelNames();
  if (std::find(builtin.begin(), builtin.end(), name) == builtin.end())
    throw InputError(dir + ": the results were made with model \"" + name +
                     "\", which is not built in: give --model with the file `run` was given");
  return name;
}

// Truth and model must share an extremity, or nothing can be scored.
void checkScorable(const std::map<int, io::Truth>& truth, const ScoringSpec& spec,
                   const std::string& model, const std::string& truth_dir) {
  std::set<std::string> parts;
  for (const auto& [f, t] : truth)
    for (const auto& [name, pos] : t.parts) parts.insert(name);
  for (const auto& p : parts)
    if (spec.extremities.count(p)) return;
  auto join = [](const std::set<std::string>& s) {
    std::string out;
    for (const auto& x : s) out += (out.empty() ? "" : ", ") + x;
    return out.empty() ? std::string("none") : out;
  };
  throw InputError(truth_dir + ": the truth and the model \"" + model +
                   "\" share no extremity, so nothing can be scored (truth parts: " + join(parts) +
                   "; the model's extremities: " + join(spec.extremities) + ")");
}

struct SweepOptions {
  PipelineInput input;
  std::vector<std::string> clouds;
  std::vector<int> grids = {40, 100};
  std::vector<double> thresholds = {0.4, 2.0};
  int threads = 0;
  bool force = false;  // recompute the results a sweep folder already holds
};

// The paper's Table 1: matching rate and false positives per grid size and threshold.
nlohmann::ordered_json runSweep(const SweepOptions& sw, const std::string& model,
                                const std::string& out_dir, const std::map<int, io::Truth>& truth,
                                const EvalOptions& eval_options, std::ostream& table) {
  const ScoringSpec spec = scoringSpec(loadModel(model));
  checkScorable(truth, spec, model, "--truth");
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  char line[160];
  std::snprintf(line, sizeof line, "%-8s", "grid");
  table << line;
  for (double t : sw.thresholds) {
    std::snprintf(line, sizeof line, " | T=%-5g matched     FP", t);
    table << line;
  }
  table << "\n";
  for (int grid : sw.grids) {
    PipelineOptions po;
    po.model = model;
    po.grid = grid;
    po.threshold = 1e9;
    BatchOptions bo;
    bo.out_dir = (fs::path(out_dir) / "sweep" / ("grid" + std::to_string(grid))).string();
    bo.threads = sw.threads;
    bo.force = sw.force;
    bo.quiet = true;
    std::cerr << "sweep: grid " << grid << " -> " << bo.out_dir << "\n";
    runJob(sw.input, po, bo);
    const std::vector<FrameResult> results = readResults(bo.out_dir);
    std::snprintf(line, sizeof line, "%-8d", grid);
    table << line;
    for (double t : sw.thresholds) {
      const EvalReport rep = evaluate(atThreshold(results, t), truth, spec, eval_options);
      std::snprintf(line, sizeof line, " |   %6.1f%%      %6.1f%%", 100.0 * rep.matchingRate(),
                    100.0 * rep.falsePositiveRate());
      table << line;
      auto e = reportToJson(rep, eval_options);
      e["grid"] = grid;
      e["threshold"] = t;
      j.push_back(e);
    }
    table << "\n";
  }
  return j;
}

TOPOPOSE_COMMAND("eval", "score results against ground truth", [](CLI::App& sub) {
  struct Opts {
    std::string results, truth, model;
    double tolerance = -1.0;
    bool all_parts = false;
    bool sides = false;
    bool sweep = false;
    SweepOptions sw;
    std::string grids = "40,100", thresholds = "0.4,2.0";
  };
  auto o = std::make_shared<Opts>();
  sub.add_option("--results", o->results, "the --out folder of topopose run (holds frames/)")
      ->required();
  sub.add_option("--truth", o->truth, "folder of <frame>.json truth files")->required();
  sub.add_option("--model", o->model,
                 "model the parts belong to (human, hand, quadruped or a .json); default: the "
                 "model named in the results");
  sub.add_option("--tolerance", o->tolerance,
                 "distance in world units (> 0) beyond which a part is out of place; default: "
                 "10% of the largest distance between two truth parts of the frame")
      ->check(CLI::Validator(
          [](std::string& s) {
            try {
              if (std::stod(s) > 0) return std::string();
            } catch (const std::exception&) {
            }
            return "expected a distance > 0, got " + s;
          },
          "DISTANCE > 0"));
  sub.add_flag("--all-parts", o->all_parts,
               "internal parts (neck, pelvis, palm...) decide false positives too");
  sub.add_flag("--sides", o->sides,
               "score each part of a symmetric group against its own truth (hand_l against "
               "the subject's left hand), not the group as a set");
  sub.add_flag("--sweep", o->sweep,
               "run the pipeline at several grids and score several thresholds (Table 1)");
  sub.add_option("--rig", o->sw.input.rig, "--sweep: the multi-view capture");
  sub.add_option("--depth-rig", o->sw.input.depth_rig, "--sweep: the depth capture");
  sub.add_option("--cloud", o->sw.clouds, "--sweep: point cloud frames");
  sub.add_option("--grids", o->grids, "--sweep: grid sizes")->capture_default_str();
  sub.add_option("--thresholds", o->thresholds, "--sweep: thresholds")->capture_default_str();
  sub.add_option("--threads", o->sw.threads, "--sweep: frames in parallel (default: all cores)");
  sub.add_flag("--force", o->sw.force,
               "--sweep: compute again the results RESULTS/sweep already holds (a sweep keeps "
               "those made with its settings and refuses others)");
  return [o]() {
    const std::map<int, io::Truth> truth = io::readTruthDir(o->truth);
    if (o->sweep) {
      if (o->model.empty()) throw InputError("--sweep needs --model");
      for (const std::string& c : o->sw.clouds) o->sw.input.clouds.push_back({c});
      o->sw.grids.clear();
      for (double g : parseNumbers(o->grids, 0, "--grids")) o->sw.grids.push_back(static_cast<int>(g));
      o->sw.thresholds = parseNumbers(o->thresholds, 0, "--thresholds");
      EvalOptions opts;
      if (o->tolerance > 0) opts.tolerance = o->tolerance;
      opts.all_parts = o->all_parts;
      std::ostringstream table;
      auto j = runSweep(o->sw, o->model, o->results, truth, opts, table);
      std::cout << table.str();
      const std::string path = (fs::path(o->results) / "eval.json").string();
      io::writeJsonFile(nlohmann::ordered_json{{"model", o->model}, {"sweep", j}}, path);
      std::cout << "written: " << path << "\n";
      return 0;
    }
    const std::vector<FrameResult> results = readResults(o->results);
    const std::string model_name = resultsModel(results, o->results, o->model);
    const ModelTree model = loadModel(model_name);
    ScoringSpec spec = scoringSpec(model);
    if (o->sides) spec.symmetric.clear();  // each side against its own truth
    checkScorable(truth, spec, model.name, o->truth);
    EvalOptions opts;
    if (o->tolerance > 0) opts.tolerance = o->tolerance;
    opts.all_parts = o->all_parts;
    opts.sides = o->sides;
    const EvalReport report = evaluate(results, truth, spec, opts);
    std::cout << reportToText(report);
    const std::string path = (fs::path(o->results) / "eval.json").string();
    auto j = reportToJson(report, opts);
    j["model"] = model.name;
    io::writeJsonFile(j, path);
    std::cout << "written: " << path << "\n";
    return 0;
  };
});

}  // namespace
}  // namespace topopose::app
