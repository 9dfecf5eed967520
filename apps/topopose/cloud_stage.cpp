#include "cloud_stage.h"

#include "stage_options.h"

#include "topopose/io/cloud_io.h"
#include "topopose/pipeline/grid_fit.h"

namespace topopose::app {

void configureVoxelizer(hull::CloudVoxelizer& vox, const CloudChoices& choices) {
  vox.setGridSize(sourceGrid(choices.grid));
  vox.setThickness(choices.thickness);
  if (choices.box) vox.setCropBox(choices.box->first, choices.box->second);
  vox.setDropPlanes(choices.drop_planes);
  vox.setFocusOnSubject(choices.drop_planes);
}

CloudHull cloudHull(const std::vector<std::string>& files, const CloudChoices& choices) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(io::readClouds(files));
  hull::CloudVoxelizer vox;
  vox.setInputCloud(cloud);
  configureVoxelizer(vox, choices);
  CloudHull out;
  if (choices.grid == kAutoGrid) out.fit = describeFit(pipeline::fitSourceGrid(vox, choices.incomplete));
  vox.compute(out.grid);
  out.points = cloud->size();
  out.depth = vox.usedDepthCarving();
  out.closing = vox.usedClosing();
  out.note = vox.sceneSummary();
  return out;
}

}  // namespace topopose::app
