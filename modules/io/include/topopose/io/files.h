/** \file files.h
 * \brief Small file helpers shared by every reader and writer: whole-file
 * reads with clear errors, sizes, paths, and (from common/atomic_file.h) the
 * atomic writes.
 */
#pragma once

#include "topopose/common/atomic_file.h"

#include <cstdint>
#include <string>

namespace topopose::io {

/** \brief The largest JSON file (model, tree, result, truth, joint map) the
 * readers accept: the largest we write is a few hundred kB. */
constexpr std::uintmax_t kMaxJsonFileBytes = 64u << 20;

/** \brief The whole content of a text file; InputError naming it when
 * unreadable or larger than `max_bytes` (checked before reading it). */
std::string readTextFile(const std::string& path, std::uintmax_t max_bytes = UINTMAX_MAX);

/** \brief The size of a regular file in bytes; InputError naming it when it is
 * missing or not a regular file. For the readers' size checks: a size a
 * header declares is compared with the file's before anything is allocated. */
std::uintmax_t fileSize(const std::string& path);

// The atomic writers live in common (every module writes files); io's
// readers and writers call them by these names.
using topopose::writeAtomicWith;
using topopose::writeFileAtomic;

/** \brief The folder part of a path ("." when there is none). */
std::string parentDir(const std::string& path);

/** \brief `rel` resolved against folder `base` (unchanged when absolute). */
std::string resolvePath(const std::string& base, const std::string& rel);

}  // namespace topopose::io
