// topopose eval: score a run's results against ground truth (FORMATS.md 4).
#include "batch.h"
#include "command.h"
#include "evaluation.h"
#include "model_spec.h"

#include "topopose/common/error.h"
#include "topopose/io/result_io.h"
#include "topopose/io/truth_io.h"

#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;

namespace topopose::app {

namespace {

TOPOPOSE_COMMAND("eval", "score results against ground truth", [](CLI::App& sub) {
  struct Opts {
    std::string results, truth, model;
    double tolerance = -1.0;
    bool all_parts = false;
  };
  auto o = std::make_shared<Opts>();
  sub.description(
      "Scores the results of `topopose run` against ground truth (FORMATS.md section 4):\n"
      "the matching rate (matched frames / frames), the false positives (matched frames\n"
      "with an extremity - head, hands, feet, fingertips, tail - farther than the\n"
      "tolerance from its truth, or missing), and the error of every part. Parts of a\n"
      "symmetric group (left/right) are compared as a set. Prints a table and writes\n"
      "RESULTS/eval.json.\n\n"
      "Example:\n  topopose eval --results out --truth capture/truth");
  sub.add_option("--results", o->results, "the --out folder of topopose run (holds frames/)")
      ->required();
  sub.add_option("--truth", o->truth, "folder of <frame>.json truth files")->required();
  sub.add_option("--model", o->model,
                 "model the parts belong to (human, hand, quadruped or a .json); default: the "
                 "model named in the results");
  sub.add_option("--tolerance", o->tolerance,
                 "distance in world units beyond which a part is out of place; default: 10% of "
                 "the largest distance between two truth parts of the frame");
  sub.add_flag("--all-parts", o->all_parts,
               "internal parts (neck, pelvis, palm...) decide false positives too");
  return [o]() {
    const std::vector<FrameResult> results = readResults(o->results);
    const std::map<int, io::Truth> truth = io::readTruthDir(o->truth);
    std::string model_name = o->model;
    if (model_name.empty()) {
      for (const auto& r : results)
        if (!r.model.empty()) {
          model_name = r.model;
          break;
        }
      if (model_name.empty())
        throw InputError(o->results + ": the results name no model: give --model");
    }
    EvalOptions opts;
    if (o->tolerance >= 0) opts.tolerance = o->tolerance;
    opts.all_parts = o->all_parts;
    const EvalReport report = evaluate(results, truth, scoringSpec(loadModel(model_name)), opts);
    std::cout << reportToText(report);
    const std::string path = (fs::path(o->results) / "eval.json").string();
    auto j = reportToJson(report, opts);
    j["model"] = model_name;
    io::writeJsonFile(j, path);
    std::cout << "written: " << path << "\n";
    return 0;
  };
});

}  // namespace
}  // namespace topopose::app
