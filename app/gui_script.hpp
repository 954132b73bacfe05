// The actions a `gui --script` file may hold, checked before the window opens: each action an
// object with its known keys of the right types and sizes, so a bad script is one line and exit 2
// (InputError with the action's index and key), never a crash half-way through a session.
#pragma once

#include <string>

#include "engine/io/json_io.hpp"

namespace egompc::app {

constexpr int kMaxScriptActions = 100000;

// Throws engine::InputError ("FILE: [3].to: expected [x, y], got an array of 1") for the first
// bad action of `script` (read from `file`).
void validate_script(const engine::Json& script, const std::string& file);

}  // namespace egompc::app
