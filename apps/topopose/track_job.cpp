#include "track_job.h"

#include "batch.h"
#include "model_spec.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/result_io.h"
#include "topopose/sequence/identity_tracking.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>

namespace fs = std::filesystem;

namespace topopose::app {

namespace {
// Whether the pass moved a frame's parts: what it made of the frame differs
// from what an earlier pass had made (from the matching's output, the first time).
bool movedParts(const std::optional<TrackInfo>& before, const TrackInfo& now) {
  if (!before) return now.changed;
  return before->swapped != now.swapped || before->labelling != now.labelling ||
         before->lifted != now.lifted;
}
}  // namespace

std::string trackLine(const TrackSummary& s) {
  return std::to_string(s.changed) + " frame(s) changed (" +
         std::to_string(s.changed - s.lifted) + " with sides swapped or another labelling, " +
         std::to_string(s.relabelled) + " of them another labelling; " +
         std::to_string(s.lifted) + " ambiguous frame(s) lifted), " + std::to_string(s.jumps) +
         " frame(s) with a jump, " + std::to_string(s.segments) + " segment(s)";
}

TrackSummary trackRun(const std::string& out_dir, const TrackRequest& request) {
  std::vector<FrameResult> results = readResults(out_dir);
  std::string name = request.model;
  if (name.empty())
    for (const FrameResult& r : results)
      if (!r.model.empty()) {
        name = r.model;
        break;
      }
  if (name.empty()) throw InputError(out_dir + ": the results name no model: give --model");
  const ModelTree tree = loadModel(name);
  sequence::TrackOptions options = request.options;
  if (!request.front_given) options.front = settingVector(results, "front");
  if (const auto up = settingVector(results, "up")) options.up = *up;
  const Eigen::Vector3d up = options.up.normalized();
  if (request.front_given && options.front &&
      !((*options.front - options.front->dot(up) * up).norm() > 1e-6))
    throw InputError("--front: expected a direction across up (where the subject faces)");
  // What each frame said of the pass before (its `track`), to rewrite only
  // the frames it changes now.
  std::map<int, std::optional<TrackInfo>> before;
  for (const FrameResult& r : results) before[r.frame] = r.track;
  const sequence::TrackReport report = sequence::trackIdentities(results, tree, options);
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const sequence::FrameTrack& t = report.frames[i];
    if (before[results[i].frame] != results[i].track)
      io::writeResult(
          results[i],
          (fs::path(out_dir) / "frames" / (std::to_string(results[i].frame) + ".json")).string());
    frames.push_back({{"frame", t.frame},
                      {"labelling", t.labelling},
                      {"changed", t.changed},
                      {"lifted", t.lifted},
                      {"swapped", t.swapped},
                      {"jumps", t.jumps},
                      {"why", t.why}});
  }
  nlohmann::ordered_json j;
  j["model"] = tree.name;
  j["max_gap"] = options.max_gap;
  j["facing_weight"] = options.facing_weight;
  j["velocity"] = options.velocity;
  j["alignment_weight"] = options.alignment_weight;
  j["lift_margin"] = options.lift_margin;
  j["jump"] = options.jump;
  j["front"] = options.front ? nlohmann::ordered_json::array(
                                   {options.front->x(), options.front->y(), options.front->z()})
                             : nlohmann::ordered_json(nullptr);
  j["frames"] = static_cast<int>(results.size());
  j["changed"] = report.changed;
  j["relabelled"] = report.relabelled;
  j["lifted"] = report.lifted;
  j["jumps"] = report.jumps;
  j["segments"] = report.segments;
  j["per_frame"] = frames;
  io::writeJsonFile(j, (fs::path(out_dir) / "track.json").string());
  // A frame lifted (or no longer) changed status: the counts follow.
  writeSummary(out_dir);
  TrackSummary summary;
  summary.frames = static_cast<int>(results.size());
  summary.changed = report.changed;
  summary.relabelled = report.relabelled;
  summary.lifted = report.lifted;
  summary.jumps = report.jumps;
  summary.segments = report.segments;
  for (std::size_t i = 0; i < results.size(); ++i)
    if (movedParts(before[results[i].frame], report.frames[i]))
      summary.changed_frames.push_back(results[i].frame);
  return summary;
}

}  // namespace topopose::app
