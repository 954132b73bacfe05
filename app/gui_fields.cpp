#include "app/gui_fields.hpp"

#include <algorithm>
#include <cmath>

#include "engine/io/error.hpp"
#include "engine/mpc/model.hpp"
#include "engine/opt/baseline_solvers.hpp"
#include "engine/opt/reference_solvers.hpp"
#include "render/layout.hpp"
#include "render/slices.hpp"

namespace egompc::app {

using namespace egompc::engine;

namespace {

Eigen::VectorXd vector_of(const Json& v, const std::string& path, int min_size, int max_size) {
  const Eigen::VectorXd p = json_vector(v, path);
  if (min_size == 2 && max_size == 2 && p.size() != 2)
    throw InputError(path, "expected [x, y], got an array of " + std::to_string(p.size()));
  if (p.size() < min_size || p.size() > max_size)
    throw InputError(path, "expected " + std::to_string(min_size) + " to " + std::to_string(max_size) + " numbers, got " +
                               std::to_string(p.size()));
  return p;
}

long long integer_of(const Json& v, const std::string& path, long long lo, long long hi) {
  if (!v.is_number_integer()) throw InputError(path, "expected an integer, got " + describe_json(v));
  const long long k = v.get<long long>();
  if (k < lo || k > hi)
    throw InputError(path, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                               std::to_string(k));
  return k;
}

std::string choice_of(const Json& v, const std::string& path, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  if (!v.is_string()) throw InputError(path, "expected one of " + list + ", got " + describe_json(v));
  const std::string s = v.get<std::string>();
  if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return s;
  const std::string near = nearest_key(s, allowed);
  throw InputError(path, "expected one of " + list + ", got \"" + s + "\"" +
                             (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

EditField scene_field(std::string name, std::string help, Json example,
                      std::function<void(Scene&, const Json&, const std::string&)> set) {
  return {std::move(name), std::move(help), true, std::move(example), {},
          [set](Scene& s, ViewSettings&, const Json& v, const std::string& p) { set(s, v, p); }};
}
EditField view_field(std::string name, std::string help, Json example,
                     std::function<void(ViewSettings&, const Json&, const std::string&)> set) {
  return {std::move(name), std::move(help), false, std::move(example), {},
          [set](Scene&, ViewSettings& w, const Json& v, const std::string& p) { set(w, v, p); }};
}

// A valid value of an option unlike `defaults`' (for the list's example): the next integer, half
// the number (or a half when it is 0), the other flag, the other choice.
template <class T>
Json example_value(const T& defaults, const OptionField<T>& f) {
  const Json d = option_fields_to_json(defaults, OptionFields<T>{f}).at(f.key);
  switch (f.member.index()) {
    case 0: {
      const int k = d.get<int>();
      if (k == 0 && f.range.zero_means) return static_cast<int>(f.range.lo);
      return k + 1 <= f.range.hi ? k + 1 : k - 1;
    }
    case 1: {
      const double x = d.get<double>();
      return x != 0.0 ? 0.5 * x : std::min(0.5, 0.5 * f.range.hi);
    }
    case 2: return !d.get<bool>();
    default: {
      for (const auto& c : option_choices(f))
        if (c != d.get<std::string>()) return c;
      return d;
    }
  }
}

// "solver.ego.kriging.nugget" and its kind: set through the scene's JSON, so the options' own
// reader checks the type and the range, and the scene's reader the whole.
template <class T>
void add_option_fields(std::vector<EditField>& out, const std::string& prefix, const T& defaults,
                       const OptionFields<T>& fields) {
  for (const auto& f : fields) {
    const std::string name = prefix + "." + f.key;
    std::string help = std::string(option_kind(f)) + ", " + option_range_text(f) + ": " + f.help;
    EditField e = scene_field(name, help, example_value(defaults, f), [name](Scene& s, const Json& v, const std::string& p) {
      Json j = to_json(s);
      j[scene_json_pointer(name)] = v;
      try {
        s = scene_from_json(j, !s.builtin_model());
      } catch (const InputError& e) {  // "[3].value: solver.ego.trust_region: must be >= 0, got -1"
        throw InputError(p, e.what());
      }
    });
    e.choices = option_choices(f);
    out.push_back(std::move(e));
  }
}

std::vector<EditField> make_fields() {
  // The named values of four fields: their setters check against these, the window's combos list them.
  const std::vector<std::string> modes{"paper", "ml"}, colormaps{"", "viridis", "magma", "diverging"},
      ei_scales{"auto", "linear", "log"};
  std::vector<EditField> f;
  f.push_back(scene_field("goal", "[x, y], m (also a click on the map)", Json{20, 20}, [](Scene& s, const Json& v, const std::string& p) {
    const Eigen::VectorXd g = vector_of(v, p, 2, 2);
    s.goal = {g[0], g[1]};
  }));
  f.push_back(scene_field("start", "the start state, as many numbers as the model's state", Json{2, 4, 1},
                          [](Scene& s, const Json& v, const std::string& p) { s.start = vector_of(v, p, 1, kMaxStateDim); }));
  f.push_back(scene_field("lower", "the controls' lower bounds, one per control", Json{-0.5},
                          [](Scene& s, const Json& v, const std::string& p) { s.controls.lo = vector_of(v, p, 1, kMaxStateDim); }));
  f.push_back(scene_field("upper", "the controls' upper bounds, one per control", Json{0.5},
                          [](Scene& s, const Json& v, const std::string& p) { s.controls.hi = vector_of(v, p, 1, kMaxStateDim); }));
  f.push_back(scene_field("h", "horizon steps, 1 to 64 (m h at most 20)", 4, [](Scene& s, const Json& v, const std::string& p) {
    s.horizon.h = static_cast<int>(integer_of(v, p, 1, 64));
  }));
  f.push_back(scene_field("delta", "the time step, s", 0.25, [](Scene& s, const Json& v, const std::string& p) {
    s.horizon.delta = json_number(v, p);
  }));
  f.push_back(scene_field("seed", "the run's seed, a non-negative integer", 7, [](Scene& s, const Json& v, const std::string& p) {
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<long long>() < 0))
      throw InputError(p, "expected a non-negative integer, got " + describe_json(v));
    s.seed = v.get<std::uint64_t>();
  }));
  f.push_back(scene_field("solver", "the solver: ego, random, mppi, ...", "mppi", [](Scene& s, const Json& v, const std::string& p) {
    s.solver.type = choice_of(v, p, solver_types());
  }));
  f.back().choices = solver_types();
  f.push_back(scene_field("mode", "EGO's preset, paper or ml (its options reset to the preset's)", "ml",
                          [modes](Scene& s, const Json& v, const std::string& p) {
                            s.solver.mode = choice_of(v, p, modes);
                            s.solver.ego = ego_preset(s.solver.mode);
                          }));
  f.back().choices = modes;
  f.push_back(scene_field("iterations", "EI iterations, 0 to 10,000 (the same as solver.ego.iterations)", 4,
                          [](Scene& s, const Json& v, const std::string& p) {
                            s.solver.ego.iterations = static_cast<int>(integer_of(v, p, 0, 10000));
                          }));
  f.push_back(scene_field("solver.warm_start", "bool: start each step from the shifted previous plan", true,
                          [](Scene& s, const Json& v, const std::string& p) {
                            if (!v.is_boolean()) throw InputError(p, "expected true or false, got " + describe_json(v));
                            s.solver.warm_start = v.get<bool>();
                          }));
  const SolverSpec defaults;
  add_option_fields(f, "solver.ego", defaults.ego, ego_option_fields());
  add_option_fields(f, "solver.ego.kriging", defaults.ego.kriging, kriging_option_fields());
  add_option_fields(f, "solver.ego.ars", defaults.ego.ars, ars_option_fields());
  add_option_fields(f, "solver.mppi", defaults.mppi, mppi_option_fields());
  add_option_fields(f, "solver.cem", defaults.cem, cem_option_fields());
  add_option_fields(f, "solver.gradient", defaults.gradient, gradient_option_fields());
  add_option_fields(f, "solver.subplex", defaults.subplex, subplex_option_fields());
  add_option_fields(f, "solver.reference", defaults.reference, reference_option_fields());

  f.push_back(view_field("dims", "[i, j]: the two coordinates of u_h of the slices, 0 to 63", Json{1, 2},
                         [](ViewSettings& w, const Json& v, const std::string& p) {
                           if (!v.is_array() || v.size() != 2)
                             throw InputError(p, "expected [i, j], two coordinates of u_h in [0, 63], got " + describe_json(v));
                           w.frame.dim_x = static_cast<int>(integer_of(v[0], p + "[0]", 0, 63));
                           w.frame.dim_y = static_cast<int>(integer_of(v[1], p + "[1]", 0, 63));
                         }));
  f.push_back(view_field("layout", "a layout's name (dashboard, surrogate, map, plans, kriging, matrix) or a layout file",
                         "surrogate", [](ViewSettings& w, const Json& v, const std::string& p) {
                           if (!v.is_string() || v.get<std::string>().empty())
                             throw InputError(p, "expected a layout name or file, got " + describe_json(v));
                           w.layout = v.get<std::string>();
                         }));
  f.push_back(view_field("layers", "the dashboard's slice layers: a list of mean, std, truth, ei", Json{"mean", "truth"},
                         [](ViewSettings& w, const Json& v, const std::string& p) {
                           std::vector<std::string> names;
                           for (render::SliceLayer l : render::kSliceLayers) names.push_back(render::to_string(l));
                           if (!v.is_array()) throw InputError(p, "expected an array of layer names, got " + describe_json(v));
                           bool show[4] = {false, false, false, false};
                           for (std::size_t i = 0; i < v.size(); ++i) {
                             const std::string n = choice_of(v[i], p + "[" + std::to_string(i) + "]", names);
                             show[std::find(names.begin(), names.end(), n) - names.begin()] = true;
                           }
                           std::copy(std::begin(show), std::end(show), w.show_layer);
                         }));
  f.push_back(view_field("colormap", "\"\" (each layer's own), viridis, magma or diverging", "magma",
                         [colormaps](ViewSettings& w, const Json& v, const std::string& p) {
                           w.frame.colormap = choice_of(v, p, colormaps);
                         }));
  f.back().choices = colormaps;
  f.push_back(view_field("ei_scale", "auto, linear or log", "log", [ei_scales](ViewSettings& w, const Json& v, const std::string& p) {
    w.frame.ei_scale = choice_of(v, p, ei_scales);
  }));
  f.back().choices = ei_scales;
  f.push_back(view_field("partial_samples", "0 (exact slices) or samples of partial dependence, to 1024", 64,
                         [](ViewSettings& w, const Json& v, const std::string& p) {
                           w.frame.partial_samples = static_cast<int>(integer_of(v, p, 0, render::kMaxPartialSamples));
                         }));
  f.push_back(view_field("zoom", "true: the slices over the step's samples (render --zoom), false: over the whole box", true,
                         [](ViewSettings& w, const Json& v, const std::string& p) {
                           if (!v.is_boolean()) throw InputError(p, "expected true or false, got " + describe_json(v));
                           w.frame.zoom = v.get<bool>();
                         }));
  f.push_back(view_field("play_speed", "steps per second of Play, 0.5 to 20", 8.0, [](ViewSettings& w, const Json& v, const std::string& p) {
    const double x = json_number(v, p);
    if (!(x >= 0.5 && x <= 20.0)) throw InputError(p, "must be in [0.5, 20], got " + format_number(x));
    w.play_speed = x;
  }));
  return f;
}

}  // namespace

Json::json_pointer scene_json_pointer(const std::string& name) {
  std::string p = "/" + name;
  std::replace(p.begin(), p.end(), '.', '/');
  return Json::json_pointer(p);
}

const std::vector<EditField>& edit_fields() {
  static const std::vector<EditField> fields = make_fields();
  return fields;
}

const EditField& edit_field(const std::string& name, const std::string& path) {
  const auto& fields = edit_fields();
  for (const auto& f : fields)
    if (f.name == name) return f;
  std::vector<std::string> names;
  for (const auto& f : fields) names.push_back(f.name);
  const std::string near = nearest_key(name, names);
  throw InputError(path, "unknown field \"" + name + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

void set_edit_field(Scene& scene, ViewSettings& view, const std::string& name, const Json& value, const std::string& path) {
  const EditField& f = edit_field(name);
  Scene s = scene;
  ViewSettings w = view;
  f.apply(s, w, value, path);
  if (f.scene) s.validate();
  scene = std::move(s);
  view = w;
}

}  // namespace egompc::app
