// topopose track: the sequence pass over a run's folder (after shards, or
// again with other settings).
#include "command.h"
#include "track_job.h"

#include <iostream>
#include <memory>

namespace topopose::app {

namespace {

std::function<int()> setup(CLI::App& sub) {
  struct Options {
    std::string out, model;
    int max_gap = 5;
  };
  auto o = std::make_shared<Options>();
  sub.description(
      "Keeps left and right through a take. Shape cannot tell a subject's left hand from\n"
      "its right, so each frame labels the two sides of every symmetric pair (hand_l /\n"
      "hand_r, foot_l / foot_r) arbitrarily; this pass chooses per frame which pairs to\n"
      "swap so that the parts move least between consecutive frames (a dynamic programme\n"
      "over the frames, docs/ALGORITHMS.md section 7), rewrites the frames it changed and\n"
      "writes OUT/track.json (what changed, per frame). The first frame of a take keeps\n"
      "its labelling: `_l` is then one side consistently, not necessarily the subject's\n"
      "left. Aborted frames are bridged up to --max-gap frame numbers; a longer gap\n"
      "starts again. An unsharded `topopose run` does this at its end; after shards, run\n"
      "it once all are done.\n\n"
      "Example:\n  topopose track out");
  sub.add_option("OUT", o->out, "the --out folder of topopose run")->required();
  sub.add_option("--model", o->model, "model of the results (default: the one they name)");
  sub.add_option("--max-gap", o->max_gap, "frame numbers between labelled frames still bridged")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  return [o]() {
    const TrackSummary s = trackRun(o->out, o->model, o->max_gap);
    std::cout << s.frames << " frame(s), " << s.changed << " relabelled (left/right kept), "
              << s.segments << " segment(s); " << o->out << "/track.json\n";
    return 0;
  };
}

TOPOPOSE_COMMAND("track", "keep left and right through a take (the sequence pass)", setup);

}  // namespace
}  // namespace topopose::app
