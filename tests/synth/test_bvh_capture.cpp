// Captures from real motion (CMU 131, 120 fps): the subject is centred per
// frame and the volume fitted to it, so that it holds every frame, the
// visual hull stays off its border and the voxels are small.
#include "topopose/io/bvh_io.h"
#include "topopose/synth/bvh_pose.h"
#include "topopose/synth/capture.h"

#include "carve.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace topopose;
using namespace topopose::synth;

namespace {


// Every `step`-th file frame; TOPOPOSE_BVH_TEST_STEP overrides it (12: all
// the frames of a 10 fps capture).
int testStep(int fallback) {
  const char* e = std::getenv("TOPOPOSE_BVH_TEST_STEP");
  return e && std::atoi(e) > 0 ? std::atoi(e) : fallback;
}

}  // namespace

TEST(BvhCaptureRealData, CmuClipsAreCentredInAFittedVolume) {
#if defined(TOPOPOSE_SANITIZED)
  const int step = testStep(240);
#else
  const int step = testStep(60);
#endif
  for (const char* clip : {"bvh/cmu_131_01.bvh", "bvh/cmu_131_02.bvh", "bvh/cmu_131_03.bvh"}) {
    TOPOPOSE_REQUIRE_SHARED_DATA(clip);
    // How far the root travels in the file: metres, hence per-frame centring.
    const io::Bvh bvh = io::readBvh(test::sharedData(clip));
    const int pelvis = findBvhJoint(bvh, "pelvis");
    Eigen::AlignedBox2d travel;
    travel.setEmpty();
    for (int f = 0; f < bvh.frame_count; f += 12) {
      const Eigen::Vector3d p = bvhJointPositions(bvh, f)[static_cast<std::size_t>(pelvis)];
      travel.extend(Eigen::Vector2d(p.x(), p.z()));
    }
    EXPECT_GT(travel.diagonal().norm(), 1.0) << clip;

    for (const bool nine : {false, true}) {
      SCOPED_TRACE(std::string(clip) + (nine ? " 9 views" : " 4 views"));
      const std::string dir = test::scratchDir(std::string(nine ? "9v" : "4v") + clip[12] + clip[13]);
      CaptureOptions o;
      o.kind = SubjectKind::Human;
      o.bvh = test::sharedData(clip);
      o.frame_step = step;
      o.cameras = nine ? 8 : 4;
      o.overhead = nine;
      o.progress = false;
      writeCapture(o, dir);
      carve::Capture cap = carve::readCapture(dir);
      const cv::Vec3d size = cap.vmax - cap.vmin;
      const double longest = std::max(size[0], std::max(size[1], size[2]));
      // About 1.5 m to the head's end site: a volume 1.6 - 2.0 m high, and
      // no wider than that (the walk itself is centred away).
      const double voxel = longest / 100;
      std::cout << clip << (nine ? " 9 views" : " 4 views") << ": volume " << size[0] << " x "
                << size[1] << " x " << size[2] << " m, voxel at grid 100: " << 100 * voxel
                << " cm\n";
      EXPECT_GT(voxel, 0.015);
      EXPECT_LT(voxel, 0.025);
      EXPECT_NEAR(longest, size[2], 1e-9) << "the height is the longest side";
      Eigen::AlignedBox3d all;
      all.setEmpty();
      const int frames = static_cast<int>(bvhKeptFrames(bvh.frame_count, step, 0).size());
      ASSERT_TRUE(std::filesystem::exists(dir + "/truth/" + std::to_string(frames - 1) + ".json"));
      ASSERT_FALSE(std::filesystem::exists(dir + "/truth/" + std::to_string(frames) + ".json"));
      for (int f = 0; f < frames; ++f) {
        const auto truth = carve::readTruth(dir + "/truth/" + std::to_string(f) + ".json");
        // Centred: the pelvis on the vertical axis of the volume's origin.
        EXPECT_NEAR(truth.at("pelvis")[0], 0.0, 1e-9);
        EXPECT_NEAR(truth.at("pelvis")[1], 0.0, 1e-9);
        const carve::Hull h = carve::carveFrame(cap, f, 100);
        ASSERT_GT(h.count(), 1000u) << "frame " << f;
        EXPECT_FALSE(h.touchesBorder()) << "frame " << f;
        for (const auto& [name, p] : truth) {
          for (int i = 0; i < 3; ++i) {
            EXPECT_GT(p[i], cap.vmin[i] + 0.05) << name << " frame " << f;
            EXPECT_LT(p[i], cap.vmax[i] - 0.05) << name << " frame " << f;
          }
          EXPECT_TRUE(h.nearOccupied(p)) << name << " frame " << f;
        }
        // The body as the cameras see it (the volume is fitted to the
        // subject's surface, not to its joints).
        for (int z = 0; z < h.dims[2]; ++z)
          for (int y = 0; y < h.dims[1]; ++y)
            for (int x = 0; x < h.dims[0]; ++x)
              if (h.at(x, y, z)) {
                const cv::Vec3d c = h.centre(x, y, z);
                all.extend(Eigen::Vector3d(c[0], c[1], c[2]));
              }
      }
      // As small as the margin allows: the hull spans the volume but for the
      // margin (and a voxel or two of the carving's lattice).
      for (int i = 0; i < 3; ++i) {
        EXPECT_LT(all.min()[i] - cap.vmin[i], kBvhVolumeMargin + 0.05) << "axis " << i;
        EXPECT_LT(cap.vmax[i] - all.max()[i], kBvhVolumeMargin + 0.05) << "axis " << i;
      }
    }
  }
}
