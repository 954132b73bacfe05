// One exception type for bad input, carrying where the problem is (a JSON path, a flag, an
// argument name) and what was wrong. The library throws it and never prints or exits;
// app/ catches it once and turns it into one line and exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace egompc::engine {

class InputError : public std::runtime_error {
public:
  // path: where, e.g. "horizon.delta" or "ego.initial_points"; message: what was expected
  // and what was found, e.g. "must be > 0, got -0.5".
  InputError(std::string path, const std::string& message)
      : std::runtime_error(path.empty() ? message : path + ": " + message), path_(std::move(path)), message_(message) {}
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }  // what() without the path
  // The same error one level down: "scene" + "horizon.h" -> "scene.horizon.h".
  InputError under(const std::string& parent) const {
    return InputError(path_.empty() ? parent : parent + "." + path_, message_);
  }

private:
  std::string path_;
  std::string message_;
};

// A failure of the system or of ours, not of the input: a full disk, a helper process that died.
// app/ turns it into one line and exit code 1.
class SystemError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

}  // namespace egompc::engine
