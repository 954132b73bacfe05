// Errors by kind. InputError is bad input, carrying where the problem is (a JSON path, a flag,
// an argument name) and what was wrong: app/ turns it into one line and exit code 2. SystemError
// is a failure of the system (a full disk, a helper process that died) and NumericalError one of
// our numerics (a Kriging factorization that fails however much jitter is added): exit code 1,
// and the message says which. The library throws them and never prints or exits.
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

// A numerical failure of ours, not of the input (README, "Commands"): where it happened ("kriging")
// and what failed.
class NumericalError : public SystemError {
public:
  NumericalError(std::string where, const std::string& message)
      : SystemError(where + ": " + message), where_(std::move(where)), message_(message) {}
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

private:
  std::string where_;
  std::string message_;
};

}  // namespace egompc::engine
