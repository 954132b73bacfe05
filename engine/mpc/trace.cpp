#include "engine/mpc/trace.hpp"

#include <cmath>
#include <fstream>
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
  fill_step_timing(s, ms);
}

void fill_step_timing(RunSummary& s, const std::vector<double>& ms) {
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

namespace {

Json step_to_json(const TraceInfo& info, const TraceStep& s) {
  return Json{{"index", s.index},
              {"time", s.time},
              {"state", vector_to_json(s.state)},
              {"control", vector_to_json(s.control)},
              {"u_h", vector_to_json(s.u_h)},
              {"cost", s.cost},
              {"cost_terms", terms_to_json(info, s.cost_terms)},
              {"predicted", states_to_json(s.predicted)},
              {"clearance", finite_or_null(s.clearance)},
              {"solve", to_json(s.solve, /*with_timing=*/false)}};
}

Json summary_to_json(const RunSummary& m) {
  return Json{{"status", to_string(m.status)},
              {"steps", m.steps},
              {"time_to_goal", m.time_to_goal >= 0.0 ? Json(m.time_to_goal) : Json(nullptr)},
              {"closed_loop_cost", m.closed_loop_cost},
              {"control_energy", m.control_energy},
              {"min_clearance", finite_or_null(m.min_clearance)},
              {"final_distance", m.final_distance},
              {"closest_approach", m.closest_approach},
              {"evaluations", m.evaluations}};
}

Json software_to_json(const SoftwareInfo& s) {
  return Json{{"version", s.version}, {"commit", s.commit}, {"kernels", s.kernels}};
}

}  // namespace

Json to_json(const Trace& t) {
  Json steps = Json::array();
  for (const auto& s : t.steps) steps.push_back(step_to_json(t.info, s));
  return Json{{"format", "egompc-trace"},
              {"version", 2},
              {"software", software_to_json(t.software)},
              {"problem", info_to_json(t.info)},
              {"scene", to_json(t.scene)},
              {"summary", summary_to_json(t.summary)},
              {"final_state", vector_to_json(t.final_state)},
              {"path", states_to_json(t.path)},
              {"steps", steps}};
}

namespace {

// The header's fields (format and version checked by the caller): software, scene, problem.
void read_header(ObjectReader& r, Trace& t) {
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
  if (static_cast<int>(t.info.states.size()) != static_cast<int>(t.scene.start.size()))
    throw InputError("problem.states", "expected " + std::to_string(t.scene.start.size()) + " states (scene.start), got " +
                                           std::to_string(t.info.states.size()));
  if (static_cast<int>(t.info.controls.size()) != t.scene.controls.dim())
    throw InputError("problem.controls", "expected " + std::to_string(t.scene.controls.dim()) +
                                             " controls (scene.controls), got " + std::to_string(t.info.controls.size()));
}

RunSummary summary_from_json(const Json& s, const std::string& path) {
  RunSummary m;
  ObjectReader sr(s, path);
  std::string status;
  sr.read_choice("status", status, {"goal_reached", "max_steps", "zone_entered", "cancelled"});
  m.status = status_from_string(status);
  sr.read("steps", m.steps);
  if (const Json* g = sr.child("time_to_goal")) m.time_to_goal = g->is_null() ? -1.0 : json_number(*g, path + ".time_to_goal");
  sr.read("closed_loop_cost", m.closed_loop_cost);
  sr.read("control_energy", m.control_energy);
  if (const Json* c = sr.child("min_clearance")) m.min_clearance = from_finite_or_null(*c, path + ".min_clearance");
  sr.read("final_distance", m.final_distance);
  m.closest_approach = m.final_distance;  // traces before 0.3 did not record it
  sr.read("closest_approach", m.closest_approach);
  sr.read("evaluations", m.evaluations);
  sr.finish();
  return m;
}

Eigen::VectorXd final_state_from_json(const Json& j, const std::string& path, int state_dim) {
  const Eigen::VectorXd x = json_vector(j, path);
  if (x.size() != 0 && x.size() != state_dim)
    throw InputError(path, "expected " + std::to_string(state_dim) + " values, got " + std::to_string(x.size()));
  return x;
}

void check_states(const std::vector<Eigen::VectorXd>& xs, int state_dim, const std::string& path) {
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (xs[k].size() != state_dim)
      throw InputError(path + "[" + std::to_string(k) + "]", "expected " + std::to_string(state_dim) + " values, got " +
                                                               std::to_string(xs[k].size()));
}

// One step at `p` ("steps[3]", or "step" in a version-3 line); `extra` names a key the caller
// reads itself ("flown"), or is null.
TraceStep step_from_json(const Json& j, const std::string& p, const Trace& t, const char* extra = nullptr,
                         std::vector<Eigen::VectorXd>* flown = nullptr) {
  const int state_dim = static_cast<int>(t.info.states.size());
  const int control_dim = static_cast<int>(t.info.controls.size());
  ObjectReader sr(j, p);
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
  if (extra && flown) {
    if (const Json* f = sr.child(extra)) *flown = states_from_json(*f, p + "." + extra);
    check_states(*flown, state_dim, p + "." + extra);
  }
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
  check_states(st.predicted, state_dim, p + ".predicted");
  return st;
}

// "format" checked; the version returned.
int read_format_and_version(ObjectReader& r) {
  std::string format;
  r.required("format", format);
  if (format != "egompc-trace") throw InputError("format", "expected \"egompc-trace\", got \"" + format + "\"");
  int version = 0;
  r.required("version", version);
  return version;
}

}  // namespace

Trace trace_from_json(const Json& j) {
  Trace t;
  ObjectReader r(j, "");
  const int version = read_format_and_version(r);
  if (version != 1 && version != 2)
    throw InputError("version", "expected 1 or 2 in a trace that is one JSON document (version 3 is JSON Lines), got " +
                                    std::to_string(version));
  read_header(r, t);
  const int state_dim = static_cast<int>(t.info.states.size());
  if (const Json* s = r.child("summary")) t.summary = summary_from_json(*s, "summary");
  if (const Json* f = r.child("final_state")) t.final_state = final_state_from_json(*f, "final_state", state_dim);
  if (const Json* p = r.child("path")) t.path = states_from_json(*p, "path");
  check_states(t.path, state_dim, "path");
  if (const Json* ss = r.child("steps")) {
    if (!ss->is_array()) throw InputError("steps", "expected an array, got " + describe_json(*ss));
    for (std::size_t i = 0; i < ss->size(); ++i)
      t.steps.push_back(step_from_json((*ss)[i], "steps[" + std::to_string(i) + "]", t));
  }
  r.finish();
  return t;
}

// ---------------------------------------------------------------- version 3: JSON Lines

TraceWriter::TraceWriter(const std::string& filename, const Trace& header) : file_(filename), info_(header.info) {
  file_.write(Json{{"format", "egompc-trace"},
                   {"version", 3},
                   {"software", software_to_json(header.software)},
                   {"problem", info_to_json(header.info)},
                   {"scene", to_json(header.scene)}}
                  .dump() +
              "\n");
}

void TraceWriter::step(const TraceStep& s, const std::vector<Eigen::VectorXd>& flown) {
  Json j = step_to_json(info_, s);
  j["flown"] = states_to_json(flown);
  file_.write(Json{{"step", std::move(j)}}.dump() + "\n");
  ++steps_;
}

void TraceWriter::finish(const RunSummary& summary, const Eigen::VectorXd& final_state) {
  file_.write(Json{{"end", {{"summary", summary_to_json(summary)}, {"final_state", vector_to_json(final_state)}}}}.dump() +
              "\n");
  file_.commit();
}

namespace {

// The next line of a file, refused as soon as it passes kMaxTraceLineBytes (it is never read
// whole first); false at the end of the file.
bool read_line(std::istream& in, std::string& line, const std::string& filename, long line_number,
               std::size_t max_bytes = kMaxTraceLineBytes) {
  line.clear();
  char chunk[1 << 16];
  for (;;) {
    in.getline(chunk, sizeof chunk);
    const auto got = static_cast<std::size_t>(in.gcount());
    bool more = false;
    if (in.good()) {  // the newline ended it (counted, not stored)
      line.append(chunk, got - 1);
    } else if (in.eof()) {  // the last line, without a newline
      line.append(chunk, got);
      if (line.empty()) return false;
    } else if (!in.bad() && got == sizeof chunk - 1) {  // the chunk is full: the line goes on
      line.append(chunk, got);
      in.clear();
      more = true;
    } else {
      return !line.empty();
    }
    if (line.size() > max_bytes)
      throw InputError(filename, "line " + std::to_string(line_number) + " is longer than " +
                                     std::to_string(max_bytes >> 20) + " MiB");
    if (!more) return true;
  }
}

// Version 3 header, if the first line is one: true and `t` filled; false for an older trace.
bool read_v3_header(const std::string& line, Trace& t) {
  Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("version") || j["version"] != 3) return false;
  ObjectReader r(j, "");
  (void)read_format_and_version(r);
  read_header(r, t);
  r.finish();
  return true;
}

// A trace of version 1 or 2: one JSON document.
Trace read_document(const std::string& filename) {
  const Json j = read_json_file(filename);
  try {
    return trace_from_json(j);
  } catch (const InputError& e) {
    throw in_file(filename, e);
  }
}

}  // namespace

TraceFile::TraceFile(Trace trace) : trace_(std::move(trace)) {
  for (const auto& s : trace_.steps) iterations_.push_back(static_cast<int>(s.solve.iterations.size()));
}

TraceFile::TraceFile(const std::string& filename, bool keep_histories) : filename_(filename) {
  // A streamed trace may be larger than a whole document; each of its lines is bounded.
  open_for_reading(in_, filename, "a trace file", UINT64_MAX);
  // A version-3 header is a short first line; anything else (a pretty-printed document, or a
  // compact one on one long line) is a trace of version 1 or 2, read whole.
  std::string line;
  bool v3 = false;
  try {
    // The first line may be a whole document of format 1 or 2 (bounded as a whole file is).
    v3 = read_line(in_, line, filename, 1, kMaxInputFileBytes) && read_v3_header(line, trace_);
  } catch (const InputError& e) {
    throw in_file(filename, e);
  }
  if (!v3) {
    in_.close();
    trace_ = read_document(filename);
    for (const auto& s : trace_.steps) iterations_.push_back(static_cast<int>(s.solve.iterations.size()));
    return;
  }
  streamed_ = true;
  const int state_dim = static_cast<int>(trace_.info.states.size());
  bool ended = false, summarized = false;
  long number = 1;
  std::vector<Eigen::VectorXd> flown;
  try {
    for (;;) {
      const std::streampos at = in_.tellg();
      ++number;
      if (!read_line(in_, line, filename, number)) break;
      if (line.empty()) continue;
      if (ended) throw InputError("line " + std::to_string(number), "expected nothing after the closing \"end\" line");
      const Json j = parse_json_text(line, "line " + std::to_string(number));
      if (!j.is_object() || j.size() != 1 || !(j.contains("step") || j.contains("end")))
        throw InputError("line " + std::to_string(number), "expected {\"step\": ...} or {\"end\": ...}, got " +
                                                               describe_json(j));
      if (const auto e = j.find("end"); e != j.end()) {
        ObjectReader er(*e, "end");
        if (const Json* s = er.child("summary")) {
          trace_.summary = summary_from_json(*s, "end.summary");
          summarized = true;
        }
        if (const Json* f = er.child("final_state")) trace_.final_state = final_state_from_json(*f, "end.final_state", state_dim);
        er.finish();
        ended = true;
        continue;
      }
      const std::string p = "step (line " + std::to_string(number) + ")";
      flown.clear();
      TraceStep st = step_from_json(j.at("step"), p, trace_, "flown", &flown);
      if (st.index != static_cast<int>(trace_.steps.size()))
        throw InputError(p + ".index", "expected " + std::to_string(trace_.steps.size()) + " (steps in order), got " +
                                           std::to_string(st.index));
      if (!flown.empty() && trace_.path.empty()) trace_.path.push_back(trace_.scene.start);
      for (auto& x : flown) trace_.path.push_back(std::move(x));
      iterations_.push_back(static_cast<int>(st.solve.iterations.size()));
      offsets_.push_back(at);
      if (!keep_histories) lighten(st);
      trace_.steps.push_back(std::move(st));
    }
  } catch (const InputError& e) {
    throw in_file(filename, e);
  }
  if (!ended)
    throw InputError(filename, "ends after " + std::to_string(trace_.steps.size()) +
                                   " steps without its closing {\"end\": ...} line (a run that did not finish?)");
  if (summarized && trace_.summary.steps != static_cast<int>(trace_.steps.size()))
    throw InputError(filename + ": end.summary.steps", "says " + std::to_string(trace_.summary.steps) +
                                                           " steps, the file holds " + std::to_string(trace_.steps.size()) +
                                                           " step lines (one lost or added?)");
  if (keep_histories) {
    streamed_ = false;
    in_.close();
  } else {
    in_.clear();
  }
}

HyperRecord hyper_of(const EgoIteration& it) {
  HyperRecord h;
  h.present = true;
  h.length_scales = it.length_scales;
  h.sigma2 = it.sigma2;
  h.nugget = it.nugget;
  h.jitter = it.jitter;
  return h;
}

HyperRecord step_hyper(const TraceStep& s) {
  return s.solve.iterations.empty() ? s.last_hyper : hyper_of(s.solve.iterations.back());
}

void TraceFile::lighten(TraceStep& s) {
  if (!s.solve.iterations.empty()) s.last_hyper = hyper_of(s.solve.iterations.back());
  SolveResult l;
  l.solver = s.solve.solver;
  l.y_best = s.solve.y_best;
  l.evaluations = s.solve.evaluations;
  s.solve = std::move(l);
  s.predicted = {};
}

void TraceFile::focus(int step) {
  if (!streamed_ || step == focused_) return;
  if (step < 0 || step >= static_cast<int>(offsets_.size()))
    throw InputError("step", "must be in [0, " + std::to_string(offsets_.size()) + "), got " + std::to_string(step));
  if (focused_ >= 0) lighten(trace_.steps[static_cast<std::size_t>(focused_)]);
  in_.clear();
  in_.seekg(offsets_[static_cast<std::size_t>(step)]);
  std::string line;
  try {
    if (!read_line(in_, line, filename_, 0)) throw InputError("step " + std::to_string(step), "cannot be read again");
    const Json j = parse_json_text(line, "step " + std::to_string(step));
    std::vector<Eigen::VectorXd> flown;
    trace_.steps[static_cast<std::size_t>(step)] = step_from_json(j.at("step"), "step", trace_, "flown", &flown);
  } catch (const InputError& e) {
    throw in_file(filename_, e);
  } catch (const Json::exception& e) {
    throw SystemError(filename_ + ": step " + std::to_string(step) + " changed while it was read: " + e.what());
  }
  focused_ = step;
}

Trace load_trace(const std::string& filename) { return TraceFile(filename, /*keep_histories=*/true).take(); }

bool is_trace_file(const std::string& filename) {
  std::ifstream in;
  open_for_reading(in, filename, "a JSON file", UINT64_MAX);
  std::string line;
  if (read_line(in, line, filename, 1, kMaxInputFileBytes)) {
    const Json first = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!first.is_discarded()) return first.is_object() && first.contains("format");
  }
  const Json whole = read_json_file(filename);  // a document over many lines, with the reader's messages
  return whole.is_object() && whole.contains("format");
}

void save_trace(const Trace& t, const std::string& filename) {
  TraceWriter w(filename, t);
  // The flown path is split evenly among the steps (each step flies the same number of sub-steps).
  const std::size_t n = t.steps.size();
  const std::size_t flown_total = t.path.empty() ? 0 : t.path.size() - 1;
  const std::size_t per = n > 0 ? flown_total / n : 0;
  std::vector<Eigen::VectorXd> flown;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t from = 1 + k * per, to = k + 1 == n ? 1 + flown_total : from + per;
    flown.assign(t.path.begin() + static_cast<std::ptrdiff_t>(std::min(from, t.path.size())),
                 t.path.begin() + static_cast<std::ptrdiff_t>(std::min(to, t.path.size())));
    w.step(t.steps[k], flown);
  }
  w.finish(t.summary, t.final_state);
}

}  // namespace egompc::engine
