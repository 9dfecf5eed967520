/** \file display.h
 * \brief An X display to render on, headless or not. Debian's VTK renders
 * through X11 only, so a process without a working DISPLAY starts a private
 * Xvfb of its own (its own display number, its own cookie) and kills it at
 * exit. DisplayGuard is what the renderer calls; PrivateXServer is the
 * Xvfb it starts, usable alone (tests, tools that render many pictures).
 */
#pragma once

#include <memory>
#include <string>

namespace topopose::render {

/** \brief True when an X server accepts a connection on `display` (e.g.
 * ":0"), with the current XAUTHORITY. Never aborts: a dead or malformed
 * display just gives false. */
bool displayWorks(const std::string& display);

/** \brief Full path of the Xvfb executable found on PATH, or "" when absent. */
std::string findXvfb();

/** \brief The message given when rendering is impossible because there is
 * no display and no Xvfb: says what to install. */
std::string missingXvfbMessage();

/** \brief A private Xvfb server owned by this object (RAII).
 *
 * The server picks a free display number itself (Xvfb -displayfd, whose
 * lock files make concurrent servers of parallel processes never collide),
 * accepts only clients holding a random cookie written to a private
 * Xauthority file, listens on no TCP port, and is killed by the destructor
 * (and by the kernel when the thread that started it dies, on Linux). */
class PrivateXServer {
 public:
  /** \brief Starts Xvfb (screen width x height x 24) and waits until it
   * accepts connections. Throws InputError saying what to install when
   * Xvfb is missing, or why it failed to start. */
  explicit PrivateXServer(int width = 1280, int height = 1024);
  ~PrivateXServer();
  PrivateXServer(const PrivateXServer&) = delete;
  PrivateXServer& operator=(const PrivateXServer&) = delete;

  /** \brief The display name, e.g. ":3". */
  const std::string& display() const { return display_; }
  /** \brief The Xauthority file holding the server's cookie. */
  const std::string& xauthority() const { return xauthority_; }
  /** \brief Process id of the Xvfb server. */
  int pid() const { return pid_; }
  /** \brief Stops the server (SIGTERM, then SIGKILL) and removes its files;
   * idempotent. */
  void stop();

 private:
  std::string display_;
  std::string xauthority_;
  std::string dir_;  ///< private folder holding the Xauthority file and the log
  int pid_ = -1;
  int owner_pid_ = -1;  ///< the process that started it (a fork must not kill it)
};

/** \brief Ensures this process has a usable X display, before any VTK
 * render window is created.
 *
 * Uses DISPLAY when a server accepts connections on it; otherwise (unset,
 * empty, or a dead server, which would make VTK abort the process) starts
 * one private Xvfb for the whole process, points DISPLAY and XAUTHORITY at
 * it, and kills it at process exit. Idempotent and thread-safe: every
 * guard of a process shares the same server (started again if it died). Throws InputError when no
 * display can be had (the message says what to install). */
class DisplayGuard {
 public:
  DisplayGuard();
  /** \brief The display in use, e.g. ":0". */
  const std::string& display() const { return display_; }
  /** \brief True when the display is the process's private Xvfb. */
  bool privateServer() const { return private_; }
  /** \brief Process id of the private Xvfb, -1 when the display is not ours. */
  int privateServerPid() const { return pid_; }
  /** \brief An Xlib `Display*` open on display(), shared by the process and
   * kept open (so that the GL driver is loaded once, not once a picture);
   * give it to VTK with vtkRenderWindow::SetDisplayId. Never close it. */
  void* connection() const { return connection_; }

 private:
  std::string display_;
  bool private_ = false;
  int pid_ = -1;
  void* connection_ = nullptr;
};

}  // namespace topopose::render
