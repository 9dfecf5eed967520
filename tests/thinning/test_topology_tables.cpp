// The look-up tables against a direct, independently written computation:
// breadth-first search on the 3x3x3 cube, on random and structured
// configurations; and the cache file (round trip, corruption refused).
#include "topopose/thinning/topology_tables.h"

#include "test_support.h"
#include "topology_check.h"

#include <array>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <filesystem>
#include <fstream>
#include <random>

namespace {

using topopose::thinning::TopologyTables;

// The cube of a 26-bit mask, in the layout of topology_tables.h.
std::array<bool, 27> cubeOfMask(std::uint32_t mask) {
  std::array<bool, 27> c{};
  int bit = 0;
  for (int k = 0; k < 27; ++k) {
    if (k == 13) continue;
    c[k] = (mask >> bit) & 1u;
    ++bit;
  }
  return c;
}

int bfsT26(std::uint32_t mask) { return topopose::test::bfsT26(cubeOfMask(mask)); }
int bfsT6b(std::uint32_t mask) { return topopose::test::bfsT6b(cubeOfMask(mask)); }

void checkOne(const TopologyTables& t, std::uint32_t m) {
  const int a = bfsT26(m), b = bfsT6b(m);
  ASSERT_EQ(topopose::thinning::t26(m), a) << "mask " << m;
  ASSERT_EQ(topopose::thinning::t6b(m), b) << "mask " << m;
  ASSERT_EQ(t.simple(m), a == 1 && b == 1) << "mask " << m;
  ASSERT_EQ(t.curveIsthmus(m), a >= 2) << "mask " << m;
}

std::uint32_t maskOf(std::initializer_list<std::array<int, 3>> offsets) {
  std::uint32_t m = 0;
  for (const auto& o : offsets) m |= 1u << topopose::thinning::neighbourBit(o[0], o[1], o[2]);
  return m;
}

TEST(TopologyTables, KnownConfigurations) {
  const auto& t = TopologyTables::instance();
  const std::uint32_t all = topopose::thinning::kConfigurations - 1;
  EXPECT_FALSE(t.simple(0));  // isolated point
  EXPECT_FALSE(t.curveIsthmus(0));
  EXPECT_FALSE(t.simple(all));  // interior point
  EXPECT_FALSE(t.curveIsthmus(all));
  EXPECT_TRUE(t.simple(maskOf({{1, 0, 0}})));   // end of a curve
  EXPECT_TRUE(t.simple(maskOf({{1, 1, 1}})));   // end of a diagonal curve
  EXPECT_TRUE(t.curveIsthmus(maskOf({{1, 0, 0}, {-1, 0, 0}})));  // inside a curve
  EXPECT_TRUE(t.curveIsthmus(maskOf({{1, 1, 0}, {-1, 0, 1}})));
  EXPECT_TRUE(t.simple(maskOf({{1, 0, 0}, {0, 1, 0}})));  // corner of an L
  // A plane through x: one 26-component, two background sides: not simple.
  std::uint32_t plane = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx || dy) plane |= 1u << topopose::thinning::neighbourBit(dx, dy, 0);
  EXPECT_EQ(topopose::thinning::t26(plane), 1);
  EXPECT_EQ(topopose::thinning::t6b(plane), 2);
  EXPECT_FALSE(t.simple(plane));
  EXPECT_FALSE(t.curveIsthmus(plane));
  // A ring of the 8 in-plane neighbours minus the 4 faces: isolated corners.
  EXPECT_EQ(topopose::thinning::t26(maskOf({{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}})), 4);
}

TEST(TopologyTables, StructuredConfigurationsMatchBfs) {
  const auto& t = TopologyTables::instance();
  const std::uint32_t all = topopose::thinning::kConfigurations - 1;
  for (int i = 0; i < 26; ++i) {
    for (int j = i; j < 26; ++j) {
      const std::uint32_t m = (1u << i) | (1u << j);
      checkOne(t, m);
      checkOne(t, all & ~m);
      for (int k = j; k < 26; k += 5) {
        checkOne(t, m | (1u << k));
        checkOne(t, all & ~(m | (1u << k)));
      }
    }
  }
}

TEST(TopologyTables, RandomConfigurationsMatchBfs) {
  const auto& t = TopologyTables::instance();
  std::mt19937 rng(20240517);
#if defined(TOPOPOSE_SANITIZED)
  const int n = 40000;
#else
  const int n = 200000;
#endif
  // Densities from sparse to dense, so every kind of configuration occurs
  // (uniform bits alone are almost always simple-or-not by T6b).
  for (int i = 0; i < n; ++i) {
    const double p = 0.05 + 0.9 * ((i % 19) / 18.0);
    std::bernoulli_distribution bit(p);
    std::uint32_t m = 0;
    for (int b = 0; b < 26; ++b)
      if (bit(rng)) m |= 1u << b;
    checkOne(t, m);
    if (HasFatalFailure()) return;
  }
}

TEST(TopologyTables, CountsOfEachKindAreStable) {
  // Both tables are non-trivial and disjoint (a simple point has T26 = 1).
  const auto& t = TopologyTables::instance();
  std::size_t simple = 0, isthmus = 0;
  for (std::uint32_t m = 0; m < topopose::thinning::kConfigurations; m += 97) {
    simple += t.simple(m);
    isthmus += t.curveIsthmus(m);
    ASSERT_FALSE(t.simple(m) && t.curveIsthmus(m)) << m;
  }
  EXPECT_GT(simple, 1000u);
  EXPECT_GT(isthmus, 1000u);
}

TEST(TopologyTables, CacheRoundTripAndCorruptionRefused) {
  const auto& t = TopologyTables::instance();
  const std::string dir = topopose::test::scratchDir("cache");
  const std::string path = dir + "/lut.bin";
  ASSERT_TRUE(t.save(path));
  TopologyTables u;
  ASSERT_TRUE(u.load(path));
  EXPECT_EQ(u.checksum(), t.checksum());
  for (std::uint32_t m = 0; m < topopose::thinning::kConfigurations; m += 4099) {
    ASSERT_EQ(u.simple(m), t.simple(m));
    ASSERT_EQ(u.curveIsthmus(m), t.curveIsthmus(m));
  }
  {  // flip one bit in the middle of the simple table
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(1000000);
    char c = 0;
    f.read(&c, 1);
    c ^= 0x10;
    f.seekp(1000000);
    f.write(&c, 1);
  }
  TopologyTables v;
  EXPECT_FALSE(v.load(path));
  std::filesystem::resize_file(path, 1000);
  EXPECT_FALSE(v.load(path));
  EXPECT_FALSE(v.load(dir + "/missing.bin"));
}

// Sets an environment variable for the scope of a test, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    if (value) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_.c_str(), old_.c_str(), 1);
    } else {
      unsetenv(name_.c_str());
    }
  }

 private:
  std::string name_, old_;
  bool had_ = false;
};

TEST(TopologyTables, CacheFolderFromTheEnvironment) {
  {
    ScopedEnv off("TOPOPOSE_NO_LUT_CACHE", nullptr), xdg("XDG_CACHE_HOME", "/some/cache");
    EXPECT_EQ(TopologyTables::cachePath(), "/some/cache/topopose/topology_lut_v1.bin");
  }
  {
    ScopedEnv off("TOPOPOSE_NO_LUT_CACHE", nullptr), xdg("XDG_CACHE_HOME", "relative/ignored"),
        home("HOME", "/home/someone");
    EXPECT_EQ(TopologyTables::cachePath(), "/home/someone/.cache/topopose/topology_lut_v1.bin");
  }
  {  // no HOME at all: no cache, the tables are computed
    ScopedEnv off("TOPOPOSE_NO_LUT_CACHE", nullptr), xdg("XDG_CACHE_HOME", nullptr),
        home("HOME", nullptr);
    EXPECT_EQ(TopologyTables::cachePath(), "");
  }
  {
    ScopedEnv off("TOPOPOSE_NO_LUT_CACHE", "1"), xdg("XDG_CACHE_HOME", "/some/cache");
    EXPECT_EQ(TopologyTables::cachePath(), "");
  }
}

TEST(TopologyTables, ComputedTablesEqualTheProcessTables) {
  // The tables of instance() may come from a cache file: they must be the
  // ones computed now (a stale or foreign cache would differ).
  const auto& t = TopologyTables::instance();
  const TopologyTables fresh = TopologyTables::compute(2);
  EXPECT_EQ(fresh.source(), "computed");
  EXPECT_EQ(fresh.checksum(), t.checksum());
}

TEST(TopologyTables, UnwritableCacheFolderFallsBackToComputing) {
  // instance() must not need a cache: a path that cannot be created is
  // simply not used (save returns false, nothing throws).
  const auto& t = TopologyTables::instance();
  EXPECT_FALSE(t.save("/proc/topopose-cannot-write-here/lut.bin"));
  EXPECT_FALSE(t.source().empty());
}

}  // namespace
