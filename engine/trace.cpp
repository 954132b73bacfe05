#include "engine/trace.hpp"

#include <cmath>
#include <limits>

#include "engine/error.hpp"
#include "engine/statistics.hpp"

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

}  // namespace

void fill_step_timing(RunSummary& s, const std::vector<TraceStep>& steps) {
  std::vector<double> ms;
  for (const auto& st : steps) ms.push_back(st.step_ms);
  s.step_ms_mean = ms.empty() ? 0.0 : mean(ms);
  s.step_ms_std = stddev(ms);
  s.step_ms_median = ms.empty() ? 0.0 : median(ms);
  s.step_ms_max = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
}

Json to_json(const Trace& t) {
  Json steps = Json::array();
  for (const auto& s : t.steps) {
    steps.push_back(Json{{"index", s.index},
                         {"time", s.time},
                         {"state", vector_to_json(s.state)},
                         {"control", vector_to_json(s.control)},
                         {"u_h", vector_to_json(s.u_h)},
                         {"cost", s.cost},
                         {"cost_terms",
                          {{"distance", s.cost_terms.distance},
                           {"control", s.cost_terms.control},
                           {"terminal", s.cost_terms.terminal},
                           {"zone", s.cost_terms.zone},
                           {"zone_steps", s.cost_terms.zone_steps}}},
                         {"predicted", states_to_json(s.predicted)},
                         {"clearance", finite_or_null(s.clearance)},
                         {"solve", to_json(s.solve, /*with_timing=*/false)}});
  }
  const RunSummary& m = t.summary;
  return Json{{"format", "egompc-trace"},
              {"version", 1},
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
  if (version != 1) throw InputError("version", "expected 1, got " + std::to_string(version));
  const Json* sc = r.child("scene");
  if (!sc) throw InputError("scene", "is required");
  try {
    t.scene = scene_from_json(*sc);
  } catch (const InputError& e) {
    throw InputError("scene." + e.path(), std::string(e.what()).substr(e.path().size() + 2));
  }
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
  if (const Json* p = r.child("path")) t.path = states_from_json(*p, "path");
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
      if (const Json* ct = sr.child("cost_terms")) {
        ObjectReader cr(*ct, p + ".cost_terms");
        cr.read("distance", st.cost_terms.distance);
        cr.read("control", st.cost_terms.control);
        cr.read("terminal", st.cost_terms.terminal);
        cr.read("zone", st.cost_terms.zone);
        cr.read("zone_steps", st.cost_terms.zone_steps);
        cr.finish();
      }
      if (const Json* pr = sr.child("predicted")) st.predicted = states_from_json(*pr, p + ".predicted");
      if (const Json* c = sr.child("clearance")) st.clearance = from_finite_or_null(*c, p + ".clearance");
      const Json* so = sr.child("solve");
      if (!so) throw InputError(p + ".solve", "is required");
      st.solve = solve_result_from_json(*so, p + ".solve");
      sr.finish();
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
