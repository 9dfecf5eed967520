// The \code examples of the stage classes' comments (modules/*/include) and
// of docs/stages/*.md, each in a function, so that the build breaks when the
// API they show changes: update the comment and this file together. Compiled
// (target topopose_doc_examples), never run: the files they name need not exist.
#include <pcl/io/pcd_io.h>
#include <topopose/common/voxel_grid_pcl.h>
#include <topopose/graph/skeleton_graph_estimation.h>
#include <topopose/hull/cloud_voxelizer.h>
#include <topopose/hull/depth_hull.h>
#include <topopose/hull/postprocess.h>
#include <topopose/hull/visual_hull.h>
#include <topopose/io/depth_rig_io.h>
#include <topopose/io/model_io.h>
#include <topopose/io/result_io.h>
#include <topopose/io/frame_io.h>
#include <topopose/io/rig_io.h>
#include <topopose/matching/hypothesis_selection.h>
#include <topopose/matching/tree_matching_registration.h>
#include <topopose/pipeline/frame_pipeline.h>
#include <topopose/render/snapshot.h>
#include <topopose/sequence/identity_tracking.h>
#include <topopose/thinning/topological_thinning.h>
#include <iostream>

void visual() {
 topopose::hull::VisualHullSource src;
 const topopose::Rig rig = topopose::io::readRig("capture/rig.yaml");
 src.setRig(rig);
 src.setGridSize(100);
 src.setBackgrounds(topopose::io::readBackgrounds(rig));
 src.setFrameImages(topopose::io::readFrameImages(rig, 0));
 topopose::VoxelGrid hull;
 src.compute(hull);
 topopose::hull::HullReport report = topopose::hull::postprocessHull(hull);
 (void)report;
}
void depth() {
 topopose::hull::DepthHullSource src;
 const topopose::DepthRig rig = topopose::io::readDepthRig("hand/depth_rig.yaml");
 src.setDepthRig(rig);
 src.setGridSize(64);
 src.setThickness(0.04);
 src.setDepthImages(topopose::io::readDepthFrame(rig, 0));
 topopose::VoxelGrid hull;
 src.compute(hull);
}
void cloudv() {
 pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
 pcl::io::loadPCDFile("scan.pcd", *cloud);
 topopose::hull::CloudVoxelizer vox;
 vox.setInputCloud(cloud);
 vox.setGridSize(100);
 vox.setDropPlanes(true);
 topopose::VoxelGrid hull;
 vox.compute(hull);
}
void thin(const topopose::VoxelGrid& hull) {
 pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(
     new pcl::PointCloud<pcl::PointXYZ>(topopose::toPointCloud(hull)));
 topopose::thinning::TopologicalThinning<pcl::PointXYZ> thin;
 thin.setInputCloud(cloud);
 thin.setVoxelSize(hull.voxelSize());
 thin.setOrigin(hull.origin());
 thin.setSelectionRule(topopose::thinning::SelectionRule::MaxDistance);
 pcl::PointCloud<pcl::PointXYZ> skeleton;
 thin.filter(skeleton);
}
void graph(pcl::PointCloud<pcl::PointXYZ>::Ptr skeleton, pcl::PointCloud<pcl::PointXYZ>::Ptr hull) {
 topopose::graph::SkeletonGraphEstimation<pcl::PointXYZ, pcl::PointXYZL> est;
 est.setInputCloud(skeleton);
 est.setVoxelSize(0.024);
 est.setHullCloud(hull);
 pcl::PointCloud<pcl::PointXYZL> kinds;
 est.compute(kinds);
 const topopose::SkeletonTree& tree = est.getTree();
 (void)tree;
}
void match(const topopose::SkeletonTree& tree) {
 topopose::matching::TreeMatchingRegistration reg;
 reg.setModel(topopose::io::readModel("human", {"data/models"}));
 reg.setInputTree(tree);
 reg.setThreshold(2.0);
 topopose::FrameResult result;
 if (reg.align(result))
   for (const topopose::LabelledPart& p : result.parts) std::cout << p.name << '\n';
}
void select(const topopose::SkeletonTree& cut0, const topopose::SkeletonTree& cut1) {
 const topopose::ModelTree model = topopose::io::readModel("human", {"data/models"});
 topopose::matching::HypothesisSelection pick(model, topopose::matching::MatchingParameters{},
                                              topopose::matching::Pick::Closing,
                                              topopose::FrameResult{});
 pick.addTrees({cut0, cut1}, {}, {"skeleton"});  // two ways of cutting one skeleton's loop
 const topopose::FrameResult r = pick.report();  // r.hypotheses lists both, r.hypothesis the winner
 (void)r;
}
void pipe(const topopose::Rig& rig, int frame) {
 topopose::pipeline::FramePipeline labeller;
 labeller.setModel(topopose::io::readModel("human", {"data/models"}));
 topopose::pipeline::FrameParameters params;
 params.matching.up = Eigen::Vector3d::UnitZ();
 labeller.setParameters(params);
 topopose::hull::VisualHullSource views;  // or a DepthHullSource, CloudVoxelizer, VoxelGrid
 views.setRig(rig);
 views.setFrameImages(topopose::io::readFrameImages(rig, frame));
 topopose::pipeline::FrameStages stages;  // optional: the winner's hull and skeleton
 const topopose::FrameResult r = labeller.process(views, &stages);
 if (r.matched)
   for (const topopose::LabelledPart& p : r.parts) std::cout << p.name << '\n';
}
void pipeSource(topopose::hull::CloudVoxelizer& voxelizer,
                const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud) {
 topopose::pipeline::FramePipeline labeller;
 labeller.setModel(topopose::io::readModel("human", {"data/models"}));
 voxelizer.setInputCloud(cloud);   // or a VisualHullSource, DepthHullSource
 const topopose::FrameResult r = labeller.process(voxelizer);
 (void)r;
}
void seq() {
 std::vector<topopose::FrameResult> take;
 for (int f = 0; f < 6; ++f)
   take.push_back(topopose::io::readResult("out/frames/" + std::to_string(f) + ".json"));
 topopose::sequence::TrackOptions opt;
 opt.front = Eigen::Vector3d(0, -1, 0);
 const topopose::sequence::TrackReport report = topopose::sequence::trackIdentities(
     take, topopose::io::readModel("human", {"data/models"}), opt);
 (void)report;
}
void rend(const topopose::FrameResult& result, const topopose::VoxelGrid& hull) {
 topopose::render::Scene scene = topopose::render::sceneOf(result);
 scene.hull = &hull;
 topopose::render::SnapshotOptions opt;
 opt.views = {"all"};
 topopose::render::renderSnapshot(scene, opt, "frame0.png");
}
