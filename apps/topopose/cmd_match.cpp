// topopose match: stage 4, align a data tree with a model tree and label its
// parts (FORMATS.md sections 3, 5 and 6), as the one hypothesis of a
// matching::HypothesisSelection: what `run` does with the tree it picked.
#include "command.h"

#include "cli_util.h"
#include "matching_options.h"
#include "topopose/common/error.h"
#include "topopose/io/model_io.h"
#include "topopose/io/result_io.h"
#include "topopose/io/tree_io.h"
#include "topopose/matching/hypothesis_selection.h"

#include <chrono>
#include <iostream>
#include <memory>

namespace {

struct Options {
  std::string model, tree, out, up = "0,0,1", chirality;
  double threshold = 2.0, tolerance = 0.3;
  int frame = 0;
  int max_vertices = 40, max_degree = 6;
  bool no_coordinate = false, no_between = false, keep_best = false;
  topopose::app::MatchingChoices choices;  // the options run has too
};

std::function<int()> setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--model", o->model,
                 "human | hand | quadruped (built-in) or a model .json file (FORMATS.md 5)")
      ->required();
  sub.add_option("--tree", o->tree, "data tree JSON (a bare tree or a result with \"tree\")")
      ->required()
      ->check(CLI::ExistingFile);
  sub.add_option("--threshold", o->threshold, "T_d, maximal normalised distance (default 2.0)");
  sub.add_option("--up", o->up,
                 "X,Y,Z world up direction for coordinate constraints (default 0,0,1)");
  sub.add_option("--chirality", o->chirality,
                 "left | right: which hand the capture shows (default: the model's; hand: right)")
      ->check(CLI::IsMember({"left", "right"}));
  sub.add_option("--between-tolerance", o->tolerance,
                 "extra distance a constrained labelling may cost over the optimum (default 0.3)");
  sub.add_flag("--no-coordinate-constraints", o->no_coordinate,
               "ignore the model's coordinate constraints");
  sub.add_flag("--no-between", o->no_between, "ignore between constraints and chirality");
  sub.add_flag("--keep-best", o->keep_best,
               "when no labelling satisfies the between constraints, keep the optimum");
  sub.add_option("--max-tree-vertices", o->max_vertices,
                 "refuse larger data trees (tree_too_large; default 40; time grows as its square)");
  sub.add_option("--max-tree-degree", o->max_degree,
                 "refuse data trees with a vertex of higher degree (default 6, at most 8)");
  o->choices.addTo(sub);
  sub.add_option("--frame", o->frame, "frame number written in the result (default 0)");
  sub.add_option("--out", o->out, "result JSON to write")->required();
  sub.footer(
      "Examples:\n"
      "  topopose match --model human --tree tree.json --out result.json\n"
      "  topopose match --model hand --chirality left --up 0,-1,0 --tree t.json --out r.json\n"
      "  topopose match --model my_model.json --tree t.json --threshold 0.4 --out r.json");
  return std::function<int()>([o] {
    using topopose::InputError;
    const auto t0 = std::chrono::steady_clock::now();
    const topopose::ModelTree model =
        topopose::io::readModel(o->model, topopose::io::modelSearchDirs(TOPOPOSE_DATA_DIR));
    const topopose::SkeletonTree tree = topopose::io::readTree(o->tree);
    topopose::matching::MatchingParameters p = o->choices.resolve();
    if (!(o->threshold >= 0))
      throw InputError("--threshold: expected a number >= 0, got " + std::to_string(o->threshold));
    if (!(o->tolerance >= 0)) throw InputError("--between-tolerance: expected a number >= 0");
    p.threshold = o->threshold;
    p.up = topopose::app::parseVec3(o->up, "--up");
    if (p.up.norm() == 0) throw InputError("--up: a zero vector is not a direction");
    p.up.normalize();
    if (!o->chirality.empty()) p.chirality = *topopose::chiralityFromString(o->chirality);
    p.coordinate_constraints = !o->no_coordinate;
    p.between_constraints = !o->no_between;
    p.keep_best_when_unsatisfiable = o->keep_best;
    p.between_tolerance = o->tolerance;
    if (o->max_vertices < 1) throw InputError("--max-tree-vertices: expected a number >= 1");
    if (o->max_degree < 1 || o->max_degree > 8)
      throw InputError("--max-tree-degree: expected a number in 1..8, got " +
                       std::to_string(o->max_degree));
    p.limits.max_data_vertices = o->max_vertices;
    p.limits.max_data_degree = o->max_degree;
    // The tree as the one hypothesis of the frame: the alignment and the
    // checks the winner of `topopose run` gets (FramePipeline::processTree).
    topopose::FrameResult frame;
    frame.frame = o->frame;
    topopose::matching::HypothesisSelection selection(model, p, topopose::matching::Pick::Closing,
                                                      frame);
    selection.addTrees({tree}, {}, {"tree"});
    topopose::FrameResult result = selection.report();
    result.timings_ms["matching"] = selection.matchingMs();
    result.timings_ms["total"] = std::chrono::duration<double, std::milli>(
                                     std::chrono::steady_clock::now() - t0)
                                     .count();
    topopose::io::writeResult(result, o->out);
    if (result.matched) {
      std::cout << "matched " << result.parts.size() << " parts of model \"" << model.name
                << "\" (distance " << *result.distance << "): " << o->out << "\n";
    } else {
      std::cout << result.status() << " (" << topopose::toString(result.reason)
                << "): " << result.message << ": " << o->out << "\n";
    }
    return 0;
  });
}

}  // namespace

TOPOPOSE_COMMAND("match", "stage 4: align a data tree with a model tree and label its parts",
                 setup);
