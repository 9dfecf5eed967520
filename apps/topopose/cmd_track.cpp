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
    double alignment_weight = sequence::TrackOptions{}.alignment_weight;
    double lift_margin = sequence::TrackOptions{}.lift_margin;
    double jump = sequence::TrackOptions{}.jump;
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
      "It also chooses among each frame's labellings (the matching's own and, per part,\n"
      "the best that puts it elsewhere: `labellings` in the result): another costs\n"
      "--alignment-weight times its extra alignment distance, so it is reported only\n"
      "when the motion clearly prefers it. An ambiguous frame (run --min-confidence)\n"
      "between two labelled ones is lifted when one labelling lies nearer the path\n"
      "between them by --lift-margin body sizes than any other; a frame whose hand or\n"
      "foot lies more than --jump body sizes off that path is flagged (`jumps`).\n"
      "Frames that do not move like a take (their parts move 0.15 body sizes a frame or\n"
      "more: independent poses, frames far apart in time) keep their own labellings,\n"
      "each named by its own feet and the front. Every frame's result records what the\n"
      "pass made of it against the matching's output (`track`): running it again with\n"
      "the same options changes nothing.\n"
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
      "  topopose track out --front none --velocity 0\n"
      "  topopose track out --alignment-weight 0 --lift-margin 0   (swaps only)");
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
  sub.add_option("--alignment-weight", o->alignment_weight,
                 "cost of reporting a labelling other than the frame's own, per unit of "
                 "normalised alignment distance above it (motion is in body sizes); 0: only "
                 "swaps, every frame keeps its labelling")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_option("--lift-margin", o->lift_margin,
                 "an ambiguous frame is labelled when one labelling lies nearer the path "
                 "between its neighbours than any other by this (body sizes) and puts every "
                 "extremity within 0.1 body sizes of it; 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_option("--jump", o->jump,
                 "an extremity farther than this (body sizes) from the path between the "
                 "frames either side is flagged as a jump")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [o]() {
    TrackRequest request;
    request.model = o->model;
    request.options.max_gap = o->max_gap;
    request.options.facing_weight = o->facing_weight;
    request.options.velocity = o->velocity;
    request.options.alignment_weight = o->alignment_weight;
    request.options.lift_margin = o->lift_margin;
    request.options.jump = o->jump;
    if (!o->front.empty()) {
      request.front_given = true;
      if (o->front != "none") request.options.front = parseVec3(o->front, "--front");
    }
    const TrackSummary s = trackRun(o->out, request);
    std::cout << s.frames << " frame(s): " << trackLine(s) << "; " << o->out << "/track.json\n";
    return 0;
  };
}

TOPOPOSE_COMMAND("track", "keep left and right through a take (the sequence pass)", setup);

}  // namespace
}  // namespace topopose::app
