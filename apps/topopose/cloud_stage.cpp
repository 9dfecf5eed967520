#include "cloud_stage.h"

#include "topopose/hull/cloud_voxelizer.h"
#include "topopose/io/cloud_io.h"

#include <sstream>

namespace topopose::app {

namespace {

// What --drop-planes did to a scene, for the frame's message.
std::string sceneNote(const hull::CloudVoxelizer& vox) {
  std::ostringstream s;
  s << vox.droppedPlanes() << " large plane(s) dropped; ";
  const char* where = vox.usedDepthCarving() ? " away from the edge of the view" : "";
  if (!vox.subjectBox()) {
    s << "every shape left reaches the edge of the view, so none was taken as the subject";
  } else {
    const auto& [lo, hi] = *vox.subjectBox();
    s << vox.subjects() << " subject(s)" << where << ", the largest kept, in its box " << lo.x()
      << "," << lo.y() << "," << lo.z() << "," << hi.x() << "," << hi.y() << "," << hi.z();
  }
  return s.str();
}

}  // namespace

CloudHull cloudHull(const std::vector<std::string>& files, const CloudChoices& choices) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(io::readClouds(files));
  hull::CloudVoxelizer vox;
  vox.setInputCloud(cloud);
  vox.setGridSize(choices.grid);
  vox.setThickness(choices.thickness);
  if (choices.box) vox.setCropBox(choices.box->first, choices.box->second);
  vox.setDropPlanes(choices.drop_planes);
  vox.setFocusOnSubject(choices.drop_planes);
  CloudHull out;
  vox.compute(out.grid);
  out.points = cloud->size();
  out.depth = vox.usedDepthCarving();
  out.closing = vox.usedClosing();
  if (choices.drop_planes) out.note = sceneNote(vox);
  return out;
}

}  // namespace topopose::app
