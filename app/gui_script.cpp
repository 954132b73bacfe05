#include "app/gui_script.hpp"

#include <map>
#include <vector>

#include "app/gui_fields.hpp"
#include "engine/io/error.hpp"
#include "engine/mpc/scene.hpp"

namespace egompc::app {

using engine::InputError;
using engine::Json;
using engine::ObjectReader;

namespace {

void require_point(const Json& v, const std::string& path) {
  const Eigen::VectorXd p = engine::json_vector(v, path);
  if (p.size() != 2) throw InputError(path, "expected [x, y], got an array of " + std::to_string(p.size()));
}

// set FIELD VALUE: a field of the window's one list (app/gui_fields.hpp), its value checked by the
// field's own setter on the default scene (the scene's cross-field rules wait for the window's).
void check_set(ObjectReader& r) {
  std::string field;
  r.required("field", field);
  const EditField& f = edit_field(field, r.path_of("field"));
  const Json* v = r.child("value");
  if (!v) throw InputError(r.path_of("value"), "is required but missing");
  engine::Scene scene = engine::default_scene();
  ViewSettings view;
  f.apply(scene, view, *v, r.path_of("value"));
}

}  // namespace

const std::vector<ScriptAction>& script_actions() {
  static const std::vector<ScriptAction> a{
      {"run", {}, {}, "run the scene's closed loop in the background (the Run button)"},
      {"wait", {}, {}, "wait until the run has finished"},
      {"cancel", {}, {}, "cancel the run in progress"},
      {"set", {"field", "value"}, {}, "set a field of the editor (`egompc options` for the solver's; see the field list)"},
      {"key", {"key"}, {}, "press a key: space (play or pause), left, right, home, end (steps), ctrl+s (save the scene), ctrl+e (export the frame)"},
      {"step", {"value"}, {}, "show this step of the run (the step scrubber)"},
      {"iteration", {"value"}, {}, "show this EGO iteration of the step, an index from 0 (-1: the last), as the iteration scrubber does"},
      {"click_map", {"x", "y"}, {}, "click the map at (x, y), in metres: moves the goal"},
      {"locate", {"x", "y"}, {"slice"}, "print the window pixel of map point (x, y), for external drivers; with \"slice\": true, of the point (x, y) of u_h's two coordinates on the first 2-D slice"},
      {"drag_zone", {"zone", "to"}, {}, "drag zone ZONE (from 0) so that its centre is at TO = [x, y]"},
      {"drag_vertex", {"zone", "vertex", "to"}, {}, "drag a polygon's vertex to TO = [x, y]"},
      {"set_zone", {"zone", "definition"}, {}, "replace zone ZONE by DEFINITION (a zone as a scene holds it: what a mouse drag emits)"},
      {"add_zone", {"definition"}, {}, "add a zone (a scene's zone object)"},
      {"delete_zone", {"zone"}, {}, "delete zone ZONE"},
      {"export_png", {"file"}, {}, "write the view as a PNG (the window's --out folder, or a path)"},
      {"export_video", {"file"}, {}, "render every step to an MP4 or GIF in the background"},
      {"cancel_export", {}, {}, "cancel the video export in progress"},
      {"save_scene", {"file"}, {}, "save the edited scene as JSON"},
      {"save_trace", {"file"}, {}, "save the run's trace (JSON Lines)"},
      {"screenshot", {"file"}, {}, "write the whole window, panels and all, as a PNG at the next frame"},
      {"sleep", {}, {"seconds"}, "keep the window live for SECONDS (0 to 600, default 1), e.g. for an external driver"},
      {"measure_fps", {}, {"frames"}, "draw FRAMES frames (1 to 100,000, default 60), the dashboard redrawn each, and print the frame rate"},
      {"quit", {}, {}, "close the window (a --screenshot of the command line is written first, of the last frame)"},
  };
  return a;
}

std::string script_actions_markdown() {
  std::string md = "| action | keys | optional keys | what it does |\n|---|---|---|---|\n";
  auto keys = [](const std::vector<std::string>& ks) {
    std::string out;
    for (const auto& k : ks) out += (out.empty() ? "`" : ", `") + k + "`";
    return out.empty() ? std::string("-") : out;
  };
  for (const auto& a : script_actions())
    md += std::string("| `") + a.name + "` | " + keys(a.required) + " | " + keys(a.optional) + " | " + a.help + " |\n";
  return md;
}

void validate_script(const Json& script, const std::string& file) {
  try {
    if (!script.is_array()) throw InputError("", "expected a JSON array of actions, got " + engine::describe_json(script));
    if (script.size() > static_cast<std::size_t>(kMaxScriptActions))
      throw InputError("", "at most " + std::to_string(kMaxScriptActions) + " actions, got " + std::to_string(script.size()));
    // Each action and the keys it needs besides "action" (checked below by type), from the one list.
    static const std::map<std::string, std::vector<std::string>> actions = [] {
      std::map<std::string, std::vector<std::string>> m;
      for (const auto& a : script_actions())
        m[a.name] = std::string(a.name) == "set" ? std::vector<std::string>{} : a.required;  // set: check_set
      return m;
    }();
    std::vector<std::string> names;
    for (const auto& [k, v] : actions) names.push_back(k);
    for (std::size_t i = 0; i < script.size(); ++i) {
      std::string path = "[";  // appended, not "[" + ...: GCC 12's false -Wrestrict (its bug 105329)
      path += std::to_string(i) + "]";
      ObjectReader r(script[i], path);
      std::string what;
      r.required("action", what);
      const auto it = actions.find(what);
      if (it == actions.end()) {
        const std::string near = engine::nearest_key(what, names);
        throw InputError(r.path_of("action"), "unknown action \"" + what + "\"" +
                                                  (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
      }
      if (what == "set") check_set(r);
      for (const std::string& key : it->second) {
        if (!r.has(key)) throw InputError(r.path_of(key), "is required by \"" + what + "\" but missing");
        if (key == "to") {
          require_point(*r.child(key), r.path_of(key));
        } else if (key == "definition") {  // a zone as a scene holds it: {"shape": "box", ...}
          (void)engine::zone_from_json(*r.child(key), r.path_of(key));
        } else if (key == "x" || key == "y") {
          double x;
          r.read(key, x);
        } else if (key == "zone" || key == "vertex" || key == "value") {
          int k;
          r.read(key, k);
        } else {  // key, file
          std::string s;
          r.read(key, s);
          if (s.empty()) throw InputError(r.path_of(key), "must not be empty");
        }
      }
      if (what == "locate" && r.has("slice")) {
        bool b;
        r.read("slice", b);
      }
      if (what == "sleep" && r.has("seconds")) {
        double s;
        r.read("seconds", s);
        if (!(s >= 0.0 && s <= 600.0)) throw InputError(r.path_of("seconds"), "must be in [0, 600], got " + engine::format_number(s));
      }
      if (what == "measure_fps" && r.has("frames")) {
        int f;
        r.read("frames", f);
        engine::require_in_range(f, 1, 100000, r.path_of("frames"));
      }
      r.finish();
    }
  } catch (const InputError& e) {
    throw engine::in_file(file, e);
  }
}

}  // namespace egompc::app
