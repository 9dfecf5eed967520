// The front end `topopose`: the command list, --help, --version and the
// commands that draw nothing and read no image, cloud or video (linked with
// --as-needed, it loads neither VTK, the GL stack, pcl_io nor OpenCV's
// codecs). Any other command runs in the full tool, which this process
// becomes: same argv, so messages, exit statuses and signals are the full
// tool's own, as if it had been started directly.
#include "command.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace topopose::app {

namespace {

namespace fs = std::filesystem;

// Where the full tool may be: next to this executable's real file (the
// build tree; a symbolic link to the front end still finds it) and, once
// installed, in libexec/topopose (TOPOPOSE_FULL_TOOL_REL_DIR, from bin/).
std::vector<fs::path> fullToolCandidates() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = self.parent_path();
  return {dir / TOPOPOSE_FULL_TOOL_NAME,
          (dir / TOPOPOSE_FULL_TOOL_REL_DIR / TOPOPOSE_FULL_TOOL_NAME).lexically_normal()};
}

}  // namespace

std::optional<int> runElsewhere(char** argv) {
  std::string looked;
  for (const fs::path& tool : fullToolCandidates()) {
    if (::access(tool.c_str(), X_OK) != 0) {
      looked += (looked.empty() ? "" : ", ") + tool.string();
      continue;
    }
    ::execv(tool.c_str(), argv);
    std::cerr << "topopose: internal error: cannot start " << tool.string() << " for `topopose "
              << argv[1] << "`: " << std::strerror(errno) << "\n";
    return 2;
  }
  std::cerr << "topopose: internal error: `topopose " << argv[1] << "` runs in the full tool "
            << TOPOPOSE_FULL_TOOL_NAME << ", which is missing (looked for "
            << (looked.empty() ? "it next to /proc/self/exe, unreadable" : looked)
            << "); reinstall topopose\n";
  return 2;
}

}  // namespace topopose::app
