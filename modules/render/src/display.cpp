// The X display the renderer needs: the user's DISPLAY when it answers, a
// private Xvfb otherwise. Kept apart from the VTK code because Xlib's macros
// (None, Status, Bool...) clash with ordinary C++ names.
#include "topopose/render/display.h"

#include "topopose/common/error.h"

#include <X11/Xlib.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace topopose::render {

namespace {

void initXThreadsOnce() {
  // Recent libX11 does this itself; older ones need it before any other call
  // when more than one thread may talk to X.
  static std::once_flag once;
  std::call_once(once, [] { XInitThreads(); });
}

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : fallback;
}

void restoreEnv(const char* name, bool had, const std::string& value) {
  if (had)
    ::setenv(name, value.c_str(), 1);
  else
    ::unsetenv(name);
}

// One Xauthority entry (the format of libXau: big-endian 16-bit lengths)
// of family FamilyWild with an empty display number, which clients match
// whatever display number the server picks; the server loads every cookie
// of its -auth file regardless of family and number.
void writeCookieFile(const std::string& path) {
  std::random_device rd;
  std::string cookie(16, '\0');
  for (auto& c : cookie) c = static_cast<char>(rd() & 0xff);
  auto put16 = [](std::string& out, std::size_t v) {
    out.push_back(static_cast<char>((v >> 8) & 0xff));
    out.push_back(static_cast<char>(v & 0xff));
  };
  auto putField = [&](std::string& out, const std::string& field) {
    put16(out, field.size());
    out += field;
  };
  std::string entry;
  put16(entry, 0xffff);  // FamilyWild
  putField(entry, "");   // address
  putField(entry, "");   // display number
  putField(entry, "MIT-MAGIC-COOKIE-1");
  putField(entry, cookie);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0)
    throw InputError("cannot render: cannot create " + path + " (" + std::strerror(errno) + ")");
  const ssize_t n = ::write(fd, entry.data(), entry.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(entry.size()))
    throw InputError("cannot render: cannot write " + path);
}

std::string lastLines(const std::string& path, std::size_t max_lines) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  std::string out;
  const std::size_t from = lines.size() > max_lines ? lines.size() - max_lines : 0;
  for (std::size_t i = from; i < lines.size(); ++i) out += (out.empty() ? "" : " / ") + lines[i];
  return out;
}

// Private folders of processes that died without their exit hook (killed,
// crashed): their server died with them (PR_SET_PDEATHSIG), their folder
// did not. The folder's name carries the owner's pid.
void removeStaleFolders() {
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path(ec);
  if (ec) return;
  const std::string prefix = "topopose-xvfb-";
  for (fs::directory_iterator it(tmp, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos) continue;
    int pid = 0;
    try {
      pid = std::stoi(name.substr(prefix.size(), dash - prefix.size()));
    } catch (...) {
      continue;
    }
    struct stat st {};
    if (pid <= 0 || ::lstat(it->path().c_str(), &st) != 0 || st.st_uid != ::getuid()) continue;
    if (::kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

int moveHigh(int fd) {
  // Keeps our descriptors clear of 0..3, which the child rewires.
  const int high = ::fcntl(fd, F_DUPFD_CLOEXEC, 10);
  ::close(fd);
  return high;
}

// Every live server of the process, stopped at exit (a program may call
// exit() with servers on its stack; the guard's server lives until then).
struct Registry {
  std::mutex mutex;
  std::vector<PrivateXServer*> servers;
};
Registry& registry() {
  static Registry* r = new Registry;  // never destroyed: used by the exit hook
  return *r;
}

void stopAllAtExit() {
  Registry& r = registry();
  std::vector<PrivateXServer*> servers;
  {
    std::unique_lock<std::mutex> lock(r.mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    servers = r.servers;
  }
  for (PrivateXServer* s : servers) s->stop();
}

void track(PrivateXServer* s) {
  static std::once_flag hook;
  std::call_once(hook, [] { std::atexit(stopAllAtExit); });
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.servers.push_back(s);
}

void untrack(PrivateXServer* s) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.servers.erase(std::remove(r.servers.begin(), r.servers.end(), s), r.servers.end());
}

}  // namespace

bool displayWorks(const std::string& display) {
  if (display.empty()) return false;
  initXThreadsOnce();
  Display* d = XOpenDisplay(display.c_str());
  if (!d) return false;
  int opcode = 0, event = 0, error = 0;
  // VTK needs GLX; a server without it cannot render either.
  const bool glx = XQueryExtension(d, "GLX", &opcode, &event, &error) != 0;
  XCloseDisplay(d);
  return glx;
}

std::string findXvfb() {
  std::stringstream path(envOr("PATH", "/usr/local/bin:/usr/bin:/bin"));
  for (std::string dir; std::getline(path, dir, ':');) {
    if (dir.empty()) continue;
    const std::string candidate = (fs::path(dir) / "Xvfb").string();
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

std::string missingXvfbMessage() {
  const std::string display = envOr("DISPLAY", "");
  return std::string("cannot render: no display (DISPLAY ") +
         (display.empty() ? "is unset" : "=" + display + " does not answer") +
         ") and Xvfb is not installed; install it with: apt-get install xvfb xauth "
         "libgl1-mesa-dri";
}

PrivateXServer::PrivateXServer(int width, int height) {
  const std::string xvfb = findXvfb();
  if (xvfb.empty()) throw InputError(missingXvfbMessage());

  removeStaleFolders();
  std::string tmpl =
      (fs::temp_directory_path() / ("topopose-xvfb-" + std::to_string(::getpid()) + "-XXXXXX"))
          .string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data()))
    throw InputError("cannot render: cannot create a private folder " + tmpl + " (" +
                     std::strerror(errno) + ")");
  dir_ = buf.data();
  owner_pid_ = ::getpid();
  xauthority_ = dir_ + "/Xauthority";
  const std::string log = dir_ + "/xvfb.log";
  try {
    writeCookieFile(xauthority_);
  } catch (...) {
    stop();
    throw;
  }

  int fds[2];
  const int logfd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int nullfd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (logfd < 0 || nullfd < 0 || ::pipe2(fds, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    if (logfd >= 0) ::close(logfd);
    if (nullfd >= 0) ::close(nullfd);
    stop();
    throw InputError("cannot render: cannot set up a private Xvfb (" + why + ")");
  }
  const int rfd = fds[0];
  const int wfd = moveHigh(fds[1]);
  const int logh = moveHigh(logfd);
  const int nullh = moveHigh(nullfd);

  // Everything the child needs is built before fork: after it, only
  // async-signal-safe calls.
  const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
  std::vector<std::string> args = {"Xvfb",   "-displayfd", "3",     "-screen", "0",
                                   screen,   "-nolisten",  "tcp",   "-noreset", "-auth",
                                   xauthority_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The kernel kills the server when the thread that forked it dies; only
  // safe to ask from the main thread, whose death is the process's.
  const bool main_thread = ::gettid() == ::getpid();
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid == 0) {
    if (main_thread) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
    }
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::setpgid(0, 0);  // a Ctrl-C for the tool must not reach the server first
    ::dup2(nullh, 0);
    ::dup2(logh, 1);
    ::dup2(logh, 2);
    ::dup2(wfd, 3);
    ::close_range(4, ~0U, 0);
    ::execv(xvfb.c_str(), argv.data());
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::close(wfd);
  ::close(logh);
  ::close(nullh);
  if (pid < 0) {
    ::close(rfd);
    stop();
    throw InputError(std::string("cannot render: cannot start Xvfb (") +
                     std::strerror(fork_errno) + ")");
  }
  pid_ = pid;

  // Xvfb writes its display number to fd 3 once it accepts connections.
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  bool timed_out = false;
  while (got.find('\n') == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{rfd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      timed_out = r == 0;
      break;
    }
    char chunk[64];
    const ssize_t n = ::read(rfd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the server closed the pipe: it exited
    got.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(rfd);

  int number = -1;
  if (!got.empty() && got.find('\n') != std::string::npos) {
    try {
      number = std::stoi(got);
    } catch (...) {
      number = -1;
    }
  }
  if (number < 0) {
    std::string why;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      why = WIFEXITED(status) && WEXITSTATUS(status) == 127
                ? "could not execute " + xvfb
                : "Xvfb exited with status " + std::to_string(WIFEXITED(status)
                                                                  ? WEXITSTATUS(status)
                                                                  : 128 + WTERMSIG(status));
    } else {
      why = timed_out ? "Xvfb did not report a display within 30 s" : "Xvfb gave no display";
    }
    const std::string detail = lastLines(log, 3);
    stop();
    throw InputError("cannot render: no usable display and the private Xvfb failed to start: " +
                     why + (detail.empty() ? "" : " (" + detail + ")"));
  }
  display_ = ":" + std::to_string(number);
  track(this);
}

PrivateXServer::~PrivateXServer() { stop(); }

void PrivateXServer::stop() {
  // A forked copy of this process (a test's death test, say) shares the
  // object but not the server: only the process that started it stops it.
  if (owner_pid_ != ::getpid()) return;
  untrack(this);
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    bool reaped = false;
    for (int i = 0; i < 300 && !reaped; ++i) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      reaped = r == pid_ || (r < 0 && errno == ECHILD);
      if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!reaped) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
    pid_ = -1;
  }
  if (!dir_.empty()) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    dir_.clear();
  }
}

namespace {

struct GuardState {
  std::mutex mutex;
  std::unique_ptr<PrivateXServer> server;  // stopped at exit by the registry
  Display* connection = nullptr;           // open on connection_name
  std::string connection_name;
  // Connections to servers that died: closing them would make Xlib exit the
  // process (its I/O error handler), so they are kept, unused.
  std::vector<Display*> dead_connections;
};

// The shared connection for `name`, opened on first use and kept.
Display* connectionFor(GuardState& s, const std::string& name) {
  if (s.connection && s.connection_name == name) return s.connection;
  if (s.connection) {
    if (displayWorks(s.connection_name))
      XCloseDisplay(s.connection);
    else
      s.dead_connections.push_back(s.connection);
    s.connection = nullptr;
  }
  s.connection = XOpenDisplay(name.c_str());
  s.connection_name = name;
  if (!s.connection) throw InputError("cannot render: cannot connect to display " + name);
  return s.connection;
}

// Never destroyed: the exit hook may run after static destructors.
GuardState& guardState() {
  static GuardState* state = new GuardState;
  return *state;
}

}  // namespace

DisplayGuard::DisplayGuard() {
  GuardState& s = guardState();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.server) {
    // Someone may have changed the environment since: point it back.
    ::setenv("DISPLAY", s.server->display().c_str(), 1);
    ::setenv("XAUTHORITY", s.server->xauthority().c_str(), 1);
    if (displayWorks(s.server->display())) {
      display_ = s.server->display();
      private_ = true;
      pid_ = s.server->pid();
      connection_ = connectionFor(s, display_);
      return;
    }
    // The server died (killed from outside): VTK would abort on it.
    if (s.connection && s.connection_name == s.server->display()) {
      s.dead_connections.push_back(s.connection);
      s.connection = nullptr;
    }
    s.server.reset();
    ::unsetenv("DISPLAY");
    ::unsetenv("XAUTHORITY");
  }
  const char* env_display = std::getenv("DISPLAY");
  const std::string current = env_display ? env_display : "";
  if (displayWorks(current)) {
    display_ = current;
    connection_ = connectionFor(s, display_);
    return;
  }

  const char* env_auth = std::getenv("XAUTHORITY");
  const bool had_auth = env_auth != nullptr;
  const std::string old_auth = had_auth ? env_auth : "";
  std::string last_error;
  for (int attempt = 0; attempt < 3; ++attempt) {
    auto server = std::make_unique<PrivateXServer>();  // throws when Xvfb is missing
    ::setenv("DISPLAY", server->display().c_str(), 1);
    ::setenv("XAUTHORITY", server->xauthority().c_str(), 1);
    bool ok = false;
    for (int i = 0; i < 100 && !ok; ++i) {
      ok = displayWorks(server->display());
      if (!ok) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!ok) {
      last_error = "the private Xvfb on " + server->display() +
                   " does not accept connections or has no GLX";
      restoreEnv("DISPLAY", env_display != nullptr, current);
      restoreEnv("XAUTHORITY", had_auth, old_auth);
      continue;
    }
    display_ = server->display();
    private_ = true;
    pid_ = server->pid();
    s.server = std::move(server);
    connection_ = connectionFor(s, display_);
    return;
  }
  throw InputError("cannot render: " + last_error +
                   "; check that Mesa's software OpenGL is installed: apt-get install xvfb xauth "
                   "libgl1-mesa-dri libglx-mesa0");
}

}  // namespace topopose::render
