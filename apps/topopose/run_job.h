/** \file run_job.h
 * \brief A pipeline run over the frames of a capture, as `topopose run`
 * and `topopose demo` do it: results, stages and snapshots in the output
 * folder, in parallel, resumable and shardable.
 */
#pragma once

#include "batch.h"
#include "pipeline.h"

#include <string>

namespace topopose::app {

/** \brief Runs the pipeline over the input's frames (only A..B when
 * frame_range is "A:B"); OUT/stages and OUT/snapshots when the options ask. */
BatchReport runJob(const PipelineInput& input, const PipelineOptions& options,
                   const BatchOptions& batch, const std::string& frame_range = "");

}  // namespace topopose::app
