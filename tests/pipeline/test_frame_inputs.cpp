// pipeline::FramePipeline from each kind of input: a hull source given
// silhouettes or depth images labels the frame as its hull does; a skeleton
// and a data tree are labelled as the winner they came from; a source that
// cannot make its hull gives an aborted frame, not an exception.
#include "topopose/pipeline/frame_pipeline.h"

#include "test_support.h"
#include "topopose/common/error.h"
#include "topopose/hull/depth_hull.h"
#include "topopose/hull/visual_hull.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/frame_io.h"
#include "topopose/io/model_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/pipeline/grid_fit.h"
#include "topopose/synth/capture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace topopose;

ModelTree human() { return io::readModel("human", io::modelSearchDirs(TOPOPOSE_DATA_DIR)); }

// The same labels, confidences and distance (timings and hypotheses aside).
void expectSameLabels(const FrameResult& a, const FrameResult& b) {
  EXPECT_EQ(a.status(), b.status());
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.confidence, b.confidence);
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    EXPECT_EQ(a.parts[i].name, b.parts[i].name);
    EXPECT_EQ(a.parts[i].position, b.parts[i].position) << a.parts[i].name;
  }
  EXPECT_EQ(a.missing, b.missing);
}

// The same part, or its mirror (one symmetric group of the model).
bool sameOrMirror(const ModelTree& model, const std::string& a, const std::string& b) {
  if (a == b) return true;
  for (const auto& group : model.symmetric) {
    auto in = [&](const std::string& n) {
      return std::find(group.begin(), group.end(), model.partIndex(n)) != group.end();
    };
    if (in(a) && in(b)) return true;
  }
  return false;
}

// A synthetic capture of a few random human poses, written once.
std::string capture(bool depth) {
  const std::string dir = test::scratchDir(depth ? "inputs-depth" : "inputs-views");
  synth::CaptureOptions o;
  o.poses = 3;
  o.seed = 5;
  o.width = 320;
  o.height = 240;
  o.progress = false;
  if (depth) o.depth_cameras = 4;
  synth::writeCapture(o, dir);
  return dir;
}

// The silhouette capture's rig, a visual hull source on it at grid 64 and a
// labeller of the human.
struct Views {
  Rig rig = io::readRig(capture(false) + "/rig.yaml");
  hull::VisualHullSource src;
  pipeline::FramePipeline labeller;
  Views() {
    src.setRig(rig);
    src.setGridSize(64);
    labeller.setModel(human());
  }
};

}  // namespace

TEST(FrameInputs, SilhouettesThroughTheSourceLabelAsTheirHull) {
  Views v;
  auto& [rig, src, labeller] = v;
  int matched = 0;
  for (int f = 0; f < 3; ++f) {
    src.setFrameImages(io::readFrameImages(rig, f));
    VoxelGrid hull;
    src.compute(hull);
    const FrameResult from_hull = labeller.process(hull);
    const FrameResult from_source = labeller.process(src);
    expectSameLabels(from_source, from_hull);
    EXPECT_EQ(from_source.hypotheses.size(), from_hull.hypotheses.size());
    ASSERT_TRUE(from_source.grid);
    EXPECT_EQ(from_source.grid->dims, hull.dims());
    EXPECT_EQ(from_source.timings_ms.count("hull"), 1u);
    matched += from_source.matched;
  }
  EXPECT_GE(matched, 2) << "the synthetic poses are easy: most must match";
}

TEST(FrameInputs, DepthImagesThroughTheSourceLabelAsTheirHull) {
  const std::string dir = capture(true);
  const DepthRig rig = io::readDepthRig(dir + "/depth_rig.yaml");
  pipeline::FramePipeline labeller;
  labeller.setModel(human());
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  src.setGridSize(64);
  for (int f = 0; f < 3; ++f) {
    src.setDepthImages(io::readDepthFrame(rig, f));
    VoxelGrid hull;
    src.compute(hull);
    expectSameLabels(labeller.process(src), labeller.process(hull));
  }
}

TEST(FrameInputs, ASourceThatCannotMakeItsHullIsAnAbortedFrame) {
  const std::string dir = capture(true);
  DepthRig rig = io::readDepthRig(dir + "/depth_rig.yaml");
  rig.auto_volume = true;  // {auto: nearest}: the volume from the nearest blob
  rig.auto_size = 2.5;
  hull::DepthHullSource src;
  src.setDepthRig(rig);
  std::vector<cv::Mat> nothing;  // every camera sees no return
  for (const DepthCamera& c : rig.cameras)
    nothing.push_back(cv::Mat::zeros(c.camera.height, c.camera.width, CV_16U));
  src.setDepthImages(nothing);
  pipeline::FramePipeline labeller;
  labeller.setModel(human());
  const FrameResult r = labeller.process(src);  // the source's InputError, as a result
  EXPECT_FALSE(r.matched);
  EXPECT_FALSE(r.partial);
  EXPECT_EQ(r.reason, AbortReason::InputError);
  EXPECT_NE(r.message.find("no foreground"), std::string::npos) << r.message;
  EXPECT_EQ(r.model, "human");
  EXPECT_EQ(r.timings_ms.count("hull"), 1u);
  // A misuse (no depth rig) is the caller's error, thrown as it is.
  hull::DepthHullSource no_rig;
  EXPECT_THROW(labeller.process(no_rig), std::logic_error);
}

TEST(FrameInputs, TheWinnersSkeletonAndTreeAreLabelledAsTheFrame) {
  Views v;
  auto& [rig, src, labeller] = v;
  int compared = 0;
  for (int f = 0; f < 3; ++f) {
    src.setFrameImages(io::readFrameImages(rig, f));
    pipeline::FrameStages stages;
    const FrameResult r = labeller.process(src, &stages);
    if (!r.tree || r.reason == AbortReason::HullTouchesBorder) continue;
    ++compared;
    // The stages are the winner's post-processed hull and skeleton: its trees
    // again, and the same one chosen.
    const FrameResult from_skeleton = labeller.processSkeleton(stages.hull, stages.skeleton);
    expectSameLabels(from_skeleton, r);
    EXPECT_EQ(from_skeleton.timings_ms.count("thinning"), 0u) << "no thinning was run";
    // The winner's tree alone (what `topopose match` is given).
    const FrameResult from_tree = labeller.processTree(*r.tree);
    expectSameLabels(from_tree, r);
    EXPECT_TRUE(from_tree.hypotheses.empty());
    EXPECT_EQ(from_tree.timings_ms.count("matching"), 1u);
  }
  EXPECT_GE(compared, 2);
}

// check_grid: the frame labelled again on a coarser hull; what is reported is
// what the plain run reports, less the extremities the coarse labelling puts
// elsewhere (cross-checked here with the coarse labelling itself).
TEST(FrameInputs, ACheckGridKeepsOnlyTheExtremitiesBothGridsPutAlike) {
  Views v;
  auto& [rig, src, labeller] = v;
  src.setGridSize(100);
  pipeline::FramePipeline checked;
  checked.setModel(human());
  pipeline::FrameParameters p;
  p.check_grid = 32;
  checked.setParameters(p);
  pipeline::FrameParameters bad = p;
  bad.check_grid = 2;  // below the grid's range: refused, the parameters kept
  EXPECT_THROW(checked.setParameters(bad), InputError);
  bad = p;
  bad.check_tolerance = 0;
  EXPECT_THROW(checked.setParameters(bad), InputError);
  EXPECT_EQ(checked.getParameters().check_grid, 32);
  const ModelTree& model = labeller.getModel();
  auto alike = [&model](const std::string& a, const std::string& b) { return sameOrMirror(model, a, b); };
  const auto degree = model.degrees();
  auto isEnd = [&](const std::string& name) {
    return degree[static_cast<std::size_t>(model.partIndex(name))] == 1;
  };
  int kept = 0, dropped = 0;  // extremities the check confirmed, and not
  for (int f = 0; f < 3; ++f) {
    src.setFrameImages(io::readFrameImages(rig, f));
    const FrameResult plain = labeller.process(src);
    const FrameResult r = checked.process(src);
    EXPECT_EQ(src.getGridSize(), 100) << "the source's grid is restored";
    src.setGridSize(32);
    const FrameResult coarse = labeller.process(src);
    src.setGridSize(100);
    EXPECT_EQ(r.timings_ms.count("check"), 1u);
    ASSERT_TRUE(r.grid && plain.grid);
    EXPECT_EQ(r.grid->dims, plain.grid->dims) << "the frame's own grid is reported";
    if (!(plain.matched || plain.partial)) {
      EXPECT_EQ(r.status(), std::string(plain.status()));
      continue;
    }
    EXPECT_LE(r.matched, plain.matched);
    double extent = 0;
    for (const auto& a : plain.parts)
      for (const auto& b : plain.parts)
        if (isEnd(a.name) && isEnd(b.name)) extent = std::max(extent, (a.position - b.position).norm());
    for (const auto& part : plain.parts) {
      bool confirmed = false;  // the coarse labelling puts it (or its mirror) within 15%
      for (const auto& c : coarse.parts)
        confirmed = confirmed || (alike(c.name, part.name) &&
                                  (c.position - part.position).norm() <= 0.15 * extent);
      if (!(coarse.matched || coarse.partial)) confirmed = false;
      bool reported = false;
      for (const auto& q : r.parts)
        if (q.name == part.name) {
          reported = true;
          EXPECT_EQ(q.position, part.position);
        }
      EXPECT_EQ(reported, !isEnd(part.name) || confirmed) << "frame " << f << ": " << part.name;
      if (isEnd(part.name)) ++(confirmed ? kept : dropped);
      if (isEnd(part.name) && !confirmed) {
        EXPECT_FALSE(r.matched) << "frame " << f << ": a dropped extremity makes it partial";
        EXPECT_NE(std::find(r.missing.begin(), r.missing.end(), part.name), r.missing.end()) << part.name;
        EXPECT_NE(r.message.find("check_grid"), std::string::npos) << r.message;
      }
    }
  }
  // Both ways are seen on these frames (a grid of 32 is coarse enough to
  // move some labels): the check keeps some and drops some.
  EXPECT_GE(kept, 1);
  EXPECT_GE(dropped, 1);
}

// fit_grid (`--grid auto`): the grid follows the subject, not the volume.
// The same frames in the rig's volume and in a room twice as large, each
// first at grid 64: in the room the limbs come out too thin, so the frame is
// made again on a grid about twice as fine, and both get voxels of about the
// same size (a fixed grid would double them) and extremities within a few
// voxels of each other. The grid of each is the one fittedGrid gives for the
// first labelling's tree.
TEST(FrameInputs, AGridFittedToTheSubjectIsTheSameInARoomTwiceAsLarge) {
  Views v;
  auto& [rig, src, labeller] = v;
  Rig room = rig;
  const Eigen::Vector3d centre = 0.5 * (rig.volume_min + rig.volume_max);
  room.volume_min = centre + 2.0 * (rig.volume_min - centre);
  room.volume_max = centre + 2.0 * (rig.volume_max - centre);
  hull::VisualHullSource in_room;
  in_room.setRig(room);
  in_room.setGridSize(64);
  pipeline::FramePipeline fitted;
  fitted.setModel(human());
  pipeline::FrameParameters p;
  p.fit_grid = true;
  fitted.setParameters(p);
  int labelled = 0;
  for (int f = 0; f < 3; ++f) {
    const auto images = io::readFrameImages(rig, f);
    src.setFrameImages(images);
    in_room.setFrameImages(images);
    const FrameResult a = fitted.process(src);
    const FrameResult b = fitted.process(in_room);
    EXPECT_EQ(src.getGridSize(), 64) << "the source's own grid is restored";
    EXPECT_EQ(in_room.getGridSize(), 64);
    ASSERT_TRUE(a.grid && b.grid);
    for (auto* s : {&src, &in_room}) {
      const FrameResult first = labeller.process(*s);  // at 64, not fitted
      ASSERT_TRUE(first.tree && first.grid);
      const double radius =
          pipeline::endLimbRadius(*first.tree, first.grid->voxel_size).value_or(0) / first.grid->voxel_size;
      const FrameResult& r = s == &src ? a : b;
      EXPECT_EQ(r.grid->first_grid, 64);
      EXPECT_DOUBLE_EQ(r.grid->limb_radius, radius);
      EXPECT_EQ(r.grid->dims.maxCoeff(), pipeline::fittedGrid(64, radius)) << "frame " << f;
    }
    EXPECT_LT(b.grid->limb_radius, pipeline::kThinLimbs) << "frame " << f;
    EXPECT_EQ(b.timings_ms.count("first"), 1u);
    EXPECT_NEAR(b.grid->voxel_size / a.grid->voxel_size, 1.0, 0.2) << "frame " << f;
    EXPECT_EQ(a.status(), std::string(b.status())) << "frame " << f;
    if (!a.matched) continue;
    ++labelled;
    const auto degree = labeller.getModel().degrees();
    for (const auto& part : a.parts) {
      // The extremities (junctions such as the neck move along the skeleton
      // with the lattice).
      if (degree[static_cast<std::size_t>(labeller.getModel().partIndex(part.name))] != 1) continue;
      bool near = false;
      for (const auto& q : b.parts)
        near = near || (sameOrMirror(labeller.getModel(), q.name, part.name) &&
                        (q.position - part.position).norm() <= 3 * b.grid->voxel_size);
      EXPECT_TRUE(near) << "frame " << f << ": " << part.name;
    }
  }
  EXPECT_GE(labelled, 2);
}
