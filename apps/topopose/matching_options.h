// The matching options that `topopose run` and `topopose match` share: one
// struct, one registration (names, help, checks) and one resolution to the
// library's parameters, so that both commands label a tree the same way.
#pragma once

#include "topopose/matching/tree_matching_registration.h"

#include <string>

namespace CLI {
class App;
}

namespace topopose::app {

/** \brief What the user chose; -1 or "" is the library's default
 * (matching::MatchingParameters), resolved by resolve(). */
struct MatchingChoices {
  double min_confidence = -1.0;       ///< below it a frame is ambiguous
  double min_part_confidence = -1.0;  ///< below it an extremity is missing
  double min_limb_ratio = -1.0;       ///< a shorter limb is a stub, missing
  double min_cut_confidence = -1.0;   ///< below it an extremity on a cut end is missing
  std::string resting_ends;           ///< "keep" or "drop"
  std::string fan_names;              ///< "whole" or "any"
  double thickness_weight = -1.0;     ///< lambda of the thickness term
  double complete_threshold = -1.0;   ///< T_c: a complete labelling above it aborts

  /** \brief Registers --min-confidence, --min-part-confidence,
   * --min-cut-confidence, --min-limb-ratio, --resting-ends, --fan-names,
   * --thickness-weight and --complete-threshold on `app`. */
  void addTo(CLI::App& app);
  /** \brief The library's parameters with these choices applied (InputError,
   * naming the option, for a value out of range). */
  matching::MatchingParameters resolve(matching::MatchingParameters p = {}) const;
};

}  // namespace topopose::app
