// Precompiled instantiations of TopologicalThinning for the point types a
// hull comes in.
#include "topopose/thinning/impl/topological_thinning.hpp"

template class topopose::thinning::TopologicalThinning<pcl::PointXYZ>;
template class topopose::thinning::TopologicalThinning<pcl::PointXYZL>;
