#include "run_job.h"

#include "track_job.h"

#include "topopose/common/error.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/volume_io.h"
#include "topopose/render/snapshot.h"

#include <atomic>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace topopose::app {

BatchReport runJob(const PipelineInput& input, const PipelineOptions& options,
                   const BatchOptions& batch, const std::string& frame_range) {
    const Pipeline pipeline(input, options);
    std::vector<int> frames = pipeline.frames();
    if (!frame_range.empty()) {
      const auto [a, b] = io::parseFrameRange(frame_range, "--frames");
      std::vector<int> kept;
      for (int f : frames)
        if (f >= a && f <= b) kept.push_back(f);
      frames = kept;
    }
    if (frames.empty())
      throw InputError("no frame to run (check the silhouette patterns of the rig, or --frames)");

    std::atomic<bool> render_ok{options.snapshots};
    const auto process = [&](int frame) {
      FrameStages stages;
      const bool keep = options.save_stages || options.snapshots;
      FrameResult r = pipeline.process(frame, keep ? &stages : nullptr);
      const fs::path out(batch.out_dir);
      if (options.save_stages && stages.hull.size() > 0) {
        const fs::path dir = out / "stages" / std::to_string(frame);
        io::writeVolume(stages.hull, (dir / "hull.pcd").string());
        io::writeVolume(stages.skeleton, (dir / "skeleton.pcd").string());
      }
      if (render_ok) {
        render::Scene scene = render::sceneOf(r, pipeline.up());
        if (stages.hull.size() > 0) scene.hull = &stages.hull;
        if (stages.skeleton.size() > 0) scene.skeleton = &stages.skeleton;
        render::SnapshotOptions so;
        so.views = {"front", "side"};
        so.width = 1200;
        so.height = 700;
        try {
          render::renderSnapshot(scene, so, (out / "snapshots" / (std::to_string(frame) + ".png")).string());
        } catch (const InputError& e) {
          if (render_ok.exchange(false))
            std::cerr << "topopose run: no snapshots: " << e.what() << "\n";
        }
      }
      return r;
    };
    const BatchReport report = runBatch(frames, process, batch);
    // The sequence pass needs every frame: not on a shard (topopose track
    // runs it after them), not on an interrupted run.
    if (options.track && batch.shard_count == 1 && !report.interrupted) {
      const TrackSummary t = trackRun(batch.out_dir, options.model, options.track_max_gap);
      if (!batch.quiet)
        std::cerr << "topopose run: left/right kept through the take: " << t.changed
                  << " frame(s) relabelled (" << batch.out_dir << "/track.json)\n";
    }
    return report;
}

}  // namespace topopose::app
