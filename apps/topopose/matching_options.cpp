#include "matching_options.h"

#include "topopose/common/error.h"

#include <CLI/CLI.hpp>

#include <sstream>

namespace topopose::app {

namespace {
// "default <the library's value>" for a help text.
std::string byDefault(double v, const char* off = "") {
  std::ostringstream s;
  s << "default " << v << (v == 0 ? off : "");
  return s.str();
}
}  // namespace

void MatchingChoices::addTo(CLI::App& app) {
  const matching::MatchingParameters d;
  app.add_option("--min-confidence", min_confidence,
                 "a frame whose labelling is less confident than this (0..1) is aborted as "
                 "ambiguous (" +
                     byDefault(d.min_confidence, ": off") + "; docs/ALGORITHMS.md section 7)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--min-part-confidence", min_part_confidence,
                 "an extremity whose labelling is less confident than this (0..1) is reported "
                 "missing, the frame partial (" +
                     byDefault(d.min_part_confidence, ": off") +
                     "; docs/ALGORITHMS.md section 7 has what 0.05 does on the bench)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--min-cut-confidence", min_cut_confidence,
                 "an extremity on an end made by cutting a loop of the skeleton (where a limb "
                 "touched the body) whose labelling is less confident than this (0..1) is "
                 "reported missing, the frame partial (" +
                     byDefault(d.min_cut_end_confidence, ": off") +
                     "; docs/ALGORITHMS.md section 7 has the measurement)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--min-limb-ratio", min_limb_ratio,
                 "an extremity whose limb (junction to tip) has less than this share of the data "
                 "tree's length, relative to its model limb's share of the model's, is a stub: "
                 "reported missing, the frame partial (0: off; " +
                     byDefault(d.min_limb_ratio) + ", docs/ALGORITHMS.md section 7)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--resting-ends", resting_ends,
                 "an extremity on an end made by cutting a loop of the skeleton, where the hull "
                 "goes on past it (a hand resting on the hip), is reported missing (drop) or "
                 "labelled there (keep); default: the model's (`resting_ends` in its file: "
                 "drop for the built-in hand, whose fingers curl onto the palm, keep for the "
                 "human and the quadruped), docs/ALGORITHMS.md sections 5 and 7")
      ->check(CLI::IsMember({"keep", "drop"}));
  app.add_option("--fan-names", fan_names,
                 "a model with the fan rule (the built-in hand) names the fingers after the "
                 "thumb by their order across the palm: only when the whole fan is found "
                 "(whole: a missing finger, or thumb, leaves the others missing too) or from "
                 "any part of it (any); default " +
                     std::string(d.fan_whole ? "whole" : "any") +
                     ", docs/ALGORITHMS.md section 5 has the measurement")
      ->check(CLI::IsMember({"whole", "any"}));
  app.add_option("--complete-threshold", complete_threshold,
                 "T_c: a frame labelled whole (every extremity on an ending of the tree) at a "
                 "distance above this is too unlike the model to trust: aborted "
                 "(distance_above_threshold), since such labellings of real motion from few "
                 "views were mostly wrong (" +
                     byDefault(d.complete_threshold) +
                     "; at or above --threshold: off, the paper's rule; docs/ALGORITHMS.md "
                     "section 7)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--thickness-weight", thickness_weight,
                 "weight of the limb-thickness term of the alignment cost (0: the paper's cost; " +
                     byDefault(d.thickness_weight) + ", docs/ALGORITHMS.md sections 4 and 7)")
      ->check(CLI::Range(0.0, 10.0));
}

matching::MatchingParameters MatchingChoices::resolve(matching::MatchingParameters p) const {
  auto unit = [](double v, const char* flag) {
    if (v > 1) throw InputError(std::string(flag) + ": expected a number in [0, 1]");
    return v;
  };
  if (min_confidence >= 0) p.min_confidence = unit(min_confidence, "--min-confidence");
  if (min_part_confidence >= 0)
    p.min_part_confidence = unit(min_part_confidence, "--min-part-confidence");
  if (min_cut_confidence >= 0)
    p.min_cut_end_confidence = unit(min_cut_confidence, "--min-cut-confidence");
  if (min_limb_ratio >= 0) p.min_limb_ratio = unit(min_limb_ratio, "--min-limb-ratio");
  if (thickness_weight >= 0) p.thickness_weight = thickness_weight;
  if (complete_threshold >= 0) p.complete_threshold = complete_threshold;
  if (!resting_ends.empty()) {
    if (resting_ends != "keep" && resting_ends != "drop")
      throw InputError("--resting-ends: expected keep or drop, got \"" + resting_ends + "\"");
    p.resting_ends = resting_ends == "drop" ? matching::RestingEnds::Drop : matching::RestingEnds::Keep;
  }
  if (!fan_names.empty()) {
    if (fan_names != "whole" && fan_names != "any")
      throw InputError("--fan-names: expected whole or any, got \"" + fan_names + "\"");
    p.fan_whole = fan_names == "whole";
  }
  return p;
}

}  // namespace topopose::app
