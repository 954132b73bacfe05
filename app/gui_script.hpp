// The actions a `gui --script` file may hold, checked before the window opens: each action an
// object with its known keys of the right types and sizes, so a bad script is one line and exit 2
// (InputError with the action's index and key), never a crash half-way through a session.
#pragma once

#include <string>
#include <vector>

#include "engine/io/json_io.hpp"

namespace egompc::app {

constexpr int kMaxScriptActions = 100000;

// One action a script may hold: its name, the keys it needs and may have besides "action", and
// what it does. The one list of actions: the checker below and `egompc gui --actions` (the
// README's table of actions, tested to be current) read it.
struct ScriptAction {
  const char* name;
  std::vector<std::string> required, optional;
  const char* help;
};
const std::vector<ScriptAction>& script_actions();
// The actions as a Markdown table (`egompc gui --actions`).
std::string script_actions_markdown();

// Throws engine::InputError ("FILE: [3].to: expected [x, y], got an array of 1") for the first
// bad action of `script` (read from `file`).
void validate_script(const engine::Json& script, const std::string& file);

}  // namespace egompc::app
