// label_cloud: a point cloud of a person through PCL's filters, then
// topopose's stages one by one (voxel hull, thinning, data tree, matching),
// printing where the head, hands and feet are.
//   label_cloud CLOUD.pcd [MODEL]   (MODEL: a built-in name or a model file; human)
#include <pcl/filters/passthrough.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <topopose/common/error.h>
#include <topopose/graph/skeleton_graph.h>
#include <topopose/hull/cloud_voxelizer.h>
#include <topopose/hull/postprocess.h>
#include <topopose/io/model_io.h>
#include <topopose/matching/tree_matching_registration.h>
#include <topopose/thinning/thinning.h>

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: label_cloud CLOUD.pcd [MODEL]\n";
    return 2;
  }
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  Cloud::Ptr raw(new Cloud), kept(new Cloud), clean(new Cloud);
  if (pcl::io::loadPCDFile(argv[1], *raw) < 0) {
    std::cerr << argv[1] << ": cannot read the cloud\n";
    return 1;
  }
  try {
    // 1. PCL: keep what is above the floor, drop the stray points.
    pcl::PassThrough<pcl::PointXYZ> pass;
    pass.setInputCloud(raw);
    pass.setFilterFieldName("z");
    pass.setFilterLimits(0.01f, 3.0f);
    pass.filter(*kept);
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(kept);
    sor.setMeanK(8);
    sor.setStddevMulThresh(2.0);
    sor.filter(*clean);

    // 2. topopose: the voxel hull of the cloud, closed and filled.
    topopose::VoxelGrid hull;
    topopose::hull::CloudVoxelizer voxelizer;
    voxelizer.setInputCloud(clean);
    voxelizer.setGridSize(100);
    voxelizer.compute(hull);
    topopose::hull::PostprocessOptions post;
    post.closing = 0;  // the voxelizer closes its own gaps
    const topopose::hull::HullReport report = topopose::hull::postprocessHull(hull, post);
    if (report.empty) throw topopose::InputError("the hull is empty");

    // 3. The curvilinear skeleton (topological thinning), then its tree.
    topopose::thinning::ThinningOptions thin;
    thin.selection = topopose::thinning::SelectionRule::MaxDistance;
    const topopose::VoxelGrid skeleton = topopose::thinning::skeletonize(hull, thin);
    topopose::graph::TreeOptions tree_options;
    tree_options.hull = &hull;
    const topopose::SkeletonTree tree = topopose::graph::buildTree(skeleton, tree_options);

    // 4. The model tree aligned with the data tree.
    const std::string model = argc > 2 ? argv[2] : "human";
    topopose::matching::TreeMatchingRegistration reg;
    reg.setModel(topopose::io::readModel(model, {TOPOPOSE_MODELS}));
    reg.setUpDirection(Eigen::Vector3d::UnitZ());
    reg.setInputTree(tree);
    topopose::FrameResult result;
    reg.align(result);

    std::printf("%zu points, %zu after the filters; hull %zu voxels, skeleton %zu, tree %zu vertices\n",
                raw->size(), clean->size(), hull.count(), skeleton.count(), tree.vertices.size());
    std::printf("%s\n", result.message.c_str());
    for (const topopose::LabelledPart& p : result.parts)
      std::printf("  %-8s %7.3f %7.3f %7.3f  confidence %s\n", p.name.c_str(), p.position.x(),
                  p.position.y(), p.position.z(),
                  p.confidence ? std::to_string(*p.confidence).c_str() : "-");
    return result.matched || result.partial ? 0 : 3;
  } catch (const topopose::InputError& e) {
    std::cerr << argv[1] << ": " << e.what() << "\n";
    return 1;
  }
}
