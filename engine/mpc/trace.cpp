#include "engine/mpc/trace.hpp"

#include <cmath>
#include <limits>

#include "engine/gp/kernels.hpp"
#include "engine/io/error.hpp"
#include "engine/io/statistics.hpp"

namespace egompc::engine {

std::string to_string(RunStatus s) {
  switch (s) {
    case RunStatus::GoalReached: return "goal_reached";
    case RunStatus::MaxSteps: return "max_steps";
    case RunStatus::ZoneEntered: return "zone_entered";
    case RunStatus::Cancelled: return "cancelled";
  }
  return "max_steps";
}

namespace {

RunStatus status_from_string(const std::string& s) {
  if (s == "goal_reached") return RunStatus::GoalReached;
  if (s == "zone_entered") return RunStatus::ZoneEntered;
  if (s == "cancelled") return RunStatus::Cancelled;
  return RunStatus::MaxSteps;
}

// JSON has no infinity: a clearance without zones is written as null.
Json finite_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }
double from_finite_or_null(const Json& j, const std::string& path) {
  return j.is_null() ? std::numeric_limits<double>::infinity() : json_number(j, path);
}

Json states_to_json(const std::vector<Eigen::VectorXd>& xs) {
  Json a = Json::array();
  for (const auto& x : xs) a.push_back(vector_to_json(x));
  return a;
}
std::vector<Eigen::VectorXd> states_from_json(const Json& j, const std::string& path) {
  if (!j.is_array()) throw InputError(path, "expected an array of states, got " + describe_json(j));
  std::vector<Eigen::VectorXd> out;
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(json_vector(j[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

Json variables_to_json(const std::vector<Variable>& vs) {
  Json a = Json::array();
  for (const auto& v : vs) a.push_back(Json{{"name", v.name}, {"unit", v.unit}});
  return a;
}

std::vector<Variable> variables_from_json(const Json& j, const std::string& path) {
  if (!j.is_array()) throw InputError(path, "expected an array of {\"name\", \"unit\"}, got " + describe_json(j));
  if (j.size() > static_cast<std::size_t>(kMaxStateDim))
    throw InputError(path, "expected at most " + std::to_string(kMaxStateDim) + " entries, got " + std::to_string(j.size()));
  std::vector<Variable> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    ObjectReader r(j[i], path + "[" + std::to_string(i) + "]");
    Variable v;
    r.required("name", v.name);
    r.read("unit", v.unit);
    r.finish();
    out.push_back(v);
  }
  return out;
}

Json info_to_json(const TraceInfo& i) {
  return Json{{"model", i.model},
              {"cost", i.cost},
              {"states", variables_to_json(i.states)},
              {"controls", variables_to_json(i.controls)},
              {"position", {i.planar.x, i.planar.y}},
              {"heading", i.planar.heading},
              {"cost_terms", i.cost_terms},
              {"builtin", i.builtin}};
}

TraceInfo info_from_json(const Json& j, const std::string& path) {
  ObjectReader r(j, path);
  TraceInfo i;
  r.required("model", i.model);
  r.required("cost", i.cost);
  if (const Json* s = r.child("states")) i.states = variables_from_json(*s, path + ".states");
  if (const Json* c = r.child("controls")) i.controls = variables_from_json(*c, path + ".controls");
  if (const Json* p = r.child("position")) {
    const Eigen::VectorXd v = json_vector(*p, path + ".position");
    if (v.size() != 2) throw InputError(path + ".position", "expected two state indices, got " + std::to_string(v.size()));
    i.planar.x = static_cast<int>(v[0]);
    i.planar.y = static_cast<int>(v[1]);
  }
  r.read("heading", i.planar.heading);
  if (const Json* t = r.child("cost_terms")) {
    if (!t->is_array() || t->empty()) throw InputError(path + ".cost_terms", "expected a non-empty array of names");
    i.cost_terms.clear();
    for (std::size_t k = 0; k < t->size(); ++k) {
      if (!(*t)[k].is_string()) throw InputError(path + ".cost_terms[" + std::to_string(k) + "]", "expected a name");
      i.cost_terms.push_back((*t)[k].get<std::string>());
    }
  }
  r.read("builtin", i.builtin);
  r.finish();
  auto index_ok = [&](int k) { return k >= 0 && k < static_cast<int>(i.states.size()); };
  if (!index_ok(i.planar.x) || !index_ok(i.planar.y))
    throw InputError(path + ".position", "must index the " + std::to_string(i.states.size()) + " states");
  if (i.planar.heading != -1 && !index_ok(i.planar.heading))
    throw InputError(path + ".heading", "must be -1 or index the " + std::to_string(i.states.size()) + " states");
  return i;
}

}  // namespace

TraceInfo trace_info(const Model& model, const Cost& cost, bool builtin) {
  TraceInfo i;
  i.model = model.name();
  i.cost = cost.name();
  i.states = model.states();
  i.controls = model.controls();
  i.planar = model.planar();
  i.cost_terms = cost.term_names();
  i.builtin = builtin;
  return i;
}

#ifndef EGOMPC_VERSION
#define EGOMPC_VERSION "unknown"
#endif
#include "egompc_commit.hpp"  // EGOMPC_GIT_COMMIT, written at build time (cmake/write_commit.cmake)

SoftwareInfo this_software() { return {EGOMPC_VERSION, EGOMPC_GIT_COMMIT, kernels::active().name}; }

std::string version_string() {
  const SoftwareInfo s = this_software();
  return "egompc " + s.version + (s.commit.empty() ? std::string() : " (commit " + s.commit + ")");
}

void fill_step_timing(RunSummary& s, const std::vector<TraceStep>& steps) {
  std::vector<double> ms;
  for (const auto& st : steps) ms.push_back(st.step_ms);
  s.step_ms_mean = ms.empty() ? 0.0 : mean(ms);
  s.step_ms_std = stddev(ms);
  s.step_ms_median = ms.empty() ? 0.0 : median(ms);
  s.step_ms_max = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
}

namespace {
Json terms_to_json(const TraceInfo& info, const CostTerms& c) {
  Json j = Json::object();
  for (std::size_t i = 0; i < c.values.size() && i < info.cost_terms.size(); ++i) j[info.cost_terms[i]] = c.values[i];
  j["zone_steps"] = c.zone_steps;
  return j;
}
}  // namespace

Json to_json(const Trace& t) {
  Json steps = Json::array();
  for (const auto& s : t.steps) {
    steps.push_back(Json{{"index", s.index},
                         {"time", s.time},
                         {"state", vector_to_json(s.state)},
                         {"control", vector_to_json(s.control)},
                         {"u_h", vector_to_json(s.u_h)},
                         {"cost", s.cost},
                         {"cost_terms", terms_to_json(t.info, s.cost_terms)},
                         {"predicted", states_to_json(s.predicted)},
                         {"clearance", finite_or_null(s.clearance)},
                         {"solve", to_json(s.solve, /*with_timing=*/false)}});
  }
  const RunSummary& m = t.summary;
  return Json{{"format", "egompc-trace"},
              {"version", 2},
              {"software", {{"version", t.software.version}, {"commit", t.software.commit}, {"kernels", t.software.kernels}}},
              {"problem", info_to_json(t.info)},
              {"scene", to_json(t.scene)},
              {"summary",
               {{"status", to_string(m.status)},
                {"steps", m.steps},
                {"time_to_goal", m.time_to_goal >= 0.0 ? Json(m.time_to_goal) : Json(nullptr)},
                {"closed_loop_cost", m.closed_loop_cost},
                {"control_energy", m.control_energy},
                {"min_clearance", finite_or_null(m.min_clearance)},
                {"final_distance", m.final_distance},
                {"evaluations", m.evaluations}}},
              {"final_state", vector_to_json(t.final_state)},
              {"path", states_to_json(t.path)},
              {"steps", steps}};
}

Trace trace_from_json(const Json& j) {
  Trace t;
  ObjectReader r(j, "");
  std::string format;
  r.required("format", format);
  if (format != "egompc-trace") throw InputError("format", "expected \"egompc-trace\", got \"" + format + "\"");
  int version = 0;
  r.required("version", version);
  if (version != 1 && version != 2) throw InputError("version", "expected 1 or 2, got " + std::to_string(version));
  if (const Json* sw = r.child("software")) {
    ObjectReader wr(*sw, "software");
    wr.read("version", t.software.version);
    wr.read("commit", t.software.commit);
    wr.read("kernels", t.software.kernels);
    wr.finish();
  }
  const Json* sc = r.child("scene");
  if (!sc) throw InputError("scene", "is required");
  try {
    t.scene = scene_from_json(*sc, /*allow_custom_model=*/true);
  } catch (const InputError& e) {
    throw e.under("scene");
  }
  if (const Json* pr = r.child("problem")) {
    t.info = info_from_json(*pr, "problem");
  } else {  // a version-1 trace: a built-in problem, described by its scene
    if (!t.scene.builtin_model()) throw InputError("problem", "is required for a model that is not built in");
    const auto model = t.scene.make_model();
    t.info = trace_info(*model, GoalCost({0, 0}, {}, {}, model->control_dim(), false), true);
  }
  const int state_dim = static_cast<int>(t.info.states.size());
  const int control_dim = static_cast<int>(t.info.controls.size());
  if (state_dim != static_cast<int>(t.scene.start.size()))
    throw InputError("problem.states", "expected " + std::to_string(t.scene.start.size()) + " states (scene.start), got " +
                                           std::to_string(state_dim));
  if (control_dim != t.scene.controls.dim())
    throw InputError("problem.controls", "expected " + std::to_string(t.scene.controls.dim()) +
                                             " controls (scene.controls), got " + std::to_string(control_dim));
  if (const Json* s = r.child("summary")) {
    ObjectReader sr(*s, "summary");
    std::string status;
    sr.read_choice("status", status, {"goal_reached", "max_steps", "zone_entered", "cancelled"});
    t.summary.status = status_from_string(status);
    sr.read("steps", t.summary.steps);
    if (const Json* g = sr.child("time_to_goal")) t.summary.time_to_goal = g->is_null() ? -1.0 : json_number(*g, "summary.time_to_goal");
    sr.read("closed_loop_cost", t.summary.closed_loop_cost);
    sr.read("control_energy", t.summary.control_energy);
    if (const Json* c = sr.child("min_clearance")) t.summary.min_clearance = from_finite_or_null(*c, "summary.min_clearance");
    sr.read("final_distance", t.summary.final_distance);
    sr.read("evaluations", t.summary.evaluations);
    sr.finish();
  }
  r.read("final_state", t.final_state);
  if (t.final_state.size() != 0 && t.final_state.size() != state_dim)
    throw InputError("final_state", "expected " + std::to_string(state_dim) + " values, got " +
                                        std::to_string(t.final_state.size()));
  if (const Json* p = r.child("path")) t.path = states_from_json(*p, "path");
  for (std::size_t k = 0; k < t.path.size(); ++k)
    if (t.path[k].size() != state_dim)
      throw InputError("path[" + std::to_string(k) + "]", "expected " + std::to_string(state_dim) + " values, got " +
                                                             std::to_string(t.path[k].size()));
  if (const Json* ss = r.child("steps")) {
    if (!ss->is_array()) throw InputError("steps", "expected an array, got " + describe_json(*ss));
    for (std::size_t i = 0; i < ss->size(); ++i) {
      const std::string p = "steps[" + std::to_string(i) + "]";
      ObjectReader sr((*ss)[i], p);
      TraceStep st;
      sr.required("index", st.index);
      sr.required("time", st.time);
      sr.required("state", st.state);
      sr.required("control", st.control);
      sr.required("u_h", st.u_h);
      sr.required("cost", st.cost);
      st.cost_terms.values.assign(t.info.cost_terms.size(), 0.0);
      if (const Json* ct = sr.child("cost_terms")) {
        ObjectReader cr(*ct, p + ".cost_terms");
        for (std::size_t k = 0; k < t.info.cost_terms.size(); ++k) cr.read(t.info.cost_terms[k], st.cost_terms.values[k]);
        cr.read("zone_steps", st.cost_terms.zone_steps);
        cr.finish();
      }
      if (const Json* pr = sr.child("predicted")) st.predicted = states_from_json(*pr, p + ".predicted");
      if (const Json* c = sr.child("clearance")) st.clearance = from_finite_or_null(*c, p + ".clearance");
      const Json* so = sr.child("solve");
      if (!so) throw InputError(p + ".solve", "is required");
      st.solve = solve_result_from_json(*so, p + ".solve");
      sr.finish();
      auto need = [&](const Eigen::VectorXd& v, int n, const std::string& key) {
        if (v.size() != n)
          throw InputError(p + "." + key, "expected " + std::to_string(n) + " values, got " + std::to_string(v.size()));
      };
      need(st.state, state_dim, "state");
      need(st.control, control_dim, "control");
      need(st.u_h, t.scene.decision_dim(), "u_h");
      if (st.solve.X.rows() > 0 && st.solve.X.cols() != t.scene.decision_dim())
        throw InputError(p + ".solve.X", "expected points of " + std::to_string(t.scene.decision_dim()) +
                                             " coordinates (m*h), got " + std::to_string(st.solve.X.cols()));
      need(st.solve.x_best, t.scene.decision_dim(), "solve.x_best");
      if (!st.predicted.empty() && static_cast<int>(st.predicted.size()) != t.scene.horizon.h + 1)
        throw InputError(p + ".predicted", "expected " + std::to_string(t.scene.horizon.h + 1) + " states, got " +
                                               std::to_string(st.predicted.size()));
      for (std::size_t k = 0; k < st.predicted.size(); ++k)
        need(st.predicted[k], state_dim, "predicted[" + std::to_string(k) + "]");
      t.steps.push_back(std::move(st));
    }
  }
  r.finish();
  return t;
}

Trace load_trace(const std::string& filename) {
  const Json j = read_json_file(filename);
  try {
    return trace_from_json(j);
  } catch (const InputError& e) {
    throw in_file(filename, e);
  }
}

void save_trace(const Trace& t, const std::string& filename) { write_file_atomically(filename, to_json(t).dump(1) + "\n"); }

}  // namespace egompc::engine
