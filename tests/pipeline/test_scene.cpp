// A subject in a room, seen by one depth sensor (an organized cloud in the
// sensor's frame, as a Kinect gives): CloudVoxelizer drops the room's
// planes, sets aside what the edge of the view cuts, and voxelises the
// largest subject left in a box of its own; FramePipeline labels it.
#include "scene.h"

#include "topopose/hull/cloud_voxelizer.h"
#include "topopose/io/model_io.h"
#include "topopose/pipeline/frame_pipeline.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

using namespace topopose;
using topopose::test::roomWithAPerson;
using topopose::test::Scene;
using V = Eigen::Vector3d;

namespace {

bool inside(const std::pair<V, V>& box, const V& p, double margin = 0) {
  return (p.array() >= box.first.array() - margin).all() && (p.array() <= box.second.array() + margin).all();
}

}  // namespace

TEST(Scene, TheLargestSubjectTheViewDoesNotCutIsVoxelisedInItsOwnBox) {
  const Scene s = roomWithAPerson();
  hull::CloudVoxelizer vox;
  vox.setInputCloud(s.cloud);
  vox.setGridSize(100);
  vox.setDropPlanes(true);
  VoxelGrid scene;
  vox.compute(scene);  // no focus: the scene's volume
  EXPECT_EQ(vox.droppedPlanes(), 2);
  EXPECT_FALSE(vox.subjectBox());
  EXPECT_EQ(vox.subjects(), 0);

  vox.setFocusOnSubject(true);
  EXPECT_TRUE(vox.getFocusOnSubject());
  VoxelGrid focused;
  vox.compute(focused);
  ASSERT_TRUE(vox.subjectBox());
  const auto& box = *vox.subjectBox();
  // The person (but for the soles the floor took) is in the box; the ball
  // is a second, smaller subject; the cabinet, larger than both, is cut by
  // the edge of the view and is not taken.
  EXPECT_TRUE(inside(box, s.person.min(), 0.1)) << box.first.transpose() << " / " << s.person.min().transpose();
  EXPECT_TRUE(inside(box, s.person.max(), 0.1)) << box.second.transpose() << " / " << s.person.max().transpose();
  EXPECT_FALSE(inside(box, s.ball));
  EXPECT_EQ(vox.subjects(), 2);
  // The subject gets the grid's resolution, not the room's.
  EXPECT_LT(focused.voxelSize(), 0.5 * scene.voxelSize());
  EXPECT_LE(focused.dims().maxCoeff(), 100);

  // The same frame with that box as a crop box: the box is the volume and
  // there is no focus. (The planes are then fitted on the box's points, with
  // its smaller voxel as their distance, so a few voxels differ.)
  vox.setCropBox(box.first, box.second);
  VoxelGrid cropped;
  vox.compute(cropped);
  EXPECT_FALSE(vox.subjectBox());
  EXPECT_EQ(cropped.dims(), focused.dims());
  EXPECT_NEAR(static_cast<double>(cropped.count()), static_cast<double>(focused.count()),
              0.01 * static_cast<double>(focused.count()));
}

// The pipeline gets the person, whole and alone, at the grid's resolution.
// (Whether its labels are right is another matter: one depth view of a whole
// body, carved 0.3 m deep, gives a slab whose skeleton grows side branches,
// and this frame's head lands 0.2-0.4 m low at thicknesses 0.15-0.3.)
TEST(Scene, ThePipelineGetsThePersonAlone) {
  const Scene s = roomWithAPerson();
  hull::CloudVoxelizer vox;
  vox.setInputCloud(s.cloud);
  vox.setGridSize(100);
  vox.setThickness(0.3);
  vox.setDropPlanes(true);
  vox.setFocusOnSubject(true);

  pipeline::FramePipeline labeller;
  labeller.setModel(io::readModel("human", io::modelSearchDirs(TOPOPOSE_DATA_DIR)));
  pipeline::FrameParameters p;
  p.matching.up = V(0, -1, 0);  // the sensor's up
  labeller.setParameters(p);
  pipeline::FrameStages stages;
  const FrameResult r = labeller.process(vox, &stages);  // the voxelizer's hull, cloud_closings
  for (const auto& h : r.hypotheses) EXPECT_EQ(h.name.rfind("closing 0", 0), 0u) << h.name;
  EXPECT_NE(r.message.find("large plane(s) dropped"), std::string::npos) << r.message;
  ASSERT_TRUE(r.grid);
  EXPECT_NE(r.reason, AbortReason::HullTouchesBorder) << r.message;
  EXPECT_NE(r.reason, AbortReason::EmptyHull) << r.message;
  EXPECT_EQ(r.dropped_components, 0u) << "the ball is outside the subject's box";
  const VoxelGrid& used = stages.hull;
  auto holds = [&used](const V& p) {
    const Eigen::Vector3i c = used.toVoxel(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (used.get(c.x() + dx, c.y() + dy, c.z() + dz)) return true;
    return false;
  };
  for (const auto& [name, at] : s.truth) EXPECT_TRUE(holds(at)) << name;
  EXPECT_LT(used.voxelSize(), 0.025);  // a 2.05 m box at grid 100
}
