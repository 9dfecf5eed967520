// topopose demo: synthesise, run, evaluate and draw a human and a hand
// capture, on built-in defaults: the first thing a new user runs.
#include "batch.h"
#include "command.h"
#include "model_spec.h"
#include "run_job.h"

#include "topopose/common/voxel_grid.h"
#include "topopose/evaluation/evaluation.h"
#include "topopose/io/result_io.h"
#include "topopose/io/truth_io.h"
#include "topopose/synth/capture.h"

#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;

namespace topopose::app {

using evaluation::EvalOptions;
using evaluation::EvalReport;
using evaluation::evaluate;
using evaluation::reportToJson;
using evaluation::reportToText;
using evaluation::scoringSpec;

namespace {

struct DemoCase {
  std::string name;
  synth::SubjectKind kind;
  std::string model;
  int poses;
};

TOPOPOSE_COMMAND("demo", "synthesise a human and a hand capture, run, evaluate and draw them",
                 [](CLI::App& sub) {
  struct Opts {
    std::string out = "topopose-demo";
    int grid = 64;
    int poses = 4;
    int threads = 0;
    bool no_snapshots = false;
  };
  auto o = std::make_shared<Opts>();
  sub.add_option("--out", o->out, "output folder")->capture_default_str();
  sub.add_option("--grid", o->grid, "voxels along the longest side of the volume")
      ->check(CLI::Range(VoxelGrid::kMinGridSize, VoxelGrid::kMaxGridSize))
      ->capture_default_str();
  sub.add_option("--poses", o->poses, "frames per capture")->capture_default_str();
  sub.add_option("--threads", o->threads, "frames in parallel (default: all cores)");
  sub.add_flag("--no-snapshots", o->no_snapshots, "skip the pictures");
  return [o]() {
    const std::vector<DemoCase> cases = {{"human", synth::SubjectKind::Human, "human", o->poses},
                                         {"hand", synth::SubjectKind::Hand, "hand", o->poses}};
    std::vector<std::string> lines;
    for (const DemoCase& c : cases) {
      const fs::path base = fs::path(o->out) / c.name;
      const std::string capture = (base / "capture").string();
      const std::string results = (base / "results").string();
      std::cerr << "== " << c.name << ": synthesising " << c.poses << " frames into " << capture
                << "\n";
      synth::CaptureOptions so;
      so.kind = c.kind;
      so.poses = c.poses;
      so.cameras = 8;
      so.seed = 1;
      synth::writeCapture(so, capture);

      std::cerr << "== " << c.name << ": running the pipeline (grid " << o->grid << ")\n";
      PipelineInput input;
      input.rig = (fs::path(capture) / "rig.yaml").string();
      PipelineOptions po;
      po.model = c.model;
      po.grid = o->grid;
      po.snapshots = !o->no_snapshots;
      po.track = false;  // independent poses, not a take
      po.out_dir = results;
      BatchOptions bo;
      bo.out_dir = results;
      bo.threads = o->threads;
      bo.force = true;
      runJob(input, po, bo);

      const EvalReport report =
          evaluate(readResults(results), io::readTruthDir((fs::path(capture) / "truth").string()),
                   scoringSpec(loadModel(c.model)), EvalOptions{});
      io::writeJsonFile(reportToJson(report, EvalOptions{}), (fs::path(results) / "eval.json").string());
      std::cout << "\n" << c.name << " (" << c.model << " model):\n" << reportToText(report);
      lines.push_back(c.name + ": capture " + capture + ", results " + results + "/frames" +
                      (po.snapshots ? ", pictures " + results + "/snapshots" : std::string()) +
                      ", scores " + results + "/eval.json");
    }
    std::cout << "\nWhere everything is:\n";
    for (const auto& l : lines) std::cout << "  " << l << "\n";
    return 0;
  };
});

}  // namespace
}  // namespace topopose::app
