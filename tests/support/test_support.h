/** \file test_support.h
 * \brief Shared helpers for the tests: where the real captures are (and a
 * skip when they are absent), scratch folders, and running the CLI.
 */
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace topopose::test {

/** \brief ../shared/data, the real captures (present in CI, absent on users' machines). */
inline std::string sharedData(const std::string& rel = "") {
  return (std::filesystem::path(TOPOPOSE_SHARED_DATA_DIR) / rel).string();
}

/** \brief The shipped data folder (data/models ...). */
inline std::string projectData(const std::string& rel = "") {
  return (std::filesystem::path(TOPOPOSE_DATA_DIR) / rel).string();
}

/** \brief A fresh, empty scratch folder for one test, under the build tree. */
inline std::string scratchDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path p = std::filesystem::temp_directory_path() / "topopose-tests" /
                            (std::string(info ? info->test_suite_name() : "x") + "." +
                             (info ? info->name() : "y") + "." + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

/** \brief Runs the topopose binary with arguments; returns its exit status.
 * stdout and stderr go to files in `out_dir` (stdout.txt, stderr.txt). */
inline int runTopopose(const std::string& args, const std::string& out_dir) {
  const std::string cmd = std::string("\"") + TOPOPOSE_BINARY + "\" " + args + " >\"" + out_dir +
                          "/stdout.txt\" 2>\"" + out_dir + "/stderr.txt\"";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace topopose::test

/** \brief Skips the test with a message when the real data file is absent. */
#define TOPOPOSE_REQUIRE_SHARED_DATA(rel)                                             \
  do {                                                                                \
    if (!std::filesystem::exists(::topopose::test::sharedData(rel)))                  \
      GTEST_SKIP() << "real data " << (rel) << " not found under "                    \
                   << TOPOPOSE_SHARED_DATA_DIR << " (present in CI only): skipped";   \
  } while (0)
