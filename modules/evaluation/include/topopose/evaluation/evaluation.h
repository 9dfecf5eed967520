/** \file evaluation.h
 * \brief Scoring results against ground truth exactly as FORMATS.md
 * section 4 defines it (the paper's Table 1 protocol, ALGORITHMS.md section
 * 6): matching rate, false positives (a matched frame with an extremity
 * farther than the tolerance from its truth, or missing), and per-part
 * errors, with symmetric groups compared as sets. `topopose eval` prints
 * this report; a library user scores their own results with it:
 *
 * \code
 * #include <topopose/evaluation/evaluation.h>
 * #include <topopose/io/model_io.h>
 * #include <topopose/io/result_io.h>
 * #include <topopose/io/truth_io.h>
 *
 * const topopose::ModelTree model = topopose::io::readModelFile("human.json");
 * std::vector<topopose::FrameResult> results = {topopose::io::readResult("out/frames/0.json")};
 * const auto truth = topopose::io::readTruthDir("capture/truth");
 * const topopose::evaluation::EvalReport report = topopose::evaluation::evaluate(
 *     results, truth, topopose::evaluation::scoringSpec(model), {});
 * std::cout << topopose::evaluation::reportToText(report);
 * \endcode
 */
#pragma once

#include "topopose/common/model.h"
#include "topopose/common/result.h"
#include "topopose/io/truth_io.h"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace topopose::evaluation {

/** \brief What the model says about its parts, for scoring. */
struct ScoringSpec {
  std::set<std::string> extremities;  ///< leaves of the model, but the end of an infinite limb
  std::vector<std::vector<std::string>> symmetric;  ///< interchangeable groups (left/right)
};

/** \brief The scoring spec of a model: its leaves but the end of an infinite
 * limb are the extremities, its symmetric groups are compared as sets. */
ScoringSpec scoringSpec(const ModelTree& model);

/** \brief How frames are scored. */
struct EvalOptions {
  std::optional<double> tolerance;  ///< world units; default 10% of the frame's truth extent
  bool all_parts = false;           ///< internal parts decide false positives too
  bool sides = false;               ///< symmetric parts scored each against its own truth
};

/** \brief The errors of one part over the scored matched frames. */
struct PartStats {
  int frames = 0;       ///< matched frames where the part has a truth and a result
  int missing = 0;      ///< matched frames where the part has a truth but no result
  double mean = 0.0;    ///< mean error, world units
  double median = 0.0;  ///< median error
  double max = 0.0;     ///< largest error
  int within_tolerance = 0;  ///< frames where the error is within the frame's tolerance
};

/** \brief The scores of a set of results (FORMATS.md section 4). */
struct EvalReport {
  int frames = 0;            ///< frames with a result
  int matched = 0;           ///< frames whose status is matched
  int false_positives = 0;   ///< matched frames with a part out of place
  int without_truth = 0;     ///< matched results whose frame has no truth file (not scored)
  int partial = 0;           ///< frames that label only some extremities
  int partial_extremities_labelled = 0;  ///< extremities with a truth labelled in partial frames
  int partial_extremities_right = 0;     ///< those within tolerance
  std::map<std::string, int> aborted_by_reason;  ///< aborted frames by reason (FORMATS.md names)
  std::map<std::string, PartStats> parts;        ///< per truth part
  /** \brief Matched frames as a share of the frames. */
  double matchingRate() const { return frames ? static_cast<double>(matched) / frames : 0.0; }
  /** \brief Matched frames that have a truth: those scored. */
  int scored() const { return matched - without_truth; }
  /** \brief False positives as a share of the scored frames (a frame without
   * truth is neither right nor wrong). */
  double falsePositiveRate() const {
    return scored() ? static_cast<double>(false_positives) / scored() : 0.0;
  }
  std::vector<int> false_positive_frames;  ///< the frame numbers of the false positives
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

/** \brief Scores `results` against `truth` (frame number -> truth): a matched
 * frame is a false positive when an extremity (every part with
 * EvalOptions::all_parts) is missing or beyond the frame's tolerance. */
EvalReport evaluate(const std::vector<FrameResult>& results, const std::map<int, io::Truth>& truth,
                    const ScoringSpec& spec, const EvalOptions& options);

/** \brief The report as the JSON `topopose eval` writes (FORMATS.md section 4). */
nlohmann::ordered_json reportToJson(const EvalReport& report, const EvalOptions& options);
/** \brief The report as a table for a terminal. */
std::string reportToText(const EvalReport& report);

}  // namespace topopose::evaluation
