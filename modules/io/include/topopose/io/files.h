/** \file files.h
 * \brief Small file helpers shared by every reader and writer: whole-file
 * reads with clear errors, and atomic writes (temporary name, then rename)
 * so that a file is written whole or not at all.
 */
#pragma once

#include <functional>
#include <string>

namespace topopose::io {

/** \brief The whole content of a text file; InputError naming it when unreadable. */
std::string readTextFile(const std::string& path);

/** \brief Writes `content` to `path` atomically, creating parent folders. */
void writeFileAtomic(const std::string& path, const std::string& content);

/** \brief Calls `write(tmp_path)` to produce the file under a temporary name
 * in the same folder, then renames it to `path`; the temporary is removed if
 * `write` throws. For writers that only take a file name (PCL, OpenCV). */
void writeAtomicWith(const std::string& path, const std::function<void(const std::string&)>& write);

/** \brief The folder part of a path ("." when there is none). */
std::string parentDir(const std::string& path);

/** \brief `rel` resolved against folder `base` (unchanged when absolute). */
std::string resolvePath(const std::string& base, const std::string& rel);

}  // namespace topopose::io
