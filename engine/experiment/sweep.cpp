#include "engine/experiment/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace egompc::engine {

namespace {

// FNV-1a, 64 bits: stable across machines and builds, unlike std::hash.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex16(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

struct PathPart {
  std::string key;   // an object key, or "" for an array index
  std::size_t index = 0;
};

// "zones[0].radius" -> zones, [0], radius. InputError naming `field` if malformed.
std::vector<PathPart> parse_path(const std::string& path, const std::string& field) {
  std::vector<PathPart> parts;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) {
    return InputError(field, "expected a scene path such as \"horizon.h\" or \"zones[0].radius\"; \"" + path + "\" " + why);
  };
  if (path.empty()) throw bad("is empty");
  if (path.size() > 200) throw bad("is longer than 200 characters");
  while (i < path.size()) {
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j == i) throw bad("has an empty part at character " + std::to_string(i + 1));
    parts.push_back({path.substr(i, j - i), 0});
    i = j;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) throw bad("has an unclosed or empty index");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
        throw bad("has an index that is not a small whole number");
      parts.push_back({"", static_cast<std::size_t>(std::stoul(digits))});
      i = close + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') throw bad("has '" + std::string(1, path[i]) + "' after an index");
      ++i;
      if (i == path.size()) throw bad("ends with '.'");
    }
  }
  return parts;
}

Json* json_at(Json& j, const std::vector<PathPart>& parts) {
  Json* at = &j;
  for (const auto& p : parts) {
    if (!p.key.empty()) {
      if (!at->is_object() || !at->contains(p.key)) return nullptr;
      at = &(*at)[p.key];
    } else {
      if (!at->is_array() || p.index >= at->size()) return nullptr;
      at = &(*at)[p.index];
    }
  }
  return at;
}

// The keys of the object at the parent of `parts`, for a "did you mean" hint.
std::string hint_for(const Json& scene, const std::vector<PathPart>& parts) {
  const Json* at = &scene;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    const auto& p = parts[k];
    if (!p.key.empty()) {
      if (!at->is_object() || !at->contains(p.key)) return "";
      at = &(*at)[p.key];
    } else {
      if (!at->is_array() || p.index >= at->size()) return "";
      at = &(*at)[p.index];
    }
  }
  if (!at->is_object() || parts.back().key.empty()) return "";
  std::vector<std::string> keys;
  for (auto it = at->begin(); it != at->end(); ++it) keys.push_back(it.key());
  const std::string near = nearest_key(parts.back().key, keys);
  return near.empty() ? "" : "; did you mean \"" + near + "\"?";
}

const char* kind_of(const Json& j) {
  if (j.is_number()) return "a number";
  if (j.is_boolean()) return "true or false";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

bool same_kind(const Json& a, const Json& b) {
  return (a.is_number() && b.is_number()) || (a.is_boolean() && b.is_boolean()) || (a.is_string() && b.is_string()) ||
         (a.is_array() && b.is_array()) || (a.is_object() && b.is_object());
}

// The values of one path: an array, {"from", "to", "step"} (whole numbers), or
// {"from", "to", "count", "log"} (numbers evenly spaced, or evenly in log).
std::vector<Json> axis_values(const Json& v, const std::string& field) {
  std::vector<Json> out;
  if (v.is_array()) {
    if (v.empty()) throw InputError(field, "expected at least one value, got an empty array");
    if (v.size() > kMaxSweepAxisValues)
      throw InputError(field, "expected at most " + std::to_string(kMaxSweepAxisValues) + " values, got " + std::to_string(v.size()));
    for (const auto& x : v) out.push_back(x);
  } else if (v.is_object()) {
    ObjectReader r(v, field);
    if (r.has("count")) {
      double from = 0, to = 0;
      int count = 0;
      bool log = false;
      r.required("from", from);
      r.required("to", to);
      r.required("count", count);
      r.read("log", log);
      r.finish();
      require_finite(from, r.path_of("from"));
      require_finite(to, r.path_of("to"));
      require_in_range(count, 1, static_cast<int>(kMaxSweepAxisValues), r.path_of("count"));
      if (log && (from <= 0 || to <= 0)) throw InputError(field, "a log range needs from and to > 0, got " + format_number(from) + " and " + format_number(to));
      for (int i = 0; i < count; ++i) {
        const double t = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
        out.emplace_back(log ? std::exp(std::log(from) + t * (std::log(to) - std::log(from))) : from + t * (to - from));
      }
    } else {
      const Json* from = r.child("from");
      const Json* to = r.child("to");
      const Json* step = r.child("step");
      r.finish();
      auto whole = [&](const Json* j, const std::string& key, long long fallback) -> long long {
        if (!j) {
          if (key == "step") return fallback;
          throw InputError(r.path_of(key), "is required but missing (a range is {\"from\", \"to\"[, \"step\"]} or {\"from\", \"to\", \"count\"})");
        }
        if (!j->is_number_integer()) throw InputError(r.path_of(key), "expected a whole number, got " + describe_json(*j));
        const long long x = j->get<long long>();
        if (x < -(1LL << 53) || x > (1LL << 53)) throw InputError(r.path_of(key), "expected a whole number within +-2^53, got " + describe_json(*j));
        return x;
      };
      const long long a = whole(from, "from", 0), b = whole(to, "to", 0), s = whole(step, "step", 1);
      if (s <= 0) throw InputError(r.path_of("step"), "must be > 0, got " + std::to_string(s));
      if (b < a) throw InputError(r.path_of("to"), "must be >= from (" + std::to_string(a) + "), got " + std::to_string(b));
      const long long n = (b - a) / s + 1;
      if (n > static_cast<long long>(kMaxSweepAxisValues))
        throw InputError(field, "the range has " + std::to_string(n) + " values; at most " + std::to_string(kMaxSweepAxisValues));
      for (long long x = a; x <= b; x += s) out.push_back(x >= 0 ? Json(static_cast<std::uint64_t>(x)) : Json(x));
    }
  } else {
    throw InputError(field, "expected an array of values or a range {\"from\", \"to\"}, got " + describe_json(v));
  }
  return out;
}

std::vector<std::string> string_list(const Json& j, const std::string& field, std::size_t max) {
  if (!j.is_array()) throw InputError(field, "expected an array of strings, got " + describe_json(j));
  if (j.size() > max) throw InputError(field, "expected at most " + std::to_string(max) + " entries, got " + std::to_string(j.size()));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string()) throw InputError(field + "[" + std::to_string(i) + "]", "expected a string, got " + describe_json(j[i]));
    out.push_back(j[i].get<std::string>());
  }
  return out;
}

std::string join_quoted(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "\"" : ", \"") + x + "\"";
  return s;
}

}  // namespace

const Json* json_at_path(const Json& j, const std::string& path) {
  return json_at(const_cast<Json&>(j), parse_path(path, "path"));
}

const std::vector<std::string>& sweep_metrics() {
  static const std::vector<std::string> m{"closed_loop_cost", "time_to_goal",   "control_energy",   "min_clearance",
                                          "final_distance",   "closest_approach", "evaluations",    "steps",
                                          "step_ms_median",   "step_ms_max",    "modelled_step_ms_median"};
  return m;
}

std::size_t SweepSpec::run_count() const {
  std::size_t n = scenes.size() * std::max<std::size_t>(solvers.size(), 1);
  for (const auto& a : axes) n *= a.size();
  return n;
}

std::vector<std::string> SweepSpec::swept_paths() const {
  std::vector<std::string> out;
  for (const auto& a : axes)
    for (const auto& p : a.paths) out.push_back(p);
  return out;
}

SweepSpec sweep_spec_from_json(const Json& j, const std::string& base_dir) {
  if (!j.is_object()) throw InputError("", "expected a sweep spec (a JSON object), got " + describe_json(j));
  SweepSpec s;
  ObjectReader r(j, "");
  std::string format;
  r.read("format", format);
  if (!format.empty() && format != "egompc-sweep") throw InputError("format", "expected \"egompc-sweep\", got \"" + format + "\"");
  r.required("name", s.name);
  if (s.name.empty() || s.name.size() > 100) throw InputError("name", "expected 1 to 100 characters, got " + std::to_string(s.name.size()));
  r.read("title", s.title);
  r.read("description", s.description);
  r.read("reference", s.reference);
  r.read("traces", s.traces);
  r.accept("fingerprint");  // written into a results folder's copy with the run count; recomputed, not read
  r.accept("runs");

  // Scenes: files (relative to the spec) or inline objects, each loaded and validated in full.
  const Json* scenes = r.child("scenes");
  if (!scenes) throw InputError("scenes", "is required but missing (a list of scene files or scene objects)");
  if (!scenes->is_array() || scenes->empty())
    throw InputError("scenes", "expected a non-empty array of scene files or scene objects, got " + describe_json(*scenes));
  if (scenes->size() > kMaxSweepScenes)
    throw InputError("scenes", "expected at most " + std::to_string(kMaxSweepScenes) + " scenes, got " + std::to_string(scenes->size()));
  for (std::size_t i = 0; i < scenes->size(); ++i) {
    const std::string field = "scenes[" + std::to_string(i) + "]";
    const Json& e = (*scenes)[i];
    Scene scene;
    if (e.is_string()) {
      namespace fs = std::filesystem;
      fs::path p = e.get<std::string>();
      if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
      try {
        scene = load_scene(p.string());
      } catch (const InputError& err) {
        throw InputError(field, err.what());
      }
    } else if (e.is_object()) {
      try {
        scene = scene_from_json(e);
      } catch (const InputError& err) {
        throw InputError(err.path().empty() ? field : field + "." + err.path(), err.message());
      }
    } else {
      throw InputError(field, "expected a scene file name or a scene object, got " + describe_json(e));
    }
    if (std::find(s.scene_names.begin(), s.scene_names.end(), scene.name) != s.scene_names.end())
      throw InputError(field + ".name", "two scenes are named \"" + scene.name + "\"; each scene of a sweep needs its own name");
    s.scene_names.push_back(scene.name);
    s.scenes.push_back(to_json(scene));
  }

  if (const Json* sv = r.child("solvers")) {
    s.solvers = string_list(*sv, "solvers", kMaxSweepItems);
    const auto names = solver_names();
    for (std::size_t i = 0; i < s.solvers.size(); ++i) {
      const std::string field = "solvers[" + std::to_string(i) + "]";
      if (std::find(names.begin(), names.end(), s.solvers[i]) == names.end())
        throw InputError(field, "expected one of " + join_quoted(names) + ", got \"" + s.solvers[i] + "\"");
      if (std::find(s.solvers.begin(), s.solvers.begin() + static_cast<long>(i), s.solvers[i]) != s.solvers.begin() + static_cast<long>(i))
        throw InputError(field, "\"" + s.solvers[i] + "\" is listed twice");
    }
  }

  // Axes: each an object of path -> values; several paths in one axis vary together.
  std::set<std::string> seen;
  if (const Json* vary = r.child("vary")) {
    if (!vary->is_array()) throw InputError("vary", "expected an array of axes such as [{\"seed\": {\"from\": 1, \"to\": 20}}], got " + describe_json(*vary));
    if (vary->size() > kMaxSweepAxes) throw InputError("vary", "expected at most " + std::to_string(kMaxSweepAxes) + " axes, got " + std::to_string(vary->size()));
    for (std::size_t a = 0; a < vary->size(); ++a) {
      const std::string afield = "vary[" + std::to_string(a) + "]";
      const Json& ax = (*vary)[a];
      if (!ax.is_object() || ax.empty())
        throw InputError(afield, "expected an object of scene paths and their values, such as {\"horizon.h\": [2, 3]}, got " + describe_json(ax));
      SweepAxis axis;
      for (auto it = ax.begin(); it != ax.end(); ++it) {
        const std::string& path = it.key();
        const std::string field = afield + "." + path;
        const auto parts = parse_path(path, afield);
        if (path == "name" || path == "solver.type" || path == "solver.mode" || path == "solver")
          throw InputError(field, path == "name" ? "a scene's name is its identity and cannot vary; list several scenes instead"
                                                 : "the solver varies through the spec's \"solvers\" list (\"ego-paper\", \"ego-ml\", \"mppi\", ...)");
        if (!seen.insert(path).second) throw InputError(field, "\"" + path + "\" varies in two axes; a path may vary in one only");
        std::vector<Json> values = axis_values(it.value(), field);
        for (std::size_t k = 0; k < s.scenes.size(); ++k) {
          Json& scene = s.scenes[k];
          const Json* at = json_at(scene, parts);
          if (!at)
            throw InputError(field, "scene \"" + s.scene_names[k] + "\" has no \"" + path + "\"" + hint_for(scene, parts));
          for (std::size_t i = 0; i < values.size(); ++i)
            if (!same_kind(*at, values[i]))
              throw InputError(field + "[" + std::to_string(i) + "]", std::string("expected ") + kind_of(*at) + " like the scene's \"" + path +
                                                                          "\", got " + describe_json(values[i]));
        }
        if (!axis.paths.empty() && values.size() != axis.size())
          throw InputError(field, "has " + std::to_string(values.size()) + " values and \"" + axis.paths.front() + "\" has " +
                                      std::to_string(axis.size()) + "; the paths of one axis vary together and need as many values");
        axis.paths.push_back(path);
        axis.values.push_back(std::move(values));
      }
      // Positions of an axis must differ, or two runs would be the same run.
      std::set<std::string> positions;
      for (std::size_t i = 0; i < axis.size(); ++i) {
        Json pos = Json::array();
        for (const auto& v : axis.values) pos.push_back(v[i]);
        if (!positions.insert(pos.dump()).second)
          throw InputError(afield, "position " + std::to_string(i) + " repeats an earlier one (" + pos.dump() + ")");
      }
      s.axes.push_back(std::move(axis));
    }
  }
  // The product's size, checked without overflow.
  {
    long double n = static_cast<long double>(s.scenes.size()) * std::max<std::size_t>(s.solvers.size(), 1);
    for (const auto& a : s.axes) n *= static_cast<long double>(a.size());
    if (n > static_cast<long double>(kMaxSweepRuns))
      throw InputError("vary", "the product has " + format_number(static_cast<double>(n)) + " runs; at most " + std::to_string(kMaxSweepRuns));
  }

  const auto paths = s.swept_paths();
  // A key: "scene", "solver", a swept path, or a path every base scene has.
  auto check_key = [&](const std::string& key, const std::string& field, bool allow_empty) {
    if (key.empty() && allow_empty) return;
    if (key == "scene" || key == "solver" || std::find(paths.begin(), paths.end(), key) != paths.end()) return;
    bool everywhere = !key.empty();
    try {
      for (const auto& scene : s.scenes) everywhere = everywhere && json_at_path(scene, key) != nullptr;
    } catch (const InputError&) {
      everywhere = false;
    }
    if (!everywhere)
      throw InputError(field, "expected \"scene\", \"solver\", a swept path (" + join_quoted(paths) +
                                  ") or a path of every scene, got \"" + key + "\"");
  };
  auto check_metric = [&](const std::string& m, const std::string& field) {
    const auto& all = sweep_metrics();
    if (std::find(all.begin(), all.end(), m) == all.end()) {
      const std::string near = nearest_key(m, all);
      throw InputError(field, "expected a metric, one of " + join_quoted(all) + ", got \"" + m + "\"" +
                                  (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
    }
  };
  auto check_name = [](const std::string& n, const std::string& field) {
    if (n.empty() || n.size() > 100 || n.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
      throw InputError(field, "expected a file-safe name (letters, digits, '_' and '-', at most 100), got \"" + n + "\"");
  };
  if (const Json* ts = r.child("tables")) {
    if (!ts->is_array() || ts->size() > kMaxSweepItems) throw InputError("tables", "expected an array of at most 100 tables, got " + describe_json(*ts));
    for (std::size_t i = 0; i < ts->size(); ++i) {
      const std::string field = "tables[" + std::to_string(i) + "]";
      if (!(*ts)[i].is_object()) throw InputError(field, "expected an object, got " + describe_json((*ts)[i]));
      SweepTable t;
      ObjectReader tr((*ts)[i], field);
      tr.required("name", t.name);
      check_name(t.name, tr.path_of("name"));
      if (const Json* g = tr.child("group_by")) t.group_by = string_list(*g, tr.path_of("group_by"), kMaxSweepAxes + 2);
      else t.group_by = {"scene", "solver"};
      for (std::size_t k = 0; k < t.group_by.size(); ++k) check_key(t.group_by[k], tr.path_of("group_by") + "[" + std::to_string(k) + "]", false);
      if (const Json* m = tr.child("metrics")) t.metrics = string_list(*m, tr.path_of("metrics"), kMaxSweepItems);
      else t.metrics = {"closed_loop_cost", "time_to_goal", "closest_approach", "step_ms_median"};
      for (std::size_t k = 0; k < t.metrics.size(); ++k) check_metric(t.metrics[k], tr.path_of("metrics") + "[" + std::to_string(k) + "]");
      tr.read("step_times", t.step_times);
      tr.finish();
      for (const auto& other : s.tables)
        if (other.name == t.name) throw InputError(tr.path_of("name"), "two tables are named \"" + t.name + "\"");
      s.tables.push_back(t);
    }
  }
  if (const Json* fs = r.child("figures")) {
    if (!fs->is_array() || fs->size() > kMaxSweepItems) throw InputError("figures", "expected an array of at most 100 figures, got " + describe_json(*fs));
    for (std::size_t i = 0; i < fs->size(); ++i) {
      const std::string field = "figures[" + std::to_string(i) + "]";
      if (!(*fs)[i].is_object()) throw InputError(field, "expected an object, got " + describe_json((*fs)[i]));
      SweepFigure f;
      ObjectReader fr((*fs)[i], field);
      fr.required("name", f.name);
      check_name(f.name, fr.path_of("name"));
      fr.read_choice("kind", f.kind, {"line", "box", "success", "trajectories", "controls", "step_time"});
      if (f.kind.empty()) throw InputError(fr.path_of("kind"), "is required but missing (line, box, success, trajectories, controls or step_time)");
      fr.read("title", f.title);
      fr.read("x", f.x);
      fr.read("y", f.y);
      fr.read("series", f.series);
      if (const Json* only = fr.child("only")) {
        if (!only->is_object()) throw InputError(fr.path_of("only"), "expected an object such as {\"solver\": [\"ego-paper\", \"mppi\"]}, got " + describe_json(*only));
        for (auto it = only->begin(); it != only->end(); ++it) {
          check_key(it.key(), fr.path_of("only"), false);
          if (!it.value().is_array() || it.value().empty())
            throw InputError(fr.path_of("only") + "." + it.key(), "expected a non-empty array of values, got " + describe_json(it.value()));
        }
        f.only = *only;
      }
      if (const Json* labels = fr.child("labels")) {
        if (!labels->is_object()) throw InputError(fr.path_of("labels"), "expected an object of value -> label, got " + describe_json(*labels));
        for (auto it = labels->begin(); it != labels->end(); ++it)
          if (!it.value().is_string()) throw InputError(fr.path_of("labels") + "." + it.key(), "expected a string, got " + describe_json(it.value()));
        f.labels = *labels;
      }
      fr.finish();
      check_key(f.series, fr.path_of("series"), false);
      if (f.kind == "line" && f.x.empty()) throw InputError(fr.path_of("x"), "a line figure needs x, a swept path");
      check_key(f.x, fr.path_of("x"), true);
      if (!f.x.empty() && (f.x == "scene" || f.x == "solver") && f.kind == "line")
        throw InputError(fr.path_of("x"), "a line figure's x must be a swept numeric path, got \"" + f.x + "\"");
      if (f.kind == "line" || f.kind == "box") check_metric(f.y, fr.path_of("y"));
      if (f.kind == "line")
        for (const auto& a : s.axes)
          for (std::size_t p = 0; p < a.paths.size(); ++p)
            if (a.paths[p] == f.x)
              for (const auto& v : a.values[p])
                if (!v.is_number()) throw InputError(fr.path_of("x"), "a line figure's x must take numbers; \"" + f.x + "\" takes " + describe_json(v));
      for (const auto& other : s.figures)
        if (other.name == f.name) throw InputError(fr.path_of("name"), "two figures are named \"" + f.name + "\"");
      s.figures.push_back(f);
    }
  }
  r.finish();
  return s;
}

SweepSpec load_sweep_spec(const std::string& filename) {
  const Json j = read_json_file(filename);
  try {
    return sweep_spec_from_json(j, std::filesystem::path(filename).parent_path().string());
  } catch (const InputError& e) {
    throw in_file(filename, e);
  }
}

Json to_json(const SweepSpec& s) {
  Json vary = Json::array();
  for (const auto& a : s.axes) {
    Json ax = Json::object();
    for (std::size_t p = 0; p < a.paths.size(); ++p) ax[a.paths[p]] = a.values[p];
    vary.push_back(ax);
  }
  Json tables = Json::array(), figures = Json::array();
  for (const auto& t : s.tables)
    tables.push_back({{"name", t.name}, {"group_by", t.group_by}, {"metrics", t.metrics}, {"step_times", t.step_times}});
  for (const auto& f : s.figures)
    figures.push_back({{"name", f.name}, {"kind", f.kind}, {"title", f.title}, {"x", f.x}, {"y", f.y}, {"series", f.series}, {"only", f.only}, {"labels", f.labels}});
  Json j{{"format", "egompc-sweep"}, {"name", s.name},       {"title", s.title},   {"description", s.description},
         {"scenes", s.scenes},       {"solvers", s.solvers}, {"vary", vary},       {"reference", s.reference},
         {"traces", s.traces},       {"tables", tables},     {"figures", figures}};
  return j;
}

std::string sweep_fingerprint(const SweepSpec& s) {
  // What decides the runs and their results; a new table or figure keeps the fingerprint.
  const Json j = to_json(s);
  return hex16(fnv1a(Json{{"scenes", j["scenes"]}, {"solvers", j["solvers"]}, {"vary", j["vary"]}, {"traces", s.traces}}.dump()));
}

SweepRun sweep_run(const SweepSpec& s, std::size_t index) {
  if (index >= s.run_count()) throw InputError("run", "index " + std::to_string(index) + " is past the sweep's " + std::to_string(s.run_count()) + " runs");
  SweepRun run;
  run.index = index;
  // Mixed radix, the last axis fastest.
  std::size_t rest = index;
  std::vector<std::size_t> pos(s.axes.size());
  for (std::size_t a = s.axes.size(); a-- > 0;) {
    pos[a] = rest % s.axes[a].size();
    rest /= s.axes[a].size();
  }
  const std::size_t nsolvers = std::max<std::size_t>(s.solvers.size(), 1);
  const std::size_t solver = rest % nsolvers;
  const std::size_t scene = rest / nsolvers;
  run.scene = s.scene_names[scene];
  run.solver = s.solvers.empty() ? "" : s.solvers[solver];
  for (std::size_t a = 0; a < s.axes.size(); ++a)
    for (std::size_t p = 0; p < s.axes[a].paths.size(); ++p) run.params[s.axes[a].paths[p]] = s.axes[a].values[p][pos[a]];
  // The id hashes the base scene in full, so the same id means the same closed loop.
  run.id = hex16(fnv1a(Json{{"scene", s.scenes[scene]}, {"solver", run.solver}, {"params", run.params}}.dump()));
  return run;
}

Scene sweep_scene(const SweepSpec& s, const SweepRun& run) {
  const auto it = std::find(s.scene_names.begin(), s.scene_names.end(), run.scene);
  if (it == s.scene_names.end()) throw InputError("scene", "the sweep has no scene \"" + run.scene + "\"");
  Json j = s.scenes[static_cast<std::size_t>(it - s.scene_names.begin())];
  if (!run.solver.empty()) {
    Scene base = scene_from_json(j);
    set_solver_by_name(base, run.solver, "solvers");
    j = to_json(base);
  }
  for (auto p = run.params.begin(); p != run.params.end(); ++p) {
    Json* at = json_at(j, parse_path(p.key(), "vary"));
    if (!at) throw InputError(p.key(), "the scene has no such path");
    *at = p.value();
  }
  try {
    return scene_from_json(j);
  } catch (const InputError& e) {
    std::string set;
    for (auto p = run.params.begin(); p != run.params.end(); ++p) set += (set.empty() ? "" : ", ") + p.key() + " = " + p.value().dump();
    throw InputError(e.path(), e.message() + (set.empty() ? "" : " (with " + set + ")"));
  }
}

std::vector<std::size_t> shard_indices(std::size_t runs, std::size_t k, std::size_t n) {
  std::vector<std::size_t> out;
  if (n == 0 || k < 1 || k > n) return out;
  for (std::size_t i = k - 1; i < runs; i += n) out.push_back(i);
  return out;
}

}  // namespace egompc::engine
