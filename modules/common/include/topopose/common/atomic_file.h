/** \file atomic_file.h
 * \brief Atomic file writes: the file is produced under a temporary name in
 * its folder, then renamed, so that it is written whole or not at all (an
 * interrupted run never leaves half a result, tree or picture).
 */
#pragma once

#include <functional>
#include <string>

namespace topopose {

/** \brief Writes `content` to `path` atomically, creating parent folders;
 * InputError naming `path` when it cannot be written. */
void writeFileAtomic(const std::string& path, const std::string& content);

/** \brief Calls `write(tmp_path)` to produce the file under a temporary name
 * in the same folder, then renames it to `path`; the temporary is removed if
 * `write` throws. For writers that only take a file name (PCL, OpenCV, VTK). */
void writeAtomicWith(const std::string& path, const std::function<void(const std::string&)>& write);

}  // namespace topopose
