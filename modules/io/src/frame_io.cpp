#include "topopose/io/frame_io.h"

#include "topopose/io/depth_rig_io.h"
#include "topopose/io/files.h"
#include "topopose/io/image_io.h"
#include "topopose/io/rig_io.h"

#include <string>

namespace topopose::io {

std::vector<cv::Mat> readFrameImages(const Rig& rig, int frame) {
  std::vector<cv::Mat> images;
  images.reserve(rig.cameras.size());
  for (const Camera& c : rig.cameras) {
    const std::string who = "camera " + c.name;
    images.push_back(c.silhouettes.empty()
                         ? readColorImage(framePath(rig, c.images, frame), c.width, c.height, who)
                         : readGrayImage(framePath(rig, c.silhouettes, frame), c.width, c.height,
                                         who));
  }
  return images;
}

std::vector<std::vector<cv::Mat>> readBackgrounds(const Rig& rig) {
  std::vector<std::vector<cv::Mat>> backgrounds(rig.cameras.size());
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    const Camera& c = rig.cameras[i];
    if (!c.silhouettes.empty()) continue;
    backgrounds[i] = readBackgroundFrames(resolvePath(rig.base_dir, c.background), c.width,
                                          c.height, "camera " + c.name + " (background)");
  }
  return backgrounds;
}

std::vector<cv::Mat> readDepthFrame(const DepthRig& rig, int frame) {
  std::vector<cv::Mat> raw;
  raw.reserve(rig.cameras.size());
  for (const DepthCamera& dc : rig.cameras)
    raw.push_back(readDepthImage(depthFramePath(rig, dc, frame), dc.camera.width,
                                 dc.camera.height, "depth camera " + dc.camera.name));
  return raw;
}

}  // namespace topopose::io
