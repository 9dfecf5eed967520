/** \file evaluation.h
 * \brief Scoring results against ground truth exactly as FORMATS.md
 * section 4 defines it: matching rate, false positives (a matched frame with
 * an extremity farther than the tolerance from its truth, or missing), and
 * per-part errors, with symmetric groups compared as sets.
 */
#pragma once

#include "topopose/common/result.h"
#include "topopose/io/truth_io.h"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace topopose::app {

/** \brief What the model says about its parts, for scoring. */
struct ScoringSpec {
  std::set<std::string> extremities;  ///< leaves of the model, but the end of an infinite limb
  std::vector<std::vector<std::string>> symmetric;  ///< interchangeable groups (left/right)
};

struct EvalOptions {
  std::optional<double> tolerance;  ///< world units; default 10% of the frame's truth extent
  bool all_parts = false;           ///< internal parts decide false positives too
  bool sides = false;               ///< symmetric parts scored each against its own truth
};

struct PartStats {
  int frames = 0;       ///< matched frames where the part has a truth and a result
  int missing = 0;      ///< matched frames where the part has a truth but no result
  double mean = 0.0, median = 0.0, max = 0.0;
  int within_tolerance = 0;
};

struct EvalReport {
  int frames = 0;            ///< frames with a result
  int matched = 0;
  int false_positives = 0;   ///< matched frames with a part out of place
  int without_truth = 0;     ///< matched results whose frame has no truth file (not scored)
  int partial = 0;           ///< frames that label only some extremities
  int partial_extremities_labelled = 0;  ///< extremities with a truth labelled in partial frames
  int partial_extremities_right = 0;     ///< those within tolerance
  std::map<std::string, int> aborted_by_reason;
  std::map<std::string, PartStats> parts;
  double matchingRate() const { return frames ? static_cast<double>(matched) / frames : 0.0; }
  /** \brief Matched frames that have a truth: those scored. */
  int scored() const { return matched - without_truth; }
  /** \brief False positives as a share of the scored frames (a frame without
   * truth is neither right nor wrong). */
  double falsePositiveRate() const {
    return scored() ? static_cast<double>(false_positives) / scored() : 0.0;
  }
  std::vector<int> false_positive_frames;
};

/** \brief The median of some values (0 for none). */
double median(std::vector<double> values);

/** \brief Per-part errors of one matched frame after the best assignment
 * within each symmetric group; a part with a truth but no result is absent
 * from the map (missing). */
std::map<std::string, double> partErrors(const FrameResult& result, const io::Truth& truth,
                                         const ScoringSpec& spec);

/** \brief The tolerance of a frame: 10% of the largest distance between two
 * of its truth parts, unless given. */
double frameTolerance(const io::Truth& truth, const EvalOptions& options);

EvalReport evaluate(const std::vector<FrameResult>& results, const std::map<int, io::Truth>& truth,
                    const ScoringSpec& spec, const EvalOptions& options);

nlohmann::ordered_json reportToJson(const EvalReport& report, const EvalOptions& options);
/** \brief The report as a table for a terminal. */
std::string reportToText(const EvalReport& report);

}  // namespace topopose::app
