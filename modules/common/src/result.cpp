#include "topopose/common/result.h"

namespace topopose {

const char* toString(AbortReason reason) {
  switch (reason) {
    case AbortReason::None: return "";
    case AbortReason::InputError: return "input_error";
    case AbortReason::EmptyHull: return "empty_hull";
    case AbortReason::HullTouchesBorder: return "hull_touches_border";
    case AbortReason::SkeletonHasCycle: return "skeleton_has_cycle";
    case AbortReason::TreeTooLarge: return "tree_too_large";
    case AbortReason::DistanceAboveThreshold: return "distance_above_threshold";
    case AbortReason::ConstraintsUnsatisfiable: return "constraints_unsatisfiable";
    case AbortReason::Ambiguous: return "ambiguous";
  }
  return "";
}

std::optional<AbortReason> abortReasonFromString(const std::string& name) {
  for (AbortReason r :
       {AbortReason::InputError, AbortReason::EmptyHull, AbortReason::HullTouchesBorder,
        AbortReason::SkeletonHasCycle, AbortReason::TreeTooLarge,
        AbortReason::DistanceAboveThreshold, AbortReason::ConstraintsUnsatisfiable,
        AbortReason::Ambiguous})
    if (name == toString(r)) return r;
  return std::nullopt;
}

}  // namespace topopose
