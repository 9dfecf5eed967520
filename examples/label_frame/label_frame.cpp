// label_frame: a person's point cloud to labelled parts with the library's
// pipeline class: the hull of the cloud and everything after it (thinning,
// trees, alignment, confidence) in one call.
//   label_frame CLOUD.pcd
#include <topopose/hull/cloud_voxelizer.h>
#include <topopose/io/cloud_io.h>
#include <topopose/io/model_io.h>
#include <topopose/pipeline/frame_pipeline.h>

#include <iostream>
#include <memory>

int main(int argc, char** argv) try {
  if (argc != 2) return std::cerr << "usage: label_frame CLOUD.pcd\n", 2;
  topopose::hull::CloudVoxelizer voxelizer;
  voxelizer.setInputCloud(std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(topopose::io::readCloud(argv[1])));
  topopose::pipeline::FramePipeline labeller;
  labeller.setModel(topopose::io::readModel("human", {TOPOPOSE_MODELS}));
  const topopose::FrameResult r = labeller.process(voxelizer);
  std::cout << r.message << "\n";
  for (const auto& p : r.parts) std::cout << "  " << p.name << " " << p.position.transpose() << "\n";
  return r.matched || r.partial ? 0 : 3;
} catch (const std::exception& e) {  // topopose::InputError: which file, what is wrong
  std::cerr << e.what() << "\n";
  return 1;
}
