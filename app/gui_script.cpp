#include "app/gui_script.hpp"

#include <map>
#include <set>
#include <vector>

#include "engine/io/error.hpp"
#include "engine/mpc/model.hpp"
#include "engine/mpc/scene.hpp"
#include "render/layout.hpp"
#include "render/slices.hpp"

namespace egompc::app {

using engine::InputError;
using engine::Json;
using engine::ObjectReader;

namespace {

void require_point(const Json& v, const std::string& path) {
  const Eigen::VectorXd p = engine::json_vector(v, path);
  if (p.size() != 2) throw InputError(path, "expected [x, y], got an array of " + std::to_string(p.size()));
}

void require_vector(const Json& v, const std::string& path, int min_size, int max_size) {
  const Eigen::VectorXd p = engine::json_vector(v, path);
  if (p.size() < min_size || p.size() > max_size)
    throw InputError(path, "expected " + std::to_string(min_size) + " to " + std::to_string(max_size) +
                               " numbers, got " + std::to_string(p.size()));
}

// set FIELD VALUE: the value each field takes.
void check_set(ObjectReader& r) {
  std::string field;
  r.required("field", field);
  static const std::vector<std::string> fields{"goal", "start", "h",    "delta",  "seed",   "solver",  "mode",
                                               "lower", "upper", "dims", "layout", "layers", "colormap", "ei_scale",
                                               "partial_samples", "iterations"};
  if (std::find(fields.begin(), fields.end(), field) == fields.end()) {
    const std::string near = engine::nearest_key(field, fields);
    throw InputError(r.path_of("field"), "unknown field \"" + field + "\"" +
                                             (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
  const Json* v = r.child("value");
  if (!v) throw InputError(r.path_of("value"), "is required but missing");
  const std::string vp = r.path_of("value");
  if (field == "goal") {
    require_point(*v, vp);
  } else if (field == "start" || field == "lower" || field == "upper") {
    require_vector(*v, vp, 1, engine::kMaxStateDim);
  } else if (field == "h" || field == "seed" || field == "iterations") {
    if (!v->is_number_integer()) throw InputError(vp, "expected an integer, got " + engine::describe_json(*v));
    if (field == "iterations" && (v->get<long long>() < 0 || v->get<long long>() > 10000))
      throw InputError(vp, "expected EI iterations in [0, 10000], got " + engine::describe_json(*v));
  } else if (field == "delta") {
    (void)engine::json_number(*v, vp);
  } else if (field == "dims") {
    if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number_integer() || !(*v)[1].is_number_integer() ||
        (*v)[0].get<long long>() < 0 || (*v)[1].get<long long>() < 0 || (*v)[0].get<long long>() > 63 ||
        (*v)[1].get<long long>() > 63)
      throw InputError(vp, "expected [i, j], two coordinates of u_h in [0, 63], got " + engine::describe_json(*v));
  } else if (field == "layers") {
    static const std::set<std::string> layers = [] {  // the layouts' layer names
      std::set<std::string> names;
      for (render::SliceLayer l : render::kSliceLayers) names.insert(render::to_string(l));
      return names;
    }();
    if (!v->is_array()) throw InputError(vp, "expected an array of layer names, got " + engine::describe_json(*v));
    for (std::size_t i = 0; i < v->size(); ++i)
      if (!(*v)[i].is_string() || !layers.count((*v)[i].get<std::string>()))
        throw InputError(vp + "[" + std::to_string(i) + "]", "expected one of \"mean\", \"std\", \"truth\", \"ei\", got " +
                                                                 engine::describe_json((*v)[i]));
  } else if (field == "partial_samples") {
    if (!v->is_number_integer() || v->get<long long>() < 0 || v->get<long long>() > render::kMaxPartialSamples)
      throw InputError(vp, "expected an integer in [0, " + std::to_string(render::kMaxPartialSamples) +
                               "] (0: exact slices), got " + engine::describe_json(*v));
  } else if (field == "ei_scale") {
    if (!v->is_string() || (*v != "auto" && *v != "linear" && *v != "log"))
      throw InputError(vp, "expected \"auto\", \"linear\" or \"log\", got " + engine::describe_json(*v));
  } else if (!v->is_string()) {
    throw InputError(vp, "expected a string, got " + engine::describe_json(*v));
  } else if (field == "solver") {  // the scene reader's list, and the window's
    const auto& types = engine::solver_types();
    if (std::find(types.begin(), types.end(), v->get<std::string>()) == types.end()) {
      const std::string near = engine::nearest_key(v->get<std::string>(), types);
      throw InputError(vp, "unknown solver \"" + v->get<std::string>() + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
    }
  } else if (field == "mode" && *v != "paper" && *v != "ml") {
    throw InputError(vp, "expected \"paper\" or \"ml\", got " + engine::describe_json(*v));
  }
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
        {"measure_fps", {}}};
    std::vector<std::string> names;
    for (const auto& [k, v] : actions) names.push_back(k);
    for (std::size_t i = 0; i < script.size(); ++i) {
      const std::string path = "[" + std::to_string(i) + "]";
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
