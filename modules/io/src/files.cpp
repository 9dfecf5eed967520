#include "topopose/io/files.h"

#include "topopose/common/error.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace topopose::io {

std::uintmax_t fileSize(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path + ": file not found");
  if (!fs::is_regular_file(st)) throw InputError(path + ": not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read its size (" + ec.message() + ")");
  return size;
}

std::string readTextFile(const std::string& path, std::uintmax_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading (" + std::strerror(errno) + ")");
  auto tooLarge = [&](const std::string& size) {
    return InputError(path + ": " + size + "larger than the " + std::to_string(max_bytes) +
                      " bytes this kind of file may have");
  };
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) throw tooLarge(std::to_string(size) + " bytes, ");
  // Read in chunks up to the bound, so that a file whose size is unknown
  // (a pipe, a device) cannot grow the string without limit either.
  std::string text;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const auto n = static_cast<std::uintmax_t>(in.gcount());
    if (text.size() + n > max_bytes) throw tooLarge("");
    text.append(buf, static_cast<std::size_t>(n));
  }
  if (in.bad()) throw InputError(path + ": read error");
  return text;
}

std::string parentDir(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

std::string resolvePath(const std::string& base, const std::string& rel) {
  const fs::path r(rel);
  if (r.is_absolute()) return rel;
  return (fs::path(base) / r).lexically_normal().string();
}

}  // namespace topopose::io
