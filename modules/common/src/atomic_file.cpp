#include "topopose/common/atomic_file.h"

#include "topopose/common/error.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace topopose {

namespace {
std::string temporaryName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()) +
                             "." + std::to_string(counter++)))
      .string();
}
}  // namespace

void writeAtomicWith(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  if (ec) throw InputError(path + ": cannot create folder " + p.parent_path().string() + " (" +
                           ec.message() + ")");
  const std::string tmp = temporaryName(path);
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot write (" + ec.message() + ")");
  }
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  writeAtomicWith(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
    out << content;
    out.close();
    if (!out) throw InputError(path + ": write error (disk full?)");
  });
}

}  // namespace topopose
