// The window's editable fields, one list. The scene editor's rows, a script's `set`, the script
// checker and `egompc gui --help` all read it, so every field the window edits is one a script
// can set (a test walks the list), and the solver options come from the options' own field
// lists (engine/io/options.hpp): a new option appears in the window and in scripts by itself.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/io/json_io.hpp"
#include "engine/mpc/scene.hpp"
#include "render/frame.hpp"

namespace egompc::app {

// What the window shows, besides the scene: the layout and its layers, how the frame draws the
// slices, and how fast Play steps.
struct ViewSettings {
  std::string layout = "dashboard";
  bool show_layer[4] = {true, true, false, true};  // render::kSliceLayers: mean, std, truth, EI
  // The slices' two coordinates, colormap, EI scale and partial dependence, as every frame
  // takes them (the step and iteration are the timeline's, set per frame).
  render::FrameSpec frame;
  double play_speed = 4.0;                         // steps per second
  bool operator==(const ViewSettings&) const = default;
};

struct EditField {
  std::string name;     // a script's "field": "h", "goal", "solver.ego.trust_region", ...
  std::string help;     // the value it takes
  bool scene = true;    // false: a view setting, applied without a re-run
  engine::Json example;  // a valid value unlike the default scene's (for the help and the tests)
  std::vector<std::string> choices;  // a field of named values: the names its setter takes (the window's combo)
  // Checks `value` (InputError naming `path`, what was expected and what was found) and sets it.
  // Scene fields leave the scene's cross-field validate() to the caller.
  std::function<void(engine::Scene&, ViewSettings&, const engine::Json& value, const std::string& path)> apply;
};

const std::vector<EditField>& edit_fields();
// Where a dotted field name sits in a scene's JSON: "solver.ego.trust_region" -> /solver/ego/trust_region.
engine::Json::json_pointer scene_json_pointer(const std::string& name);
// The field named `name`, or InputError naming `path` with the nearest name.
const EditField& edit_field(const std::string& name, const std::string& path = "field");
// Sets field `name` to `value` in the scene or the view; for a scene field, the scene is then
// validated whole (InputError on a value that breaks it, the scene unchanged).
void set_edit_field(engine::Scene& scene, ViewSettings& view, const std::string& name, const engine::Json& value,
                    const std::string& path = "value");

}  // namespace egompc::app
