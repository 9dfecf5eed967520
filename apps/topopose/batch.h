/** \file batch.h
 * \brief Running a per-frame job over many frames: a thread pool, resumable
 * (frames whose result exists are skipped unless forced), shardable (every
 * N-th frame), with progress on stderr, atomic result files, a summary, and
 * a clean stop on Ctrl-C or SIGTERM (running frames finish, nothing is
 * half-written; the exit status tells which signal).
 */
#pragma once

#include "topopose/common/result.h"

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace topopose::app {

struct BatchOptions {
  std::string out_dir;  ///< results go to out_dir/frames/<frame>.json
  int threads = 0;      ///< 0: all cores
  bool force = false;   ///< recompute frames whose result already exists
  int shard_index = 0;  ///< this shard, 0-based: takes frames at positions k, k+N, ...
  int shard_count = 1;
  bool quiet = false;
  /** \brief The settings a frame's result is made with (empty: not checked).
   * A resumed run keeps an existing result only when its settings are these;
   * any other is refused (InputError naming what differs) unless `force`. */
  std::function<ResultSettings(int frame)> settings;
};

/** \brief "K/N" (1-based K, as in Slurm arrays: 1/4 .. 4/4) into a 0-based
 * index and a count; throws InputError when malformed. */
std::pair<int, int> parseShard(const std::string& text);

/** \brief The frames of this shard, in order. */
std::vector<int> shardFrames(const std::vector<int>& frames, int shard_index, int shard_count);

/** \brief Path of the result file of a frame. */
std::string resultPath(const std::string& out_dir, int frame);

struct BatchReport {
  int done = 0;       ///< computed in this run
  int skipped = 0;    ///< already had a result
  int retried = 0;    ///< had a result with an input error: computed again
  int matched = 0;    ///< among those computed
  int partial = 0;    ///< among those computed (the others were aborted)
  bool interrupted = false;
  int stop_signal = 0;  ///< the signal that stopped it (SIGINT, SIGTERM), when interrupted
};

/** \brief The exit status of a run that `report` describes: 0 when it ran to
 * the end, 128 + the signal when a signal stopped it (130 for SIGINT, 143
 * for SIGTERM, as a shell reports a process the signal killed). */
int exitStatus(const BatchReport& report);

/** \brief The line telling that a run was stopped and how to resume it. */
std::string stoppedMessage(const BatchReport& report);

/** \brief What differs between the settings of an existing result and this
 * run's ("grid 64 (this run: 100), model ..."; empty when they are equal). */
std::string settingsDifference(const ResultSettings& before, const ResultSettings& now);

/** \brief Calls `process(frame)` for every frame (in parallel), writes each
 * result atomically as soon as it is known, then writes out_dir/summary.json
 * over every result file of out_dir/frames (this run's and earlier ones').
 * A frame whose result exists is skipped (resume) unless `force`, or unless
 * that result is an input error (the file may be there now): it is tried
 * again. `process` must not throw for a bad frame: it returns an aborted result. */
BatchReport runBatch(const std::vector<int>& frames,
                     const std::function<FrameResult(int frame)>& process,
                     const BatchOptions& options);

/** \brief Every result of a run (the JSON files in out_dir/frames), sorted by frame;
 * InputError when there is none. */
std::vector<FrameResult> readResults(const std::string& out_dir);

/** \brief A direction [x, y, z] that the results' settings record under
 * `name` ("up", "front"); nullopt when none records one. */
std::optional<Eigen::Vector3d> settingVector(const std::vector<FrameResult>& results,
                                             const std::string& name);

/** \brief Writes out_dir/summary.json from the result files in out_dir/frames. */
void writeSummary(const std::string& out_dir);

}  // namespace topopose::app
