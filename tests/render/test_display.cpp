// The display the renderer needs: private Xvfb servers, and the guard's
// choice with DISPLAY unset, dead, or working. The guard is per process, so
// each of its cases runs in a child process (a gtest death test re-running
// this binary) whose exit status says whether it behaved.
#include "render_test_util.h"
#include "test_support.h"

#include "topopose/common/error.h"
#include "topopose/render/display.h"
#include "topopose/render/snapshot.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>
#include <cstdlib>
#include <optional>

#if defined(TOPOPOSE_SANITIZED)
// Mesa, LLVM (llvmpipe), fontconfig and Xlib keep allocations until exit on
// purpose; the child processes below exit through LeakSanitizer.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libGLX_mesa\nleak:libgallium\nleak:swrast_dri\nleak:libLLVM\nleak:libfontconfig\n"
         "leak:libX11\nleak:libxcb\nleak:libGL\nleak:libglapi\nleak:libfreetype\n";
}
#endif

namespace topopose {
namespace {

using test::CapsuleScene;

// Sets an environment variable for the scope, then puts it back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = std::string(old);
    if (value)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

bool processGone(int pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

TEST(PrivateXServer, TwoServersAtOnceHaveTheirOwnDisplayAndCookie) {
  if (render::findXvfb().empty()) GTEST_SKIP() << "Xvfb is not installed";
  render::PrivateXServer a(640, 480);
  render::PrivateXServer b(640, 480);
  EXPECT_NE(a.display(), b.display());
  EXPECT_NE(a.pid(), b.pid());
  {
    ScopedEnv auth("XAUTHORITY", a.xauthority().c_str());
    EXPECT_TRUE(render::displayWorks(a.display()));
    // b's server refuses a client without b's cookie.
    EXPECT_FALSE(render::displayWorks(b.display()));
  }
  {
    ScopedEnv auth("XAUTHORITY", b.xauthority().c_str());
    EXPECT_TRUE(render::displayWorks(b.display()));
  }
  const int pid = a.pid();
  const std::string dpy = a.display();
  a.stop();
  a.stop();  // idempotent
  EXPECT_TRUE(processGone(pid));
  ScopedEnv auth("XAUTHORITY", b.xauthority().c_str());
  EXPECT_FALSE(render::displayWorks(dpy));
  EXPECT_TRUE(render::displayWorks(b.display()));
}

TEST(PrivateXServer, RemovesTheFoldersOfDeadProcesses) {
  if (render::findXvfb().empty()) GTEST_SKIP() << "Xvfb is not installed";
  // A pid that is surely dead: a child that exited and was reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const auto tmp = std::filesystem::temp_directory_path();
  const auto stale = tmp / ("topopose-xvfb-" + std::to_string(child) + "-test00");
  const auto live = tmp / ("topopose-xvfb-" + std::to_string(::getpid()) + "-test00");
  std::filesystem::create_directories(stale);
  std::filesystem::create_directories(live);
  {
    render::PrivateXServer server(320, 240);
    EXPECT_NE(server.xauthority().find("topopose-xvfb-" + std::to_string(::getpid()) + "-"),
              std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_TRUE(std::filesystem::exists(live)) << "a live process's folder was removed";
  std::filesystem::remove_all(live);
}

TEST(DisplayWorks, FalseForEmptyDeadAndMalformedDisplays) {
  EXPECT_FALSE(render::displayWorks(""));
  EXPECT_FALSE(render::displayWorks(":987"));
  EXPECT_FALSE(render::displayWorks("not a display"));
}

TEST(MissingXvfbMessage, SaysWhatToInstall) {
  const std::string m = render::missingXvfbMessage();
  EXPECT_NE(m.find("apt-get install xvfb xauth libgl1-mesa-dri"), std::string::npos) << m;
}

// In a child: renders the capsule with the environment given, exits 0 when
// the guard used a private server as expected (10 + ... otherwise).
[[noreturn]] void renderInChild(const std::string& png, const char* display,
                                bool expect_private) {
  if (display)
    ::setenv("DISPLAY", display, 1);
  else
    ::unsetenv("DISPLAY");
  const CapsuleScene capsule;
  render::SnapshotOptions opt;
  opt.width = 240;
  opt.height = 240;
  try {
    render::renderSnapshot(capsule.scene(), opt, png);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render failed: %s\n", e.what());
    std::exit(11);
  }
  render::DisplayGuard guard;
  if (guard.privateServer() != expect_private) std::exit(12);
  if (expect_private && (!std::getenv("DISPLAY") || guard.display() != std::getenv("DISPLAY")))
    std::exit(13);
  std::exit(0);
}

class DisplayGuardChild : public ::testing::Test {
 protected:
  void SetUp() override {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    if (render::findXvfb().empty()) GTEST_SKIP() << "Xvfb is not installed";
  }
};

TEST_F(DisplayGuardChild, WithoutDisplayStartsAPrivateXvfb) {
  const std::string png = test::scratchDir("png") + "/unset.png";
  EXPECT_EXIT(renderInChild(png, nullptr, true), ::testing::ExitedWithCode(0), "");
  test::expectShowsCapsule(png, 240, 240);
}

TEST_F(DisplayGuardChild, WithADeadDisplayFallsBackToAPrivateXvfb) {
  // VTK would abort the process on a display that does not answer.
  std::string dead = ":987";
  for (int n = 988; render::displayWorks(dead) && n < 1100; ++n) dead = ":" + std::to_string(n);
  const std::string png = test::scratchDir("png") + "/dead.png";
  EXPECT_EXIT(renderInChild(png, dead.c_str(), true), ::testing::ExitedWithCode(0), "");
  test::expectShowsCapsule(png, 240, 240);
}

TEST_F(DisplayGuardChild, WithAWorkingDisplayUsesIt) {
  render::PrivateXServer server(800, 600);
  ScopedEnv auth("XAUTHORITY", server.xauthority().c_str());
  const std::string png = test::scratchDir("png") + "/working.png";
  EXPECT_EXIT(renderInChild(png, server.display().c_str(), false), ::testing::ExitedWithCode(0),
              "");
  test::expectShowsCapsule(png, 240, 240);
}

TEST_F(DisplayGuardChild, StartsAnotherXvfbWhenItsServerDied) {
  const std::string png = test::scratchDir("png") + "/again.png";
  EXPECT_EXIT(
      {
        ::unsetenv("DISPLAY");
        const CapsuleScene capsule;
        render::SnapshotOptions opt;
        opt.width = opt.height = 240;
        render::renderSnapshot(capsule.scene(), opt, png);
        const int first = render::DisplayGuard().privateServerPid();
        if (first <= 0) std::exit(21);
        ::kill(first, SIGKILL);
        // Until its socket is gone the old server may still look alive.
        for (int i = 0; i < 200 && render::displayWorks(std::getenv("DISPLAY")); ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        std::filesystem::remove(png);
        render::renderSnapshot(capsule.scene(), opt, png);
        const render::DisplayGuard again;
        std::exit(again.privateServer() && again.privateServerPid() != first ? 0 : 22);
      },
      ::testing::ExitedWithCode(0), "");
  test::expectShowsCapsule(png, 240, 240);
}

TEST_F(DisplayGuardChild, WithoutXvfbSaysWhatToInstall) {
  const std::string png = test::scratchDir("png") + "/none.png";
  EXPECT_EXIT(
      {
        ::unsetenv("DISPLAY");
        ::setenv("PATH", "/nonexistent-topopose-test", 1);
        const CapsuleScene capsule;
        try {
          render::renderSnapshot(capsule.scene(), {}, png);
        } catch (const InputError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(0);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0), "apt-get install xvfb xauth libgl1-mesa-dri");
  EXPECT_FALSE(std::filesystem::exists(png));
}

}  // namespace
}  // namespace topopose
