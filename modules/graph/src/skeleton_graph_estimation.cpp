#include "topopose/graph/impl/skeleton_graph_estimation.hpp"

// The precompiled point types the rest of topopose uses.
template class topopose::graph::SkeletonGraphEstimation<pcl::PointXYZ, pcl::PointXYZL>;
template class topopose::graph::SkeletonGraphEstimation<pcl::PointXYZ, pcl::Label>;
