// topopose track: the sequence pass over a run's folder (after shards, or
// again with other settings).
#include "cli_util.h"
#include "command.h"
#include "track_job.h"

#include <iostream>
#include <memory>

namespace topopose::app {

namespace {

std::function<int()> setup(CLI::App& sub) {
  struct Options {
    std::string out, model, front;
    int max_gap = 5;
    double facing_weight = sequence::TrackOptions{}.facing_weight;
  };
  auto o = std::make_shared<Options>();
  sub.description(
      "Keeps left and right through a take. Shape cannot tell a subject's left hand from\n"
      "its right, so each frame labels the two sides of every symmetric pair (hand_l /\n"
      "hand_r, foot_l / foot_r) arbitrarily; this pass chooses per frame which pairs to\n"
      "swap so that the parts move least between consecutive frames (a dynamic programme\n"
      "over the frames, docs/ALGORITHMS.md section 7), rewrites the frames it changed and\n"
      "writes OUT/track.json (what changed, per frame). The sides are named by the\n"
      "model's `facing` parts, a person's feet: their toes point where the subject faces,\n"
      "so in every frame they tell its left (up x forward), and a labelling pays\n"
      "--facing-weight times how far a pair's left part lies on the right. When the\n"
      "subject's front is known (`front` in rig.yaml, run --front, or --front here),\n"
      "each pair is also named so that `_l` is the subject's left (up x front) at the\n"
      "start of each segment. With neither (a hand, a quadruped without a front), the\n"
      "first frame keeps its labelling: `_l` is then one side consistently through the\n"
      "take, not necessarily the subject's left. Aborted frames are bridged up to\n"
      "--max-gap frame numbers; a longer gap\n"
      "starts again. An unsharded `topopose run` does this at its end; after shards, run\n"
      "it once all are done.\n\n"
      "Examples:\n  topopose track out\n  topopose track out --front 0,-1,0");
  sub.add_option("OUT", o->out, "the --out folder of topopose run")->required();
  sub.add_option("--model", o->model, "model of the results (default: the one they name)");
  sub.add_option("--max-gap", o->max_gap, "frame numbers between labelled frames still bridged")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  sub.add_option("--front", o->front,
                 "X,Y,Z: where the subject faces at the start (default: the front the results "
                 "record, from the rig or run --front)");
  sub.add_option("--facing-weight", o->facing_weight,
                 "weight of the facing cue (the model's `facing` parts, a person's feet, "
                 "point where the subject faces): per frame, how far across a pair's left "
                 "part lies on the subject's right costs this times the distance; 0: off")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  return [o]() {
    std::optional<Eigen::Vector3d> front;
    if (!o->front.empty()) front = parseVec3(o->front, "--front");
    const TrackSummary s = trackRun(o->out, o->model, o->max_gap, front, o->facing_weight);
    std::cout << s.frames << " frame(s), " << s.changed << " relabelled (left/right kept), "
              << s.segments << " segment(s); " << o->out << "/track.json\n";
    return 0;
  };
}

TOPOPOSE_COMMAND("track", "keep left and right through a take (the sequence pass)", setup);

}  // namespace
}  // namespace topopose::app
