#pragma once

#include <stdexcept>
#include <string>

namespace omninav {

// The library throws only these at its edges; the CLI maps them to exit codes
// (see README: both are exit code 2). Internal invariants are asserted instead.

// `text` with every byte that is not printable ASCII or part of valid UTF-8 written as
// \xNN, so that a binary file's bytes never reach the terminal raw. Error messages are
// made with it.
std::string EscapeForMessage(const std::string& text);

// Bad input: a file whose content is wrong. The message names the file, the
// line (when there is one) and the offending value.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& what);
  InputError(const std::string& file, const std::string& what);

  const std::string& file() const { return file_; }
  // 0 when the error is not tied to a line.
  int line() const { return line_; }

 private:
  std::string file_;
  int line_ = 0;
};

// The file system refused: a file that cannot be opened, read, written or renamed.
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& path, const std::string& what);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The user asked to stop (SIGINT, SIGTERM); thrown from progress callbacks so that
// outputs are cleaned up or completed on the way out.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace omninav
