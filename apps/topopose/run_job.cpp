#include "run_job.h"

#include "render_plugin.h"
#include "track_job.h"

#include "topopose/common/error.h"
#include "topopose/io/result_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/volume_io.h"

#include <atomic>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace topopose::app {

BatchReport runJob(const PipelineInput& input, const PipelineOptions& options,
                   const BatchOptions& batch, const std::string& frame_range) {
    const Pipeline pipeline(input, options);
    if (!batch.quiet && !pipeline.caution().empty())
      std::cerr << "topopose run: note: " << pipeline.caution() << "\n";
    std::vector<int> frames = pipeline.frames();
    if (!frame_range.empty()) {
      const auto [a, b] = io::parseFrameRange(frame_range, "--frames");
      const std::string have = "the capture's frames are " + std::to_string(frames.front()) +
                               ".." + std::to_string(frames.back()) + " (" +
                               std::to_string(frames.size()) + " frames)";
      // A range cut silently would be a run of other frames than asked for.
      if (a < frames.front() || b > frames.back())
        throw InputError("--frames " + frame_range + ": beyond the capture: " + have);
      std::vector<int> kept;
      for (int f : frames)
        if (f >= a && f <= b) kept.push_back(f);
      if (kept.empty()) throw InputError("--frames " + frame_range + ": no frame in it: " + have);
      frames = kept;
    }
    BatchOptions with_settings = batch;
    with_settings.settings = [&pipeline](int frame) { return pipeline.settings(frame); };

    std::atomic<bool> render_ok{options.snapshots};
    const auto snapshot = [&](const FrameResult& r, const FrameStages& stages) {
      if (!render_ok) return;
      render::Scene scene = render::sceneOf(r, pipeline.up());
      if (stages.hull.size() > 0) scene.hull = &stages.hull;
      if (stages.skeleton.size() > 0) scene.skeleton = &stages.skeleton;
      render::SnapshotOptions so;
      so.views = {"front", "side"};
      so.width = 1200;
      so.height = 700;
      const fs::path png = fs::path(batch.out_dir) / "snapshots" / (std::to_string(r.frame) + ".png");
      try {
        drawSnapshot(scene, so, png.string());
      } catch (const InputError& e) {
        if (render_ok.exchange(false)) std::cerr << "topopose run: no snapshots: " << e.what() << "\n";
      }
    };
    const auto process = [&](int frame) {
      FrameStages stages;
      const bool keep = options.save_stages || options.snapshots;
      FrameResult r = pipeline.process(frame, keep ? &stages : nullptr);
      const fs::path out(batch.out_dir);
      if (options.save_stages && stages.hull.size() > 0) {
        const fs::path dir = out / "stages" / std::to_string(frame);
        io::writeVolume(stages.hull, (dir / "hull.pcd").string());
        // An aborted frame may have a hull and no skeleton.
        if (stages.skeleton.size() > 0)
          io::writeVolume(stages.skeleton, (dir / "skeleton.pcd").string());
      }
      snapshot(r, stages);
      return r;
    };
    const BatchReport report = runBatch(frames, process, with_settings);
    // The sequence pass needs every frame: not on a shard (topopose track
    // runs it after them), not on an interrupted run.
    if (options.track && batch.shard_count == 1 && !report.interrupted) {
      TrackRequest request;
      request.model = options.model;
      request.options.max_gap = options.track_max_gap;
      const TrackSummary t = trackRun(batch.out_dir, request);
      if (!batch.quiet)
        std::cerr << "topopose run: sequence pass: " << trackLine(t) << " ("
                  << batch.out_dir << "/track.json)\n";
      // Their pictures showed the labels before the pass: drawn again, with
      // the stages when they were saved, else with those of the frame
      // processed again (the same hull and skeleton: a frame's stages do
      // not depend on the run; it costs one frame per picture).
      if (render_ok && !t.changed_frames.empty() && !batch.quiet)
        std::cerr << "topopose run: drawing again the " << t.changed_frames.size()
                  << " picture(s) the sequence pass relabelled\n";
      for (int frame : t.changed_frames) {
        if (!render_ok) break;
        const fs::path frame_file = fs::path(batch.out_dir) / "frames" / (std::to_string(frame) + ".json");
        const FrameResult r = io::readResult(frame_file.string());
        FrameStages stages;
        const fs::path dir = fs::path(batch.out_dir) / "stages" / std::to_string(frame);
        try {
          if (options.save_stages && fs::exists(dir / "hull.pcd")) {
            stages.hull = io::readVolume((dir / "hull.pcd").string());
            if (fs::exists(dir / "skeleton.pcd"))
              stages.skeleton = io::readVolume((dir / "skeleton.pcd").string());
          } else {
            pipeline.process(frame, &stages);
          }
        } catch (const InputError&) {
          stages = FrameStages{};  // the tree and labels alone
        }
        snapshot(r, stages);
      }
    }
    return report;
}

}  // namespace topopose::app
