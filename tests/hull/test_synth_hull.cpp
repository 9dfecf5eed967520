// Visual hulls of synthetic subjects (synth module): ground truth known exactly.
#include "topopose/hull/postprocess.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/synth/synth.h"

#include <gtest/gtest.h>

using namespace topopose;

namespace {

struct Truth {
  std::vector<std::uint8_t> inside;       // voxel centre inside the subject
  std::vector<std::uint8_t> deep_inside;  // ... and so are points a margin away in 14 directions
};

Truth truthOf(const synth::Subject& s, const VoxelGrid& g, double margin) {
  Truth t;
  t.inside.assign(g.size(), 0);
  t.deep_inside.assign(g.size(), 0);
  std::vector<Eigen::Vector3d> dirs;
  for (int a = 0; a < 3; ++a)
    for (int sgn : {-1, 1}) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[a] = sgn;
      dirs.push_back(d);
    }
  for (int x : {-1, 1})
    for (int y : {-1, 1})
      for (int z : {-1, 1}) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = g.toWorld(i);
    if (!s.contains(p)) continue;
    t.inside[i] = 1;
    bool deep = true;
    for (const auto& d : dirs)
      if (!s.contains(p + margin * d)) {
        deep = false;
        break;
      }
    t.deep_inside[i] = deep ? 1 : 0;
  }
  return t;
}

// The largest footprint of a pixel in the volume: a centre farther than
// this inside the subject projects into a pixel whose centre ray hits it.
double pixelFootprint(const Rig& rig) {
  double m = 0;
  for (const Camera& c : rig.cameras)
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? rig.volume_max.x() : rig.volume_min.x(),
                                   (k & 2) ? rig.volume_max.y() : rig.volume_min.y(),
                                   (k & 4) ? rig.volume_max.z() : rig.volume_min.z());
      m = std::max(m, (corner - c.center()).norm() / std::min(c.K(0, 0), c.K(1, 1)));
    }
  return m;
}

#ifdef TOPOPOSE_SANITIZED
constexpr int kGrid = 40;
#else
constexpr int kGrid = 64;
#endif

}  // namespace

TEST(SynthHull, NoFalseNegativesAndLessExtraVolumeWithMoreCameras) {
  const Eigen::AlignedBox3d vol = synth::defaultVolume(synth::SubjectKind::Human);
  for (const char* preset : {"rest", "random"}) {
    synth::PoseOptions pose;
    pose.preset = preset;
    const synth::Subject subject = synth::makeSubject(synth::SubjectKind::Human, pose, 5);
    std::vector<std::size_t> extra;
    Truth truth;
    for (int cams : {2, 4, 8}) {
      const Rig rig = synth::makeRingRig(cams, 640, 480, vol.min(), vol.max(), false);
      std::vector<cv::Mat> sil;
      for (const Camera& c : rig.cameras) sil.push_back(synth::renderSilhouette(subject, c));
      hull::VisualHullSource src;
      src.setRig(rig);
      src.setGridSize(kGrid);
      src.setSilhouettes(sil);
      VoxelGrid g;
      src.compute(g);
      if (truth.inside.empty()) truth = truthOf(subject, g, 1.5 * pixelFootprint(rig));
      std::size_t fn = 0, fn_deep = 0, inside = 0, ex = 0;
      for (std::size_t i = 0; i < g.size(); ++i) {
        inside += truth.inside[i];
        if (truth.inside[i] && !g[i]) ++fn;
        if (truth.deep_inside[i] && !g[i]) ++fn_deep;
        if (g[i] && !truth.inside[i]) ++ex;
      }
      ASSERT_GT(inside, 200u);  // ~300 at grid 40, ~1170 at 64
      EXPECT_EQ(fn_deep, 0u) << preset << ", " << cams << " cameras";
      // At the surface a centre can fall in a pixel whose centre ray just misses.
      EXPECT_LT(fn, inside / 25) << preset << ", " << cams << " cameras";
      extra.push_back(ex);
      std::printf("%s, %d cameras: %zu voxels inside, %zu extra, %zu missed at the surface\n",
                  preset, cams, inside, ex, fn);
    }
    EXPECT_GT(extra[0], extra[1]) << preset;
    EXPECT_GT(extra[1], extra[2]) << preset;
  }
}

TEST(SynthHull, HandOnHipTunnelIsClosedByTheDefaultPostprocessing) {
  const Eigen::AlignedBox3d vol = synth::defaultVolume(synth::SubjectKind::Human);
  synth::PoseOptions pose;
  pose.preset = "hand_on_hip";
  const synth::Subject subject = synth::makeSubject(synth::SubjectKind::Human, pose, 1);
  const Rig rig = synth::makeRingRig(8, 640, 480, vol.min(), vol.max(), false);
  std::vector<cv::Mat> sil;
  for (const Camera& c : rig.cameras) sil.push_back(synth::renderSilhouette(subject, c));
  hull::VisualHullSource src;
  src.setRig(rig);
  src.setGridSize(kGrid);
  src.setSilhouettes(sil);
  VoxelGrid g;
  src.compute(g);
  const hull::HullReport r = hull::postprocessHull(g);
  EXPECT_FALSE(r.empty);
  EXPECT_FALSE(r.touches_border);
  EXPECT_EQ(g.dims(), VoxelGrid::fromBox(vol.min(), vol.max(), kGrid).dims() +
                          Eigen::Vector3i::Constant(4));
  // Every voxel of the raw hull is kept (closing only adds).
  VoxelGrid raw;
  src.compute(raw);
  const VoxelGrid padded = raw.padded(2);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (padded[i]) {
      ASSERT_TRUE(g[i]);
    }
}
