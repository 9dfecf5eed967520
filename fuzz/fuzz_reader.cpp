// libFuzzer target for one file reader, chosen at compile time by
// TOPOPOSE_FUZZ_READER: the input bytes become a file that the reader parses.
// Bad input must end in topopose::InputError, never in a crash or a hang.
#include "topopose/common/error.h"
#include "topopose/io/bvh_io.h"
#include "topopose/io/cloud_io.h"
#include "topopose/io/depth_rig_io.h"
#include "topopose/io/image_io.h"
#include "topopose/io/model_io.h"
#include "topopose/io/result_io.h"
#include "topopose/io/rig_io.h"
#include "topopose/io/tree_io.h"
#include "topopose/io/truth_io.h"
#include "topopose/io/volume_io.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

const std::string& scratchFile() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    // The extension chooses the parser where the readers go by it (.pcd,
    // .ply); images and the rest are recognised by their content.
    return std::string(dir ? dir : "/tmp") + "/topopose-fuzz-" + std::to_string(::getpid()) +
           TOPOPOSE_FUZZ_EXT;
  }();
  return path;
}

void parse(const std::string& path) {
  using namespace topopose::io;
#if TOPOPOSE_FUZZ_READER == 1
  (void)readRig(path);
#elif TOPOPOSE_FUZZ_READER == 2
  (void)readDepthRig(path);
#elif TOPOPOSE_FUZZ_READER == 3
  (void)readTree(path);
#elif TOPOPOSE_FUZZ_READER == 4
  (void)readTruth(path);
#elif TOPOPOSE_FUZZ_READER == 5
  (void)readResult(path);
#elif TOPOPOSE_FUZZ_READER == 6
  (void)readModelFile(path);
#elif TOPOPOSE_FUZZ_READER == 7 || TOPOPOSE_FUZZ_READER == 8
  (void)readCloud(path);
#elif TOPOPOSE_FUZZ_READER == 9
  // The size a rig declares for the corpus images: a camera's images are
  // decoded only when their header says this size.
  (void)readGrayImage(path, 64, 48, "camera fuzz");
#elif TOPOPOSE_FUZZ_READER == 10
  (void)readBvh(path);
#elif TOPOPOSE_FUZZ_READER == 11
  // A volume with its own lattice, then on a lattice given (as --voxel-size).
  try {
    (void)readVolume(path);
  } catch (const topopose::InputError&) {
  }
  (void)readVolume(path, 0.05);
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratchFile();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    parse(path);
  } catch (const topopose::InputError&) {
    // The expected outcome for malformed input.
  }
  return 0;
}
