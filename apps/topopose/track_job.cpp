#include "track_job.h"

#include "batch.h"
#include "model_spec.h"

#include "topopose/common/error.h"
#include "topopose/io/files.h"
#include "topopose/io/result_io.h"
#include "topopose/sequence/identity_tracking.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace fs = std::filesystem;

namespace topopose::app {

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
  const sequence::TrackReport report = sequence::trackIdentities(results, tree, options);
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const sequence::FrameTrack& t = report.frames[i];
    if (t.changed)
      io::writeResult(
          results[i],
          (fs::path(out_dir) / "frames" / (std::to_string(results[i].frame) + ".json")).string());
    frames.push_back(
        {{"frame", t.frame}, {"changed", t.changed}, {"swapped", t.swapped}, {"why", t.why}});
  }
  nlohmann::ordered_json j;
  j["model"] = tree.name;
  j["max_gap"] = options.max_gap;
  j["facing_weight"] = options.facing_weight;
  j["velocity"] = options.velocity;
  j["front"] = options.front ? nlohmann::ordered_json::array(
                                   {options.front->x(), options.front->y(), options.front->z()})
                             : nlohmann::ordered_json(nullptr);
  j["frames"] = static_cast<int>(results.size());
  j["changed"] = report.changed;
  j["segments"] = report.segments;
  j["per_frame"] = frames;
  io::writeJsonFile(j, (fs::path(out_dir) / "track.json").string());
  TrackSummary summary{static_cast<int>(results.size()), report.changed, report.segments, {}};
  for (std::size_t i = 0; i < results.size(); ++i)
    if (report.frames[i].changed) summary.changed_frames.push_back(results[i].frame);
  return summary;
}

}  // namespace topopose::app
