/** \file error.h
 * \brief The exceptions of topopose. An InputError is the user's fault (a
 * bad file, key or value: exit status 1 at the app boundary, its message
 * names what is wrong); anything else is an internal error (exit status 2).
 */
#pragma once

#include <stdexcept>
#include <string>

namespace topopose {

/** \brief Bad input: a file, key or value that is missing or malformed. The
 * message names the file, the key and what was expected. */
class InputError : public std::runtime_error {
 public:
  /** \brief The exception with message `what` (names the file, key or value). */
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace topopose
