/** \file test_support.h
 * \brief Shared helpers for the tests: where the real captures are (and a
 * skip when they are absent), scratch folders, and running the CLI.
 */
#pragma once

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

/** \brief The peak resident memory of this process so far, in MB
 * (getrusage's ru_maxrss): a reader run between two calls used at most the
 * difference beyond what the process had already used. */
inline double peakMemoryMb() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

/** \brief Runs the topopose binary as runTopopose does, from a child process
 * of its own, so that the child's RUSAGE_CHILDREN is this run's alone;
 * returns the exit status and sets `peak_mb` to the tool's peak resident
 * memory in MB. */
inline int runTopoposeMeasured(const std::string& args, const std::string& out_dir, double& peak_mb) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    long out[2] = {runTopopose(args, out_dir), 0};
    rusage u{};
    ::getrusage(RUSAGE_CHILDREN, &u);
    out[1] = u.ru_maxrss;
    const ssize_t n = ::write(fds[1], out, sizeof out);
    ::_exit(n == sizeof out ? 0 : 1);
  }
  ::close(fds[1]);
  long in[2] = {-1, 0};
  const ssize_t n = pid > 0 ? ::read(fds[0], in, sizeof in) : 0;
  ::close(fds[0]);
  if (pid > 0) ::waitpid(pid, nullptr, 0);
  peak_mb = static_cast<double>(in[1]) / 1024.0;
  return n == sizeof in ? static_cast<int>(in[0]) : -1;
}

}  // namespace topopose::test

/** \brief Skips the test with a message when the real data file is absent. */
#define TOPOPOSE_REQUIRE_SHARED_DATA(rel)                                             \
  do {                                                                                \
    if (!std::filesystem::exists(::topopose::test::sharedData(rel)))                  \
      GTEST_SKIP() << "real data " << (rel) << " not found under "                    \
                   << TOPOPOSE_SHARED_DATA_DIR << " (present in CI only): skipped";   \
  } while (0)
