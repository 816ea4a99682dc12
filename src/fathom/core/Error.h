#pragma once
// The library reports every failure as an exception derived from fathom::Error, carrying enough
// context (file, step, parameter) for one readable line. Front ends turn them into exit codes
// (the command) or HTTP/JSON errors (later) in one place.
#include <stdexcept>
#include <string>

namespace fathom {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The input (a file, a header, a document) is malformed, truncated or inconsistent.
class InputError : public Error {
 public:
  using Error::Error;
};

// The input is well formed but uses something fathom does not read (a codec, a voxel type).
class UnsupportedError : public InputError {
 public:
  using InputError::InputError;
};

// The operating system refused: cannot open, cannot write, file exists without --force.
class IoError : public Error {
 public:
  using Error::Error;
};

// A parameter or option is out of range, unknown, or of the wrong type. Errors found in a
// document or request carry the JSON path of the value (at()), so a server can point at it
// without reading the message.
class ParameterError : public Error {
 public:
  using Error::Error;
  // "path: message", with path() = `path` ("/render/view/width", "--fov").
  static ParameterError at(const std::string& path, const std::string& message) {
    return ParameterError((path.empty() ? std::string("/") : path) + ": " + message, path);
  }
  // The same error with `prefix: ` before its message (the file it came from); the path stays.
  ParameterError prefixed(const std::string& prefix) const { return ParameterError(prefix + ": " + what(), path_); }
  const std::string& path() const { return path_; }

 private:
  ParameterError(const std::string& message, std::string path) : Error(message), path_(std::move(path)) {}
  std::string path_;
};

// An allocation was refused before it was attempted because it would exceed the memory available.
class OutOfMemoryError : public Error {
 public:
  using Error::Error;
};

// A request was superseded or cancelled by the user.
class CancelledError : public Error {
 public:
  using Error::Error;
};

}  // namespace fathom
