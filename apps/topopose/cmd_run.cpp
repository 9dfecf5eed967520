// topopose run: the whole pipeline over every frame of a capture.
#include "batch.h"
#include "cli_util.h"
#include "command.h"
#include "pipeline.h"
#include "run_job.h"
#include "stage_options.h"

#include <filesystem>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace topopose::app {
namespace {

std::vector<std::vector<std::string>> splitCloudFrames(const std::vector<std::string>& args) {
  std::vector<std::vector<std::string>> frames;
  for (const std::string& a : args) {
    std::vector<std::string> files;
    std::stringstream ss(a);
    std::string f;
    while (std::getline(ss, f, ','))
      if (!f.empty()) files.push_back(f);
    if (files.empty()) throw InputError("--cloud: empty file list");
    frames.push_back(files);
  }
  return frames;
}

TOPOPOSE_COMMAND("run", "the whole pipeline over every frame of a capture", [](CLI::App& sub) {
  struct Opts {
    PipelineInput input;
    PipelineOptions pipe;
    std::vector<std::string> clouds;
    std::string frames, up, front, box, shard, on_cycle = "break";
    BatchOptions batch;
  };
  auto o = std::make_shared<Opts>();
  auto* in = sub.add_option_group("input", "exactly one of these");
  in->add_option("--rig", o->input.rig, "multi-view capture: rig.yaml (FORMATS.md section 1)");
  in->add_option("--depth-rig", o->input.depth_rig, "depth capture: depth_rig.yaml (section 2)");
  in->add_option("--cloud", o->clouds,
                 "point cloud frames (.pcd/.ply), one per --cloud; a,b,c merges files into one "
                 "frame; frames are numbered 0, 1, ... in the order given");
  in->require_option(1);
  sub.add_option("--model", o->pipe.model,
                 "model tree: human, hand, quadruped or a model .json file")
      ->required();
  sub.add_option("--out", o->batch.out_dir, "output folder")->required();
  addGridOption(sub, o->pipe.grid);
  sub.add_option("--threshold", o->pipe.threshold,
                 "T_d: frames whose alignment distance exceeds it are aborted (the paper uses "
                 "0.4 and 2.0)")
      ->capture_default_str();
  sub.add_option("--frames", o->frames,
                 "only frames A..B (inclusive, within the capture's), e.g. 0:99");
  sub.add_option("--up", o->up,
                 "world up X,Y,Z (default: the rig's; for clouds, the sensor's up when each frame "
                 "is one organized cloud: -y turned by its VIEWPOINT, as a Kinect's; else "
                 "0,0,1)");
  sub.add_option("--front", o->front,
                 "X,Y,Z: where the subject faces in the first frame (default: the rig's `front`): "
                 "hand_l is then the subject's left, kept through the take by the sequence pass; "
                 "without it _l and _r are the two sides consistently, not which is the "
                 "subject's left");
  addBoxOption(sub, o->box);
  addDropPlanesOption(sub, o->pipe.drop_planes);
  sub.add_option("--threads", o->batch.threads, "frames in parallel (default: all cores)");
  sub.add_flag("--force", o->batch.force, "recompute frames that already have a result");
  sub.add_option("--shard", o->shard, "K/N: only every N-th frame, starting at the K-th (1-based)");
  sub.add_flag("--quiet", o->batch.quiet, "no progress on stderr");
  sub.add_flag("--snapshots", o->pipe.snapshots, "draw OUT/snapshots/<frame>.png (the frames the sequence pass relabels are drawn again at the end, their hull and skeleton computed again unless --save-stages)");
  sub.add_flag("--save-stages", o->pipe.save_stages,
               "write OUT/stages/<frame>/{hull,skeleton}.pcd");
  addClosingOption(sub, o->pipe.closing);
  sub.add_option("--pick", o->pipe.pick,
                 "how the hypotheses' winner is chosen: closing (matched first, then the "
                 "smallest closing, then the lowest distance) or distance (matched first, then "
                 "the lowest distance)")
      ->check(CLI::IsMember({"closing", "distance"}))
      ->capture_default_str();
  o->pipe.matching.addTo(sub);
  sub.add_flag("--no-track", [o](std::int64_t) { o->pipe.track = false; },
               "keep each frame's own left/right labelling (no sequence pass at the end; "
               "see topopose track --help)");
  addPersistenceOption(sub, o->pipe.persistence);
  addBumpFactorOption(sub, o->pipe.bump_factor);
  sub.add_option("--end-slenderness", o->pipe.end_slenderness,
                 "the stub check: an extremity is reported only where the tree without its "
                 "stubby end branches (skeleton length below S times their mean radius: knobs "
                 "and ridges of the hull) puts it too, else it is missing and the frame "
                 "partial. Default: the model's end_slenderness (the built-in hand: 5; the "
                 "others: 0, off, since a head is as stubby as a knob); 0 turns it off "
                 "(docs/ALGORITHMS.md section 5)")
      ->check(CLI::Range(0.0, 100.0));
  sub.add_option("--check-grid", o->pipe.check_grid,
                 "label each frame again on a hull of this grid and report an extremity only "
                 "where both grids put it (within 15% of the extremities' extent): a label that "
                 "depends on the resolution is reported missing (0: off, the default; "
                 "docs/ALGORITHMS.md section 7)");
  addOnCycleOption(sub, o->on_cycle);
  sub.add_option("--chirality", o->pipe.chirality, "left|right: which hand the capture shows")
      ->check(CLI::IsMember({"left", "right"}));
  addThicknessOption(sub, o->pipe.thickness);
  return [o]() {
    o->input.clouds = splitCloudFrames(o->clouds);
    if (!o->up.empty()) o->pipe.up = parseVec3(o->up, "--up");
    if (!o->front.empty()) o->pipe.front = parseVec3(o->front, "--front");
    if (!o->box.empty()) {
      const auto b = parseNumbers(o->box, 6, "--box");
      o->pipe.box = std::make_pair(Eigen::Vector3d(b[0], b[1], b[2]), Eigen::Vector3d(b[3], b[4], b[5]));
    }
    o->pipe.abort_on_cycle = o->on_cycle == "abort";
    o->pipe.out_dir = o->batch.out_dir;
    if (!o->shard.empty()) std::tie(o->batch.shard_index, o->batch.shard_count) = parseShard(o->shard);
    const BatchReport rep = runJob(o->input, o->pipe, o->batch, o->frames);
    if (!o->batch.quiet) {
      std::cerr << rep.done << " frame(s) computed (" << rep.matched << " matched, "
                << rep.partial << " partial, " << rep.done - rep.matched - rep.partial
                << " aborted), "
                << rep.skipped << " skipped; results in "
                << (fs::path(o->batch.out_dir) / "frames").string() << ", summary in "
                << (fs::path(o->batch.out_dir) / "summary.json").string() << "\n";
    }
    // Said even with --quiet: a scheduler's log must tell a stopped job from
    // a finished one.
    if (rep.interrupted) std::cerr << "topopose run: " << stoppedMessage(rep) << "\n";
    return exitStatus(rep);
  };
});

}  // namespace
}  // namespace topopose::app
