#include "topopose/thinning/topology_tables.h"

#include "topopose/common/parallel.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace topopose::thinning {
namespace {

// The 3x3x3 cube as 27 bits, bit k = (dx+1) + 3 (dy+1) + 9 (dz+1); the centre
// is bit 13 and is never set. Dilations are shifts with masks that stop a
// shift from wrapping onto the next row or layer.
constexpr std::uint32_t bitsWhere(bool (*pred)(int, int, int)) {
  std::uint32_t m = 0;
  for (int k = 0; k < 27; ++k)
    if (pred(k % 3, (k / 3) % 3, k / 9)) m |= 1u << k;
  return m;
}
constexpr std::uint32_t kFull = (1u << 27) - 1;
constexpr std::uint32_t kCentre = 1u << 13;
constexpr std::uint32_t kX0 = bitsWhere([](int x, int, int) { return x == 0; });
constexpr std::uint32_t kX2 = bitsWhere([](int x, int, int) { return x == 2; });
constexpr std::uint32_t kY0 = bitsWhere([](int, int y, int) { return y == 0; });
constexpr std::uint32_t kY2 = bitsWhere([](int, int y, int) { return y == 2; });
// N18*(x): the cube minus its 8 corners and its centre.
constexpr std::uint32_t kN18 = bitsWhere([](int x, int y, int z) {
                                 return (x != 1) + (y != 1) + (z != 1) <= 2;
                               }) & ~kCentre;
// The 6 face neighbours of the centre.
constexpr std::uint32_t kFaces = (1u << 4) | (1u << 10) | (1u << 12) | (1u << 14) | (1u << 16) |
                                 (1u << 22);

inline std::uint32_t to27(std::uint32_t mask26) {
  return (mask26 & 0x1FFFu) | ((mask26 & ~0x1FFFu) << 1);
}

inline std::uint32_t dilate26(std::uint32_t s) {
  // Each step is masked to the cube: a bit shifted past bit 26 must not come
  // back in through a later right shift.
  s |= ((s << 1) & ~kX0 & kFull) | ((s >> 1) & ~kX2);
  s |= ((s << 3) & ~kY0 & kFull) | ((s >> 3) & ~kY2);
  s |= (s << 9) | (s >> 9);
  return s & kFull;
}

inline std::uint32_t dilate6(std::uint32_t s) {
  return (s | ((s << 1) & ~kX0) | ((s >> 1) & ~kX2) | ((s << 3) & ~kY0) | ((s >> 3) & ~kY2) |
          (s << 9) | (s >> 9)) &
         kFull;
}

// Components of `set` under 26-adjacency, counting stops at `limit`.
inline int count26(std::uint32_t set, int limit) {
  int n = 0;
  while (set && n < limit) {
    std::uint32_t comp = set & (~set + 1);
    for (;;) {
      const std::uint32_t grown = dilate26(comp) & set;
      if (grown == comp) break;
      comp = grown;
    }
    set &= ~comp;
    ++n;
  }
  return n;
}

// Components of `set` under 6-adjacency that meet `seeds`, stopping at `limit`.
inline int count6Touching(std::uint32_t set, std::uint32_t seeds, int limit) {
  int n = 0;
  seeds &= set;
  while (seeds && n < limit) {
    std::uint32_t comp = seeds & (~seeds + 1);
    for (;;) {
      const std::uint32_t grown = dilate6(comp) & set;
      if (grown == comp) break;
      comp = grown;
    }
    seeds &= ~comp;
    set &= ~comp;
    ++n;
  }
  return n;
}

constexpr std::size_t kWords = kConfigurations / 64;
constexpr char kMagic[8] = {'T', 'P', 'L', 'U', 'T', '0', '0', '1'};
constexpr std::uint32_t kEndianMark = 0x01020304u;

std::uint64_t fnv1a(std::uint64_t h, const std::vector<std::uint64_t>& words) {
  for (std::uint64_t w : words) {
    for (int b = 0; b < 8; ++b) {
      h ^= (w >> (8 * b)) & 0xFFu;
      h *= 1099511628211ull;
    }
  }
  return h;
}

}  // namespace

int t26(std::uint32_t mask) { return count26(to27(mask & (kConfigurations - 1)), 27); }

int t6b(std::uint32_t mask) {
  const std::uint32_t background = ~to27(mask & (kConfigurations - 1)) & kN18;
  return count6Touching(background, kFaces, 27);
}

TopologyTables TopologyTables::compute(int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  TopologyTables t;
  t.simple_.assign(kWords, 0);
  t.isthmus_.assign(kWords, 0);
  threads = std::min(threadCount(threads), 64);
  // Each thread fills whole 64-bit words: no two threads touch one word.
  auto work = [&t](std::size_t w0, std::size_t w1) {
    for (std::size_t w = w0; w < w1; ++w) {
      std::uint64_t s = 0, i = 0;
      for (std::uint32_t b = 0; b < 64; ++b) {
        const std::uint32_t x = to27(static_cast<std::uint32_t>(w * 64 + b));
        const int c = count26(x, 2);
        if (c >= 2) {
          i |= 1ull << b;
        } else if (c == 1 && count6Touching(~x & kN18, kFaces, 2) == 1) {
          s |= 1ull << b;
        }
      }
      t.simple_[w] = s;
      t.isthmus_[w] = i;
    }
  };
  runOnChunks(threads, kWords, [&work](int, std::size_t a, std::size_t b) { work(a, b); });
  t.source_ = "computed";
  t.ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

std::uint64_t TopologyTables::checksum() const {
  return fnv1a(fnv1a(14695981039346656037ull, simple_), isthmus_);
}

std::string TopologyTables::cachePath() {
  const char* off = std::getenv("TOPOPOSE_NO_LUT_CACHE");
  if (off && std::strcmp(off, "1") == 0) return {};
  std::filesystem::path dir;
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && xdg[0] == '/') {
    dir = std::filesystem::path(xdg) / "topopose";
  } else if (home && home[0] == '/') {
    dir = std::filesystem::path(home) / ".cache" / "topopose";
  } else {
    return {};
  }
  return (dir / "topology_lut_v1.bin").string();
}

bool TopologyTables::save(const std::string& path) const {
  if (path.empty() || simple_.size() != kWords || isthmus_.size() != kWords) return false;
  std::error_code ec;
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return false;
    const std::uint64_t sum = checksum();
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(&kEndianMark), sizeof kEndianMark);
    out.write(reinterpret_cast<const char*>(&sum), sizeof sum);
    out.write(reinterpret_cast<const char*>(simple_.data()), kWords * 8);
    out.write(reinterpret_cast<const char*>(isthmus_.data()), kWords * 8);
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      return false;
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

bool TopologyTables::load(const std::string& path) {
  if (path.empty()) return false;
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  const std::uintmax_t expected = sizeof kMagic + sizeof kEndianMark + 8 + 2 * kWords * 8;
  if (std::filesystem::file_size(path, ec) != expected || ec) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char magic[sizeof kMagic];
  std::uint32_t endian = 0;
  std::uint64_t sum = 0;
  in.read(magic, sizeof magic);
  in.read(reinterpret_cast<char*>(&endian), sizeof endian);
  in.read(reinterpret_cast<char*>(&sum), sizeof sum);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0 || endian != kEndianMark) return false;
  std::vector<std::uint64_t> s(kWords), i(kWords);
  in.read(reinterpret_cast<char*>(s.data()), kWords * 8);
  in.read(reinterpret_cast<char*>(i.data()), kWords * 8);
  if (!in) return false;
  std::swap(simple_, s);
  std::swap(isthmus_, i);
  if (checksum() != sum) {
    std::swap(simple_, s);
    std::swap(isthmus_, i);
    return false;
  }
  source_ = "cache:" + path;
  ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

const TopologyTables& TopologyTables::instance() {
  static const TopologyTables tables = [] {
    const std::string path = cachePath();
    TopologyTables t;
    if (t.load(path)) return t;
    t = compute();
    t.save(path);  // best effort: a read-only or missing cache folder is fine
    return t;
  }();
  return tables;
}

}  // namespace topopose::thinning
