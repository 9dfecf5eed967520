/** \file topology_tables.h
 * \brief Look-up tables over the 2^26 configurations of a 26-neighbourhood:
 * simple point (T26 = 1 and T6b = 1, Bertrand-Malandain 1994) and 1D isthmus
 * (T26 >= 2). Computed by our own code from those definitions on first use
 * (once per process, thread-safe), optionally cached in a file under
 * $XDG_CACHE_HOME/topopose or ~/.cache/topopose.
 *
 * Neighbourhood masks: the neighbour at offset (dx, dy, dz) in {-1, 0, 1}^3,
 * (0, 0, 0) excluded, is bit neighbourBit(dx, dy, dz) of a 26-bit mask, i.e.
 * k = (dx+1) + 3 (dy+1) + 9 (dz+1) with the centre k = 13 squeezed out
 * (bit k for k < 13, bit k - 1 for k > 13). Object: 26-adjacency;
 * background: 6-adjacency.
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace topopose::thinning {

/** \brief Number of neighbourhood configurations (2^26). */
constexpr std::uint32_t kConfigurations = 1u << 26;

/** \brief Bit of the neighbour at offset (dx, dy, dz) in a 26-bit mask. */
constexpr int neighbourBit(int dx, int dy, int dz) {
  const int k = (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1);
  return k < 13 ? k : k - 1;
}

/** \brief T26: the number of 26-components of X in N26*(x), for the mask of
 * X ∩ N26*(x). Direct bit-parallel computation (no table). */
int t26(std::uint32_t mask);
/** \brief T6b: the number of 6-components of the complement of X in N18*(x)
 * that are 6-adjacent to x. Direct bit-parallel computation (no table). */
int t6b(std::uint32_t mask);

/** \brief The two tables, as bitsets of 2^26 bits (8 MiB each). */
class TopologyTables {
 public:
  /** \brief The tables of this process: loaded from the cache file when a
   * valid one exists, computed otherwise (and then cached when possible).
   * Thread-safe; the work is done once per process. */
  static const TopologyTables& instance();

  /** \brief Computes the tables from the definitions with `threads` threads
   * (0: hardware concurrency), without any file. */
  static TopologyTables compute(int threads = 0);

  /** \brief x is simple for X (T26 = 1 and T6b = 1). */
  bool simple(std::uint32_t mask) const { return (simple_[mask >> 6] >> (mask & 63)) & 1u; }
  /** \brief x is a 1D isthmus of X (T26 >= 2). */
  bool curveIsthmus(std::uint32_t mask) const {
    return (isthmus_[mask >> 6] >> (mask & 63)) & 1u;
  }

  /** \brief Where the tables came from: "computed" or "cache:<path>". */
  const std::string& source() const { return source_; }
  /** \brief Time taken to compute or load them, in milliseconds. */
  double milliseconds() const { return ms_; }

  /** \brief The cache file used by instance() (empty when no cache folder
   * can be determined). $TOPOPOSE_NO_LUT_CACHE set to 1 disables the cache. */
  static std::string cachePath();

  /** \brief Writes the tables to `path` (atomically: temporary file +
   * rename). Returns false, without throwing, when it cannot. */
  bool save(const std::string& path) const;
  /** \brief Reads tables written by save(); false when the file is missing,
   * of the wrong size or fails its checksum. */
  bool load(const std::string& path);

  /** \brief 64-bit checksum of both tables (FNV-1a over the words). */
  std::uint64_t checksum() const;

 private:
  std::vector<std::uint64_t> simple_;
  std::vector<std::uint64_t> isthmus_;
  std::string source_;
  double ms_ = 0.0;
};

}  // namespace topopose::thinning
