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
