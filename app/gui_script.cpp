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

void validate_script(const Json& script, const std::string& file) {
  try {
    if (!script.is_array()) throw InputError("", "expected a JSON array of actions, got " + engine::describe_json(script));
    if (script.size() > static_cast<std::size_t>(kMaxScriptActions))
      throw InputError("", "at most " + std::to_string(kMaxScriptActions) + " actions, got " + std::to_string(script.size()));
    // Each action and the keys it takes besides "action" (checked below by type).
    static const std::map<std::string, std::vector<std::string>> actions{
        {"run", {}},          {"wait", {}},          {"cancel", {}},        {"cancel_export", {}},
        {"quit", {}},         {"set", {}},           {"key", {"key"}},      {"step", {"value"}},
        {"iteration", {"value"}}, {"click_map", {"x", "y"}}, {"locate", {"x", "y"}}, {"drag_zone", {"zone", "to"}},
        {"drag_vertex", {"zone", "vertex", "to"}}, {"export_png", {"file"}}, {"export_video", {"file"}},
        {"save_scene", {"file"}}, {"save_trace", {"file"}}, {"screenshot", {"file"}}, {"sleep", {}},
        {"measure_fps", {}}, {"set_zone", {"zone", "definition"}}, {"add_zone", {"definition"}}, {"delete_zone", {"zone"}}};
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
