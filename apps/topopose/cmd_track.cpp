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
    int max_gap = sequence::TrackOptions{}.max_gap;
    double facing_weight = sequence::TrackOptions{}.facing_weight;
    double velocity = sequence::TrackOptions{}.velocity;
  };
  auto o = std::make_shared<Options>();
  sub.description(
      "Keeps left and right through a take. Shape cannot tell a subject's left hand from\n"
      "its right, so each frame labels the two sides of every symmetric pair (hand_l /\n"
      "hand_r, foot_l / foot_r) arbitrarily; this pass chooses per frame which pairs to\n"
      "swap so that the parts move most smoothly (a dynamic programme over the frames,\n"
      "docs/ALGORITHMS.md section 7: the motion cost is each part's distance from its\n"
      "last place plus --velocity times its last velocity), rewrites the frames it\n"
      "changed and writes OUT/track.json (what changed, per frame).\n"
      "The sides are named by the model's `facing` parts, a person's feet: the toes\n"
      "point where the subject faces, so in every frame they tell its left (up x\n"
      "forward), and a labelling pays --facing-weight times how far a pair's left part\n"
      "lies on that left's other side. When the subject's front is known (`front` in\n"
      "rig.yaml, run --front, or --front here), each pair is also named so that `_l` is\n"
      "the subject's left (up x front) at the start of each segment. With neither (a\n"
      "hand, or a quadruped without a front), the first frame keeps its labelling: `_l`\n"
      "is then one side consistently through the take, not necessarily the subject's\n"
      "left. Aborted frames are bridged up to --max-gap frame numbers; a longer gap\n"
      "starts again. An unsharded `topopose run` does this at its end; after shards, run\n"
      "it once all are done.\n\n"
      "Examples:\n  topopose track out\n  topopose track out --front 0,-1,0\n"
      "  topopose track out --front none --velocity 0");
  sub.add_option("OUT", o->out, "the --out folder of topopose run")->required();
  sub.add_option("--model", o->model, "model of the results (default: the one they name)");
  sub.add_option("--max-gap", o->max_gap, "frame numbers between labelled frames still bridged")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  sub.add_option("--front", o->front,
                 "X,Y,Z: where the subject faces at the start, or none to ignore the front the "
                 "results record (default: that front, from the rig or run --front)");
  sub.add_option("--facing-weight", o->facing_weight,
                 "weight of the facing cue (the model's `facing` parts, a person's feet, "
                 "point where the subject faces): per frame, how far across a pair's left "
                 "part lies on the subject's right costs this times the distance; 0: off")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_option("--velocity", o->velocity,
                 "share of a part's last velocity carried into where it should be in the next "
                 "frame (the motion cost is the distance from there); 0: from its last place")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  return [o]() {
    TrackRequest request;
    request.model = o->model;
    request.options.max_gap = o->max_gap;
    request.options.facing_weight = o->facing_weight;
    request.options.velocity = o->velocity;
    if (!o->front.empty()) {
      request.front_given = true;
      if (o->front != "none") request.options.front = parseVec3(o->front, "--front");
    }
    const TrackSummary s = trackRun(o->out, request);
    std::cout << s.frames << " frame(s), " << s.changed << " relabelled (left/right kept), "
              << s.segments << " segment(s); " << o->out << "/track.json\n";
    return 0;
  };
}

TOPOPOSE_COMMAND("track", "keep left and right through a take (the sequence pass)", setup);

}  // namespace
}  // namespace topopose::app
