// stages_multiview: one frame of a calibrated multi-view capture (rig.yaml,
// docs/FORMATS.md section 1) through each stage, keeping what each one made:
// OUT/hull.pcd and OUT/skeleton.pcd (voxel centres, with their lattice), the
// tree's size and the labelled parts on stdout, and OUT/frame.png (drawn
// offscreen: a private Xvfb when there is no display).
//   stages_multiview RIG.yaml FRAME OUT [MODEL]
#include <topopose/common/error.h>
#include <topopose/graph/skeleton_graph.h>
#include <topopose/hull/postprocess.h>
#include <topopose/hull/visual_hull.h>
#include <topopose/io/frame_io.h>
#include <topopose/io/model_io.h>
#include <topopose/io/rig_io.h>
#include <topopose/io/volume_io.h>
#include <topopose/matching/tree_matching_registration.h>
#include <topopose/render/snapshot.h>
#include <topopose/thinning/thinning.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

int main(int argc, char** argv) try {
  if (argc < 4) return std::cerr << "usage: stages_multiview RIG.yaml FRAME OUT [MODEL]\n", 2;
  const std::string out = argv[3];
  std::filesystem::create_directories(out);
  const topopose::ModelTree model = topopose::io::readModel(argc > 4 ? argv[4] : "human", {TOPOPOSE_MODELS});

  // 1. The visual hull of the frame's silhouettes, then its post-processing.
  const topopose::Rig rig = topopose::io::readRig(argv[1]);
  topopose::hull::VisualHullSource source;
  source.setRig(rig);
  source.setGridSize(100);
  source.setBackgrounds(topopose::io::readBackgrounds(rig));  // a rig of raw footage
  source.setFrameImages(topopose::io::readFrameImages(rig, std::stoi(argv[2])));
  topopose::VoxelGrid hull;
  source.compute(hull);
  topopose::hull::PostprocessOptions post;
  post.closing = 1;
  post.incomplete = !model.complete;
  const topopose::hull::HullReport report = topopose::hull::postprocessHull(hull, post);
  topopose::io::writeVolume(hull, out + "/hull.pcd");

  // 2. The skeleton (ACK3a thinning), saved as a PCD of voxel centres.
  topopose::thinning::ThinningOptions thin;
  thin.anchors = report.anchors;
  thin.selection = topopose::thinning::SelectionRule::MaxDistance;
  const topopose::VoxelGrid skeleton = topopose::thinning::skeletonize(hull, thin);
  topopose::io::writeVolume(skeleton, out + "/skeleton.pcd");

  // 3. The data tree, 4. its alignment with the model.
  topopose::graph::TreeOptions tree_options;
  tree_options.hull = &hull;
  tree_options.anchors = report.anchors;
  const topopose::SkeletonTree tree = topopose::graph::buildTree(skeleton, tree_options);
  topopose::matching::TreeMatchingRegistration reg;
  reg.setModel(model);
  reg.setUpDirection(rig.up);
  reg.setInputTree(tree);
  topopose::FrameResult result;
  reg.align(result);
  result.model = model.name;
  result.tree = tree;

  // 5. A picture: hull, skeleton, tree and labelled parts, four views.
  topopose::render::Scene scene = topopose::render::sceneOf(result, rig.up);
  scene.hull = &hull;
  scene.skeleton = &skeleton;
  topopose::render::SnapshotOptions picture;
  picture.views = {"front", "side", "top", "back"};
  topopose::render::renderSnapshot(scene, picture, out + "/frame.png");

  std::printf("hull %zu voxels, skeleton %zu, tree %zu vertices and %zu edges\n", hull.count(),
              skeleton.count(), tree.vertices.size(), tree.edges.size());
  std::printf("%s\n", result.message.c_str());
  for (const topopose::LabelledPart& p : result.parts)
    std::printf("  %-8s %7.3f %7.3f %7.3f\n", p.name.c_str(), p.position.x(), p.position.y(),
                p.position.z());
  std::printf("wrote %s/hull.pcd, %s/skeleton.pcd, %s/frame.png\n", out.c_str(), out.c_str(), out.c_str());
  return result.matched || result.partial ? 0 : 3;
} catch (const std::exception& e) {  // topopose::InputError: which file, what is wrong
  std::cerr << e.what() << "\n";
  return 1;
}
