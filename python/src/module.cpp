// egompc for Python: the engine and the offscreen renderer behind pybind11, numpy arrays in and
// out. No numerics of its own: every number comes from the C++ library, so what Python sees is
// what `egompc run`, `egompc render --export-grids` and the views compute.
//
// Threads: long C++ work that calls no Python (a Kriging fit, a built-in closed loop, slices,
// frames) runs with the GIL released. A Python objective, model or cost takes the GIL back for
// each call, checks for Ctrl-C there, and an exception it raises propagates to the caller.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mutex>

#include "engine/egompc.hpp"
#include "engine/gp/kernels.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/slices.hpp"
#include "render/frame.hpp"
#include "render/views.hpp"

namespace py = pybind11;
using namespace egompc::engine;
namespace render = egompc::render;

namespace {

// ---------------------------------------------------------------- Python values <-> JSON

// Python values as deep as a scene ever is, and far less deep than the C stack allows.
constexpr int kMaxValueDepth = 256;

// The containers being converted, from the root down: one met again is a cycle.
Json to_json_value(const py::handle& h, const std::string& path, std::vector<PyObject*>& open) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) {
    long long v = 0;
    try {
      v = h.cast<long long>();
    } catch (const py::cast_error&) {
      throw InputError(path, "expected an integer that fits in 64 bits, got " + py::str(h).cast<std::string>().substr(0, 40));
    }
    return v >= 0 ? Json(static_cast<std::uint64_t>(v)) : Json(v);  // as nlohmann reads a JSON file
  }
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  const bool container = py::isinstance<py::dict>(h) || py::isinstance<py::array>(h) || py::isinstance<py::sequence>(h);
  if (container) {
    if (std::find(open.begin(), open.end(), h.ptr()) != open.end())
      throw InputError(path.empty() ? "(root)" : path, "contains itself (a list or dict that holds a reference to itself)");
    if (static_cast<int>(open.size()) >= kMaxValueDepth)
      throw InputError(path.size() > 80 ? path.substr(0, 80) + "..." : path,
                       "is nested more than " + std::to_string(kMaxValueDepth) + " levels deep");
  }
  struct Opened {  // popped however the conversion below ends
    std::vector<PyObject*>& open;
    ~Opened() { open.pop_back(); }
  };
  if (py::isinstance<py::dict>(h)) {
    open.push_back(h.ptr());
    Opened guard{open};
    Json o = Json::object();
    for (auto item : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first)) throw InputError(path, "keys must be strings");
      const std::string k = item.first.cast<std::string>();
      o[k] = to_json_value(item.second, path.empty() ? k : path + "." + k, open);
    }
    return o;
  }
  if (py::isinstance<py::array>(h)) return to_json_value(h.attr("tolist")(), path, open);
  if (py::isinstance<py::sequence>(h)) {
    open.push_back(h.ptr());
    Opened guard{open};
    Json a = Json::array();
    std::size_t i = 0;
    for (auto item : h.cast<py::sequence>())
      a.push_back(to_json_value(item, path + "[" + std::to_string(i++) + "]", open));
    return a;
  }
  if (py::hasattr(h, "__float__")) return h.cast<double>();  // numpy scalars
  throw InputError(path, "expected a number, string, bool, list or dict, got " +
                             py::str(h.get_type().attr("__name__")).cast<std::string>());
}

Json to_json_value(const py::handle& h, const std::string& path) {
  std::vector<PyObject*> open;
  return to_json_value(h, path, open);
}

py::object from_json_value(const Json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

EgoOptions ego_options(const py::object& options, const std::string& mode) {
  EgoOptions base = ego_preset(mode);
  if (options.is_none()) return base;
  return ego_options_from_json(to_json_value(options, "options"), "options", base);
}

Box box_of(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  Box b(lower, upper);
  b.validate("bounds");
  return b;
}

// ---------------------------------------------------------------- what user callbacks return

std::string type_name(const py::handle& h) { return py::str(h.get_type().attr("__name__")).cast<std::string>(); }

// `r` as `expected` numbers (a list, tuple or 1-D array), or InputError naming `who`, what it
// should be and what it is. For a callback's result (`returned`: "returned a str", "returned 3
// values") checked at every call, before a value is copied anywhere (a state holds at most
// kMaxStateDim numbers); for an argument ("is a str", "has 3 values").
Eigen::VectorXd checked_vector(const py::handle& r, const std::string& who, bool returned, Eigen::Index expected,
                               const std::string& what) {
  const std::string want = "expected " + std::to_string(expected) + " " + what;
  const char* is_a = returned ? "returned a " : "is a ";
  if (py::isinstance<py::str>(r) || py::isinstance<py::bytes>(r) || r.is_none())
    throw InputError(who, is_a + type_name(r) + ", " + want + " (a list or 1-D array)");
  auto a = py::array_t<double, py::array::forcecast>::ensure(r);
  if (!a) {
    PyErr_Clear();
    throw InputError(who, is_a + type_name(r) + " that is not numbers, " + want);
  }
  if (a.ndim() != 1)
    throw InputError(who, std::string(returned ? "returned" : "is") + " an array of shape " +
                              py::str(a.attr("shape")).cast<std::string>() + ", " + want + " in a 1-D array");
  if (a.shape(0) != expected)
    throw InputError(who, std::string(returned ? "returned " : "has ") + std::to_string(a.shape(0)) +
                              (a.shape(0) == 1 ? " value, " : " values, ") + want);
  Eigen::VectorXd v(expected);
  const auto u = a.unchecked<1>();
  for (Eigen::Index i = 0; i < expected; ++i) v[i] = u(i);
  return v;
}

Eigen::VectorXd vector_result(const py::handle& r, const std::string& callback, Eigen::Index expected,
                              const std::string& what) {
  return checked_vector(r, callback, true, expected, what);
}

double number_result(const py::handle& r, const std::string& callback) {
  if (py::isinstance<py::bool_>(r) || py::isinstance<py::str>(r) || r.is_none() || !py::hasattr(r, "__float__"))
    throw InputError(callback, "returned a " + type_name(r) + ", expected a number");
  try {
    return r.cast<double>();
  } catch (const py::cast_error&) {
    throw InputError(callback, "returned a " + type_name(r) + " that is not a number, expected a number");
  }
}

// A Python callable as an objective: the GIL for each call, Ctrl-C checked there.
Objective python_objective(const py::function& f) {
  return [f](const Eigen::VectorXd& x) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    const py::object v = f(py::array_t<double>(x.size(), x.data()));
    return number_result(v, "f");
  };
}

BatchedObjective python_batched_objective(const py::function& f) {
  return [f](const Eigen::MatrixXd& X) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = X;
    const py::object v = f(py::array_t<double>({rows.rows(), rows.cols()}, rows.data()));
    return vector_result(v, "f (batched)", X.rows(), "values, one for each row of points");
  };
}

// ---------------------------------------------------------------- Python models and costs

// model.states() or model.controls(): names, or (name, unit) pairs; at most `max` of them.
std::vector<Variable> variables_of(const py::object& list, const std::string& what, int max) {
  if (py::isinstance<py::str>(list) || !py::isinstance<py::sequence>(list))
    throw InputError(what, "returned a " + type_name(list) + ", expected a list of names or (name, unit) pairs");
  const auto seq = list.cast<py::sequence>();
  if (seq.size() < 1 || seq.size() > static_cast<std::size_t>(max))
    throw InputError(what, "must list 1 to " + std::to_string(max) + " components, got " + std::to_string(seq.size()));
  std::vector<Variable> out;
  for (auto item : seq) {
    if (py::isinstance<py::str>(item)) {
      out.push_back({item.cast<std::string>(), ""});
      continue;
    }
    if (!py::isinstance<py::sequence>(item) || py::len(item) != 2 || !py::isinstance<py::str>(item.cast<py::sequence>()[0]) ||
        !py::isinstance<py::str>(item.cast<py::sequence>()[1]))
      throw InputError(what, "expected names or (name, unit) pairs of strings, got a " + type_name(item));
    const auto t = item.cast<py::sequence>();
    out.push_back({t[0].cast<std::string>(), t[1].cast<std::string>()});
  }
  return out;
}

std::string name_of(const py::object& obj, const char* fallback, const char* what) {
  if (!py::hasattr(obj, "name")) return fallback;
  const py::object n = obj.attr("name")();
  if (!py::isinstance<py::str>(n)) throw InputError(what, "returned a " + type_name(n) + ", expected a string");
  return n.cast<std::string>();
}

// Any Python object with name(), states(), controls(), derivative(x, u) and optionally planar()
// and step(x, u, dt) (a discrete model). The metadata is read once.
class PythonModel final : public Model {
public:
  explicit PythonModel(py::object obj) : obj_(std::move(obj)) {
    name_ = name_of(obj_, "python_model", "model.name()");
    for (const char* f : {"states", "controls"})
      if (!py::hasattr(obj_, f)) throw InputError("model", std::string("a Python model needs ") + f + "()");
    states_ = variables_of(obj_.attr("states")(), "model.states()", kMaxStateDim);
    controls_ = variables_of(obj_.attr("controls")(), "model.controls()", kMaxControlDim);
    if (py::hasattr(obj_, "planar")) {
      const py::object r = obj_.attr("planar")();
      std::vector<int> p;
      try {
        p = r.cast<std::vector<int>>();
      } catch (const py::cast_error&) {
        throw InputError("model.planar()", "returned a " + type_name(r) + ", expected (x, y, heading) state indices");
      }
      if (p.size() != 3) throw InputError("model.planar()", "expected (x, y, heading) state indices, got " + std::to_string(p.size()) + " values");
      planar_ = {p[0], p[1], p[2]};
    }
    discrete_ = py::hasattr(obj_, "step");
    if (!discrete_ && !py::hasattr(obj_, "derivative"))
      throw InputError("model", "a Python model needs derivative(x, u) or step(x, u, dt)");
  }
  ~PythonModel() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
  }
  std::string name() const override { return name_; }
  int state_dim() const override { return static_cast<int>(states_.size()); }
  int control_dim() const override { return static_cast<int>(controls_.size()); }
  std::vector<Variable> states() const override { return states_; }
  std::vector<Variable> controls() const override { return controls_; }
  PlanarIndices planar() const override { return planar_; }
  void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const override {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    const py::object r = obj_.attr("derivative")(array(x), array(u));
    dx = StateVector(vector_result(r, "model.derivative()", state_dim(), "values (dx/dt, one for each state)"));
  }
  StateVector advance(const StateVector& x, const ControlVector& u, double dt, int substeps,
                      std::vector<StateVector>* path) const override {
    if (!discrete_) return Model::advance(x, u, dt, substeps, path);
    StateVector next;
    {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      next = StateVector(vector_result(obj_.attr("step")(array(x), array(u), dt), "model.step()", state_dim(),
                                       "values (the next state)"));
    }
    if (path) path->push_back(next);
    return next;
  }

private:
  template <class V>
  static py::array_t<double> array(const V& v) {
    return py::array_t<double>(v.size(), v.data());
  }
  py::object obj_;
  std::string name_;
  std::vector<Variable> states_, controls_;
  PlanarIndices planar_;
  bool discrete_ = false;
};

// Any Python object with name(), term_names() and evaluate(p) returning the term values, where
// p has states (h+1 x n), controls (h x m), positions (h+1 x 2), time, delta.
class PythonCost final : public Cost {
public:
  explicit PythonCost(py::object obj) : obj_(std::move(obj)) {
    name_ = name_of(obj_, "python_cost", "cost.name()");
    for (const char* f : {"term_names", "evaluate"})
      if (!py::hasattr(obj_, f)) throw InputError("cost", std::string("a Python cost needs ") + f + "()");
    const py::object names = obj_.attr("term_names")();
    try {
      if (py::isinstance<py::str>(names)) throw py::cast_error();
      terms_ = names.cast<std::vector<std::string>>();
    } catch (const py::cast_error&) {
      throw InputError("cost.term_names()", "returned a " + type_name(names) + ", expected a list of strings");
    }
    if (terms_.empty() || terms_.size() > kMaxCostTerms)
      throw InputError("cost.term_names()", "must name 1 to " + std::to_string(kMaxCostTerms) + " terms, got " +
                                                std::to_string(terms_.size()));
  }
  ~PythonCost() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
  }
  std::string name() const override { return name_; }
  std::vector<std::string> term_names() const override { return terms_; }
  void evaluate(const Prediction& p, CostTerms& out) const override {
    const int n = p.model->state_dim();
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> S(p.h + 1, n), U(p.h, p.m), P(p.h + 1, 2);
    for (int k = 0; k <= p.h; ++k) {
      S.row(k) = p.states[static_cast<std::size_t>(k)].transpose();
      // Element by element: on Eigen's copy into the row GCC 12 warned (-Wstringop-overread).
      const Eigen::Vector2d xy = p.position(k);
      P(k, 0) = xy[0];
      P(k, 1) = xy[1];
    }
    for (int k = 0; k < p.h; ++k) U.row(k) = p.control(k).transpose();
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    py::object types = py::module_::import("types");
    py::object pred = types.attr("SimpleNamespace")(
        py::arg("states") = py::array_t<double>({S.rows(), S.cols()}, S.data()),
        py::arg("controls") = py::array_t<double>({U.rows(), U.cols()}, U.data()),
        py::arg("positions") = py::array_t<double>({P.rows(), P.cols()}, P.data()), py::arg("time") = p.time,
        py::arg("delta") = p.delta, py::arg("h") = p.h);
    const Eigen::VectorXd v = vector_result(obj_.attr("evaluate")(pred), "cost.evaluate()",
                                            static_cast<Eigen::Index>(terms_.size()), "values, one for each of term_names()");
    out.values.assign(v.data(), v.data() + v.size());
  }

private:
  py::object obj_;
  std::string name_;
  std::vector<std::string> terms_;
};

std::shared_ptr<const Model> model_of(const py::object& m) {
  if (py::isinstance<py::str>(m)) {
    Scene s = default_scene();
    s.model.type = m.cast<std::string>();
    return s.make_model();
  }
  return std::make_shared<PythonModel>(m);
}

void check_columns(const KrigingModel& k, const Eigen::Ref<const Eigen::MatrixXd>& Xq) {
  if (Xq.cols() != k.dim())
    throw InputError("Xq", "expected " + std::to_string(k.dim()) + " columns, got " + std::to_string(Xq.cols()));
}

// ---------------------------------------------------------------- traces

Eigen::MatrixXd rows_of(const std::vector<Eigen::VectorXd>& xs) {
  if (xs.empty()) return {};
  Eigen::MatrixXd m(static_cast<Eigen::Index>(xs.size()), xs.front().size());
  for (std::size_t i = 0; i < xs.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = xs[i].transpose();
  return m;
}

py::dict slice_dict(const render::SliceGrids& g) {
  py::dict d;
  d["step"] = g.step;
  d["iteration"] = g.iteration;
  d["dims"] = py::make_tuple(g.dim_x, g.dim_y);
  d["xs"] = g.xs;
  d["ys"] = g.ys;
  d["mean"] = g.mean;
  d["sd"] = g.sd;
  d["truth"] = g.truth;
  d["ei"] = g.ei;
  d["points"] = g.points;
  d["point_values"] = g.point_values;
  d["origin"] = g.origin;
  d["u_best"] = g.u_best;
  d["x_next"] = g.x_next;
  d["y_min"] = g.y_min;
  d["length_scales"] = g.length_scales;
  d["zoomed"] = g.zoomed;
  return d;
}

// "fig8: goal_reached after 21 steps, closed-loop cost 4276.58, solver ego": a trace in a line.
std::string trace_line(const Trace& t) {
  char b[256];
  std::snprintf(b, sizeof b, "%s: %s after %d steps, closed-loop cost %.6g, solver %s", t.scene.name.c_str(),
                to_string(t.summary.status).c_str(), t.summary.steps, t.summary.closed_loop_cost,
                t.steps.empty() ? "none" : t.steps.front().solve.solver.c_str());
  return b;
}

std::string html_escaped(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

// The summary as a small table, for Jupyter.
std::string trace_html(const Trace& t) {
  const Json sum = to_json(t)["summary"];
  Json states = Json::array(), controls = Json::array();
  for (const auto& v : t.info.states) states.push_back(v.unit.empty() ? v.name : v.name + " (" + v.unit + ")");
  for (const auto& v : t.info.controls) controls.push_back(v.unit.empty() ? v.name : v.name + " (" + v.unit + ")");
  std::string h = "<table><caption>egompc.Trace of <b>" + html_escaped(t.scene.name) + "</b>: " +
                  std::to_string(t.steps.size()) + " steps, states " + html_escaped(states.dump()) +
                  ", controls " + html_escaped(controls.dump()) + "</caption>";
  for (auto it = sum.begin(); it != sum.end(); ++it)
    h += "<tr><th style=\"text-align:left\">" + html_escaped(it.key()) + "</th><td>" + html_escaped(it.value().dump()) + "</td></tr>";
  return h + "</table>";
}

// One offscreen context and renderer for the process, made on first use.
std::mutex render_mutex;
render::Renderer& shared_renderer() {
  static std::unique_ptr<render::GlContext> context = render::create_offscreen_context("auto");
  static render::Renderer renderer(*context);
  return renderer;
}

// A step of the trace by its index, or InputError("step") with the valid range in Python's terms.
const TraceStep& step_of(const Trace& t, long long step) {
  const auto n = static_cast<long long>(t.steps.size());
  if (n == 0) throw InputError("step", "the trace has no steps");
  if (step < 0 || step >= n)
    throw InputError("step", "must be in range(" + std::to_string(n) + "), 0 to " + std::to_string(n - 1) + ", got " +
                                 std::to_string(step));
  return t.steps[static_cast<std::size_t>(step)];
}

render::Image frame_of(const Trace& t, int step, int iteration, const std::string& layout, int width, int height,
                       std::pair<int, int> dims, int resolution, bool zoom) {
  if (width < 64 || width > 8192 || height < 64 || height > 8192)
    throw InputError("size", "width and height must be in [64, 8192], got " + std::to_string(width) + "x" +
                                 std::to_string(height));
  if (step < 0 || step >= static_cast<int>(t.steps.size()))
    throw InputError("step", "must be in [0, " + std::to_string(static_cast<int>(t.steps.size()) - 1) + "], got " +
                                 std::to_string(step));
  render::FrameSpec f;
  f.step = step;
  f.iteration = iteration;
  f.dim_x = dims.first;
  f.dim_y = dims.second;
  f.resolution = resolution;
  f.zoom = zoom;
  const render::Layout L = render::layout_by_name_or_file(layout);
  std::lock_guard<std::mutex> lock(render_mutex);
  return render::render_frame(shared_renderer(), L, t, f, width, height);
}

}  // namespace

PYBIND11_MODULE(_egompc, m) {
  m.doc() = "egompc: NMPC solved by Kriging-based global optimization (EGO), and views of how it works";
  // Every docstring opens with its own signature line, in Python's terms (egompc.Trace, not
  // egompc._egompc.Trace); pybind11's generated one would stand above it twice over.
  py::options options;
  options.disable_function_signatures();
  m.attr("__version__") = this_software().version;
  m.def("version", &version_string, "version() -> str\n\nThe version and, for a build from a checkout, its commit: 'egompc 0.4.0 (commit ...)'.");
  m.def("kernels", [] { return std::string(kernels::active().name); },
        "kernels() -> str\n\nThe copy of the Kriging kernels this CPU runs: 'baseline', 'x86-64-v3' or 'x86-64-v4'\n"
        "(the same numbers from each; the environment variable EGOMPC_KERNELS forces one).");
  m.def(
      "encode_png",
      [](const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& rgb) {
        if (rgb.ndim() != 3 || (rgb.shape(2) != 3 && rgb.shape(2) != 4) || rgb.shape(0) < 1 || rgb.shape(1) < 1 ||
            rgb.shape(0) > 16384 || rgb.shape(1) > 16384)
          throw InputError("rgb", "expected an array of shape (height, width, 3 or 4), each side 1 to 16384, got shape " +
                                      py::str(rgb.attr("shape")).cast<std::string>());
        render::Image img;
        img.width = static_cast<int>(rgb.shape(1));
        img.height = static_cast<int>(rgb.shape(0));
        img.rgba.assign(static_cast<std::size_t>(img.width) * img.height * 4, 255);
        const auto a = rgb.unchecked<3>();
        for (py::ssize_t y = 0; y < rgb.shape(0); ++y)
          for (py::ssize_t x = 0; x < rgb.shape(1); ++x)
            for (py::ssize_t c = 0; c < rgb.shape(2); ++c)
              img.rgba[(static_cast<std::size_t>(y) * img.width + x) * 4 + c] = a(y, x, c);
        std::vector<std::uint8_t> png;
        {
          py::gil_scoped_release release;
          png = render::encode_png(img);
        }
        return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
      },
      py::arg("rgb"),
      "encode_png(rgb) -> bytes\n\nA PNG file's bytes for an (height, width, 3) or (height, width, 4) uint8 array, by the\n"
      "encoder `egompc render` uses (what a Frame shows in Jupyter). Raises InputError for another shape.");

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<NumericalError> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  input_error.attr("__doc__") =
      "Bad input (a ValueError): the message names the argument, field or callback, what was expected and what was found.";
  numerical_error.attr("__doc__") =
      "A numerical failure of ours, not of the input (a RuntimeError): where it happened and what failed.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const NumericalError& e) {
      numerical_error(e.what());
    }
  });

  // -------------------------------------------------------------- results
  py::class_<EgoIteration>(m, "EgoIteration", "What one EI iteration did (SolveResult.iterations)")
      .def_readonly("iteration", &EgoIteration::iteration, "int: the iteration, from 1")
      .def_readonly("design_size", &EgoIteration::design_size, "int: the points the model of this iteration was fit on (the first design_size rows of SolveResult.X)")
      .def_readonly("search_lo", &EgoIteration::search_lo, "numpy.ndarray (d,): the lower corner of the box the criterion was searched in, when a trust region narrowed it (else empty)")
      .def_readonly("search_hi", &EgoIteration::search_hi, "numpy.ndarray (d,): the upper corner of search_lo's box (empty without a trust region)")
      .def_readonly("refit", &EgoIteration::refit, "bool: the model was fit anew (else the previous factor grown by a point)")
      .def_readonly("length_scales", &EgoIteration::length_scales, "numpy.ndarray (d,): the correlation length-scales, in the scaled units of [-1, 1]^d")
      .def_readonly("nugget", &EgoIteration::nugget, "float: the nugget (noise variance over process variance) of the fit")
      .def_readonly("jitter", &EgoIteration::jitter, "float: the jitter Cholesky needed (0 when none)")
      .def_readonly("sigma2", &EgoIteration::sigma2, "float: the process variance, standardized units (>= 0)")
      .def_readonly("log_likelihood", &EgoIteration::log_likelihood, "float: the concentrated log-likelihood of the fit")
      .def_readonly("y_min", &EgoIteration::y_min, "float: the best value known when EI was maximized (EI's y_min)")
      .def_readonly("y_cap", &EgoIteration::y_cap,
                    "float: the cap on the values the model saw (options winsorize_quantile); inf: none")
      .def_readonly("ei_max", &EgoIteration::ei_max, "float: the expected improvement at the chosen point, in the objective's units")
      .def_readonly("log_ei_max", &EgoIteration::log_ei_max, "float: its natural logarithm (-inf where EI underflowed)")
      .def_readonly("exploit", &EgoIteration::exploit, "bool: the point minimizes the Kriging mean (options exploit_last) instead of maximizing EI")
      .def_readonly("x_next", &EgoIteration::x_next, "numpy.ndarray (d,): the point the criterion chose")
      .def_readonly("skipped", &EgoIteration::skipped, "bool: x_next duplicated a design point and was not evaluated")
      .def_readonly("fit_ms", &EgoIteration::fit_ms, "float: wall time of the fit (ms)")
      .def_readonly("search_ms", &EgoIteration::search_ms, "float: wall time of the EI search (ms)")
      .def_readonly("objective_ms", &EgoIteration::objective_ms, "float: wall time of the objective's evaluation (ms)");

  py::class_<SolveResult>(m, "SolveResult", "An EGO (or other solver's) result: the best point and the whole history")
      .def_readonly("solver", &SolveResult::solver, "str: the solver ('ego', 'random', 'mppi', ...)")
      .def_readonly("x_best", &SolveResult::x_best, "numpy.ndarray (d,): the best evaluated point")
      .def_readonly("y_best", &SolveResult::y_best, "float: its value")
      .def_readonly("X", &SolveResult::X, "numpy.ndarray (n, d): every evaluated point, in order, one a row")
      .def_readonly("y", &SolveResult::y, "numpy.ndarray (n,): their values")
      .def_property_readonly(
          "origin", [](const SolveResult& r) { return py::array_t<int>(static_cast<py::ssize_t>(r.origin.size()), r.origin.data()); },
          "numpy.ndarray (n,) of int: where each point of X came from: 0 the initial design, k EI iteration k, -1 a warm "
          "start, -2 the local search after the EI iterations (polish_evaluations)")
      .def_readonly("iterations", &SolveResult::iterations, "list[EgoIteration]: what each EI iteration did (EGO only)")
      .def_readonly("evaluations", &SolveResult::evaluations, "int: objective evaluations made")
      .def_readonly("hit_time_budget", &SolveResult::hit_time_budget, "bool: the anytime stop (options time_budget_ms) ended the solve")
      .def_readonly("elapsed_ms", &SolveResult::elapsed_ms, "float: wall time of the whole solve (ms)")
      .def_readonly("fit_ms", &SolveResult::fit_ms, "float: of it, Kriging fits (ms)")
      .def_readonly("search_ms", &SolveResult::search_ms, "float: of it, EI searches (ms)")
      .def_readonly("objective_ms", &SolveResult::objective_ms, "float: of it, the objective (ms)")
      .def("brief_report", &SolveResult::brief_report,
           "brief_report() -> str\n\nOne line: the solver, its best value, the evaluations and the time.")
      .def("to_dict", [](const SolveResult& r) { return from_json_value(to_json(r)); },
           "to_dict() -> dict\n\nThe result as the trace records it (the JSON of a step's \"solve\"), with the timings.")
      .def("__repr__", [](const SolveResult& r) { return "<egompc.SolveResult " + r.brief_report() + ">"; });

  // -------------------------------------------------------------- the optimizer
  m.def(
      "ego_minimize",
      [](const py::function& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const py::object& options,
         std::uint64_t seed, const std::string& mode, bool batched) {
        const Box box = box_of(lower, upper);
        const EgoOptions o = ego_options(options, mode);
        Rng rng(seed);
        if (batched) {
          const BatchedObjective g = python_batched_objective(f);
          py::gil_scoped_release release;
          return ego_minimize_batched(g, box, o, rng);
        }
        const Objective g = python_objective(f);
        py::gil_scoped_release release;
        return ego_minimize(g, box, o, rng);
      },
      py::arg("f"), py::arg("lower"), py::arg("upper"), py::arg("options") = py::none(), py::arg("seed") = 1,
      py::arg("mode") = "paper", py::arg("batched") = false,
      "ego_minimize(f, lower, upper, options=None, seed=1, mode='paper', batched=False) -> SolveResult\n"
      "\n"
      "Minimizes f over the box [lower, upper] by EGO: a Latin-hypercube design, a Kriging model of f,\n"
      "then points chosen one by one by maximizing expected improvement (Jones et al. 1998).\n"
      "\n"
      "f: takes a point, a 1-D float64 array of d = len(lower), and returns a number; with batched=True\n"
      "   it takes a (k, d) array of points as rows and returns k numbers.\n"
      "lower, upper: sequences of d finite bounds, lower < upper (each range at least 1e-100 wide).\n"
      "options: a dict with the keys of a scene's solver.ego block (`egompc options` lists them), over\n"
      "   the preset `mode`: 'paper' (the paper's method) or 'ml' (maximum-likelihood Kriging, ours).\n"
      "seed: the random generator's seed; the same seed gives the same result, bit for bit.\n"
      "Returns a SolveResult: x_best, y_best, X, y, origin and each EI iteration.\n"
      "Raises InputError for bad bounds or options (naming the key), when f returns anything but a\n"
      "finite number (naming f and what it returned), and past the totals of the docs' Bounds table\n"
      "(d <= 100, at most 2,000 model points). An exception raised by f propagates as it is.");

  // -------------------------------------------------------------- Kriging on its own
  py::class_<KrigingModel>(m, "KrigingModel", "A fitted Kriging model (inputs in the caller's units)")
      .def_readonly("X", &KrigingModel::X, "numpy.ndarray (n, d): the design points, in the caller's units")
      .def_readonly("y", &KrigingModel::y, "numpy.ndarray (n,): their values")
      .def_readonly("length_scales", &KrigingModel::length_scales, "numpy.ndarray (d,): the length-scales, in the scaled units of [-1, 1]^d")
      .def_readonly("nugget", &KrigingModel::nugget, "float: the nugget")
      .def_readonly("jitter", &KrigingModel::jitter, "float: the jitter Cholesky needed")
      .def_readonly("sigma2", &KrigingModel::sigma2, "float: the process variance, standardized units")
      .def_readonly("beta", &KrigingModel::beta, "float: the constant trend (ordinary Kriging; 0 in simple Kriging), standardized units")
      .def_readonly("log_likelihood", &KrigingModel::log_likelihood, "float: the concentrated log-likelihood")
      .def_property_readonly("process_variance", &KrigingModel::process_variance,
                             "float: the process variance in the objective's units (sigma2 times the output scale squared)")
      .def(
          "predict",
          [](const KrigingModel& k, const Eigen::Ref<const Eigen::MatrixXd>& Xq) {
            check_columns(k, Xq);
            Eigen::VectorXd mean, var;
            {
              py::gil_scoped_release release;
              predict(k, Xq, mean, var);
            }
            return py::make_tuple(mean, Eigen::VectorXd(var.array().sqrt()));
          },
          py::arg("Xq"), "predict(Xq) -> (numpy.ndarray, numpy.ndarray)\n"
      "\n"
      "The Kriging mean and standard deviation at the rows of Xq, an (n, d) array in the caller's units,\n"
      "both of shape (n,). An F-ordered float64 array is read without a copy. InputError when Xq\n"
      "does not have d columns.")
      .def(
          "expected_improvement",
          [](const KrigingModel& k, const Eigen::Ref<const Eigen::MatrixXd>& Xq, std::optional<double> y_min) {
            check_columns(k, Xq);
            Eigen::VectorXd mean, var;
            py::gil_scoped_release release;
            predict(k, Xq, mean, var);
            return Eigen::VectorXd(
                expected_improvement(mean.array(), var.array().sqrt(), y_min ? *y_min : k.y.minCoeff()).matrix());
          },
          py::arg("Xq"), py::arg("y_min") = py::none(), "expected_improvement(Xq, y_min=None) -> numpy.ndarray\n"
      "\n"
      "Expected improvement (the paper's eq. 13-14) at the rows of Xq, shape (n,), below y_min\n"
      "(default: the best of the model's y). InputError when Xq does not have d columns.");

  m.def(
      "fit_kriging",
      [](const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& lower,
         const Eigen::VectorXd& upper, const py::object& options, std::optional<Eigen::VectorXd> length_scales,
         std::optional<double> nugget) {
        const Box box = box_of(lower, upper);
        KrigingOptions o;
        if (!options.is_none()) o = kriging_options_from_json(to_json_value(options, "options"), "options");
        py::gil_scoped_release release;
        if (length_scales) return assemble_kriging(X, y, box, o, {*length_scales, nugget ? *nugget : o.nugget});
        return fit_kriging(X, y, box, o);
      },
      py::arg("X"), py::arg("y"), py::arg("lower"), py::arg("upper"), py::arg("options") = py::none(),
      py::arg("length_scales") = py::none(), py::arg("nugget") = py::none(),
      "fit_kriging(X, y, lower, upper, options=None, length_scales=None, nugget=None) -> KrigingModel\n"
      "\n"
      "Fits a Kriging model to the n points X, an (n, d) array, and their values y, shape (n,), in the box\n"
      "[lower, upper] (inputs are scaled to [-1, 1]^d, outputs standardized). options: the keys of a\n"
      "scene's solver.ego.kriging block; with length_scale_mode='ml' the length-scales and nugget are\n"
      "estimated by maximum likelihood, else length_scales (scaled units, shape (d,)) or the options'\n"
      "length_scale are used. Raises InputError for mismatched shapes or bad options, NumericalError\n"
      "when no allowed jitter makes the correlation matrix positive definite.");

  // -------------------------------------------------------------- traces
  py::class_<TraceStep>(m, "TraceStep", "One NMPC step of a trace")
      .def_readonly("index", &TraceStep::index, "int: the step k, from 0")
      .def_readonly("time", &TraceStep::time, "float: its time, k * delta (s)")
      .def_readonly("state", &TraceStep::state, "numpy.ndarray (n,): the measured state at the start of the step")
      .def_readonly("control", &TraceStep::control, "numpy.ndarray (m,): the control applied over [t, t + delta]")
      .def_readonly("u_h", &TraceStep::u_h, "numpy.ndarray (m*h,): the solver's plan u_h*")
      .def_readonly("cost", &TraceStep::cost, "float: its predicted cost y(u_h*)")
      .def_property_readonly("predicted", [](const TraceStep& s) { return rows_of(s.predicted); },
                             "numpy.ndarray (h + 1, n): the states predicted from `state` under u_h*")
      .def_readonly("solve", &TraceStep::solve, "SolveResult: the solver's whole history at this step")
      .def_readonly("step_ms", &TraceStep::step_ms, "float: wall time of the step (ms; 0 in a trace read back, which does not store it)");

  py::class_<Trace>(m, "Trace", "What a closed-loop run produced (egompc run's trace.jsonl)")
      .def_readonly("steps", &Trace::steps, "list[TraceStep]: the steps, in order")
      .def_property_readonly("path", [](const Trace& t) { return rows_of(t.path); },
                             "numpy.ndarray (k, n): every state flown, the RK4 sub-steps included, from the start")
      .def_property_readonly("states", [](const Trace& t) {
        std::vector<Eigen::VectorXd> xs;
        for (const auto& s : t.steps) xs.push_back(s.state);
        return rows_of(xs);
      }, "numpy.ndarray (steps, n): the state at the start of each step")
      .def_property_readonly("controls", [](const Trace& t) {
        std::vector<Eigen::VectorXd> us;
        for (const auto& s : t.steps) us.push_back(s.control);
        return rows_of(us);
      }, "numpy.ndarray (steps, m): the control applied at each step")
      .def_property_readonly("times", [](const Trace& t) {
        Eigen::VectorXd ts(static_cast<Eigen::Index>(t.steps.size()));
        for (std::size_t i = 0; i < t.steps.size(); ++i) ts[static_cast<Eigen::Index>(i)] = t.steps[i].time;
        return ts;
      }, "numpy.ndarray (steps,): each step's time (s)")
      .def_readonly("final_state", &Trace::final_state, "numpy.ndarray (n,): the state after the last step")
      .def("__repr__", [](const Trace& t) { return "<egompc.Trace " + trace_line(t) + ">"; })
      .def("_repr_html_", &trace_html, "_repr_html_() -> str\n\nA short HTML summary of the run, which Jupyter shows for a Trace.")
      .def_property_readonly("summary", [](const Trace& t) { return from_json_value(to_json(t)["summary"]); },
                             "dict: how the run ended: status, steps, time_to_goal, closed_loop_cost, control_energy,\n"
                             "min_clearance, final_distance, closest_approach, evaluations")
      .def_property_readonly("problem", [](const Trace& t) { return from_json_value(to_json(t)["problem"]); },
                             "dict: the model and cost: states and controls with their units, cost terms, planar indices")
      .def_property_readonly("scene", [](const Trace& t) { return from_json_value(to_json(t.scene)); },
                             "dict: the scene that made the run, as a scene file holds it")
      .def_property_readonly(
          "cost_terms",
          [](const Trace& t) {
            py::dict d;
            const auto n = static_cast<Eigen::Index>(t.steps.size());
            for (std::size_t i = 0; i < t.info.cost_terms.size(); ++i) {
              Eigen::VectorXd v(n);
              for (Eigen::Index k = 0; k < n; ++k) {
                const auto& vals = t.steps[static_cast<std::size_t>(k)].cost_terms.values;
                v[k] = i < vals.size() ? vals[i] : std::nan("");
              }
              d[py::str(t.info.cost_terms[i])] = v;
            }
            return d;
          },
          "dict[str, numpy.ndarray (steps,)]: each cost term's predicted value at every step, by the term's name")
      .def("to_json", [](const Trace& t) { return to_json(t).dump(1) + "\n"; },
           "to_json() -> str\n\nThe trace as one JSON document (format version 2, which load_trace reads too).")
      .def("save", [](const Trace& t, const std::string& f) { save_trace(t, f); }, py::arg("filename"),
           "save(filename)\n\nWrites the trace as `egompc run` does (JSON Lines, format 3), under a temporary name renamed into\n"
           "place. Raises InputError when filename is a folder, a device or a FIFO, or cannot be created.")
      .def(
          "model_at",
          [](const Trace& t, int step, int iteration) {
            const auto& st = step_of(t, step);
            const int n = static_cast<int>(st.solve.iterations.size());
            if (n == 0) throw InputError("step", "step " + std::to_string(step) + "'s solver built no Kriging model");
            const int k = iteration < 0 ? n - 1 : iteration;
            if (k >= n) throw InputError("iteration", "must be in [0, " + std::to_string(n - 1) + "], got " + std::to_string(k));
            return ego_model_at(st.solve, k, t.scene.decision_box(), t.scene.solver.ego.kriging);
          },
          py::arg("step"), py::arg("iteration") = -1, "model_at(step, iteration=-1) -> KrigingModel\n"
      "\n"
      "The Kriging model EGO built at an iteration of a step (-1: the last), rebuilt from the trace bit\n"
      "for bit. InputError when the step is out of range or its solver built no model.")
      .def(
          "slice",
          [](const Trace& t, int step, int iteration, std::pair<int, int> dims, int resolution, bool truth, bool zoom) {
            render::SliceSpec s;
            s.step = step;
            s.iteration = iteration;
            s.dim_x = dims.first;
            s.dim_y = dims.second;
            s.resolution = resolution;
            s.with_truth = truth;
            s.zoom = zoom;
            render::SliceGrids g;
            {
              py::gil_scoped_release release;
              g = render::compute_slice(t, s);
            }
            return slice_dict(g);
          },
          py::arg("step"), py::arg("iteration") = -1, py::arg("dims") = std::make_pair(0, 1), py::arg("resolution") = 128,
          py::arg("truth") = true, py::arg("zoom") = false,
          "slice(step, iteration=-1, dims=(0, 1), resolution=128, truth=True, zoom=False) -> dict\n"
      "\n"
      "Grids of the Kriging model of an EGO iteration over two coordinates of u_h, the others held at\n"
      "u_h*: 'xs' and 'ys' (the axes), 'mean', 'sd', 'truth' (the true cost, for built-in problems) and\n"
      "'ei', each an array of shape (resolution, resolution) with rows along ys; also the design 'points'\n"
      "and their values, 'u_best', 'x_next' and 'y_min'. The same numbers as `egompc render\n"
      "--export-grids`. zoom=True: over the step's samples rather than the whole box (render --zoom).\n"
      "InputError for a step, iteration or dims out of range, or a resolution outside 2 to 512.")
      .def(
          "render",
          [](const Trace& t, int step, int iteration, const std::string& layout, int width, int height,
             std::pair<int, int> dims, int resolution, bool zoom) {
            render::Image img;
            {
              py::gil_scoped_release release;
              img = frame_of(t, step, iteration, layout, width, height, dims, resolution, zoom);
            }
            py::array_t<std::uint8_t> rgb({img.height, img.width, 3});
            auto r = rgb.mutable_unchecked<3>();
            for (int y = 0; y < img.height; ++y)
              for (int x = 0; x < img.width; ++x)
                for (int c = 0; c < 3; ++c) r(y, x, c) = img.pixel(x, y)[c];
            return rgb;
          },
          py::arg("step") = 0, py::arg("iteration") = -1, py::arg("layout") = "dashboard", py::arg("width") = 1280,
          py::arg("height") = 720, py::arg("dims") = std::make_pair(0, 1), py::arg("resolution") = 128,
          py::arg("zoom") = false, "render(step=0, iteration=-1, layout='dashboard', width=1280, height=720, dims=(0, 1), resolution=128, zoom=False) -> Frame\n"
      "\n"
      "A frame of the stock views, as `egompc render` draws it: an (height, width, 3) uint8 array (a\n"
      "numpy array that Jupyter shows as a picture). layout: a layout's name ('dashboard', 'surrogate',\n"
      "'map', 'matrix', ...) or a layout file. InputError for a size outside 64 to 8192, a step out of\n"
      "range, or an unknown layout.")
      .def(
          "render_png",
          [](const Trace& t, const std::string& filename, int step, int iteration, const std::string& layout, int width,
             int height, std::pair<int, int> dims, int resolution, bool zoom) {
            py::gil_scoped_release release;
            render::write_png(frame_of(t, step, iteration, layout, width, height, dims, resolution, zoom), filename);
          },
          py::arg("filename"), py::arg("step") = 0, py::arg("iteration") = -1, py::arg("layout") = "dashboard",
          py::arg("width") = 1280, py::arg("height") = 720, py::arg("dims") = std::make_pair(0, 1),
          py::arg("resolution") = 128, py::arg("zoom") = false,
          "render_png(filename, step=0, iteration=-1, layout='dashboard', width=1280, height=720, dims=(0, 1), resolution=128, zoom=False)\n"
      "\n"
      "The same frame written to a PNG file (the version in a tEXt chunk), under a temporary name\n"
      "renamed into place. InputError as render(), and when filename is a folder, a device or a FIFO.");

  m.def("load_trace", &load_trace, py::arg("filename"), py::call_guard<py::gil_scoped_release>(),
        "load_trace(filename) -> Trace\n\nReads a trace written by `egompc run`, Trace.save or Trace.to_json (formats 1 to 3), with every\n"
        "size checked. Raises InputError naming the file, the line and the field for a malformed trace, and for a\n"
        "file that is not a regular file (a FIFO, /dev/zero).");

  // -------------------------------------------------------------- scenes and the closed loop
  py::class_<Scene>(m, "Scene", "A built-in problem, as in scenes/*.json")
      .def_readonly("name", &Scene::name, "str: the scene's name")
      .def_readonly("seed", &Scene::seed, "int: its seed")
      .def("to_dict", [](const Scene& s) { return from_json_value(to_json(s)); },
           "to_dict() -> dict\n\nThe scene as a scene file holds it, every default filled in (scene_from_dict reads it back).");
  m.def("load_scene", &load_scene, py::arg("filename"),
        "load_scene(filename) -> Scene\n\nReads and checks a scene file (scenes/*.json). Raises InputError naming the file and the JSON\n"
        "path of the first bad field, with the nearest valid key for a typo.");
  m.def(
      "scene_from_dict", [](const py::dict& d) { return scene_from_json(to_json_value(d, "")); }, py::arg("scene"),
      "scene_from_dict(scene) -> Scene\n\nA scene from a dict with a scene file's keys, checked as a file is: InputError names the\n"
      "path of the first bad field, and a misspelt key the nearest valid one.");

  auto hooks_with_interrupt = [] {
    SimulateHooks h;
    h.on_step = [](const Trace&) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    };
    return h;
  };
  m.def(
      "run",
      [hooks_with_interrupt](Scene scene, const std::optional<std::uint64_t>& seed, const py::object& solver) {
        if (seed) scene.seed = *seed;
        if (!solver.is_none()) scene.solver = solver_spec_from_json(to_json_value(solver, "solver"), "solver");
        scene.validate();
        Rng rng(scene.seed);
        py::gil_scoped_release release;
        return simulate(scene, rng, hooks_with_interrupt());
      },
      py::arg("scene"), py::arg("seed") = py::none(), py::arg("solver") = py::none(),
      "run(scene, seed=None, solver=None) -> Trace\n"
      "\n"
      "Runs a scene's closed loop, as `egompc run` does. seed overrides the scene's; solver is a dict like\n"
      "a scene's solver block, e.g. {'type': 'ego', 'mode': 'ml'} or {'type': 'mppi'}. Ctrl-C interrupts\n"
      "it (KeyboardInterrupt). InputError for a bad solver block.");

  m.def(
      "simulate",
      [hooks_with_interrupt](const py::object& model, const py::object& cost, const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, const Eigen::VectorXd& start, int h, double delta,
                             const py::object& goal, double goal_tolerance, const py::object& zones,
                             const py::object& solver, int max_steps, int substeps, bool warm_start, std::uint64_t seed,
                             const std::string& name) {
        Problem p;
        p.name = name;
        p.model = model_of(model);
        p.controls = Box(lower, upper);
        p.controls.validate("lower, upper");
        // Sizes checked before a fixed-capacity state or control vector is made of them.
        const std::string who = "model \"" + p.model->name() + "\"";
        if (p.controls.dim() != p.model->control_dim())
          throw InputError("lower, upper", "expected " + std::to_string(p.model->control_dim()) + " control bounds for " +
                                               who + ", got " + std::to_string(p.controls.dim()));
        if (start.size() != p.model->state_dim())
          throw InputError("start", "expected " + std::to_string(p.model->state_dim()) + " state values for " + who +
                                        ", got " + std::to_string(start.size()));
        p.start = start;
        p.horizon.h = h;
        p.horizon.delta = delta;
        p.horizon.substeps = substeps;
        if (!zones.is_none()) {
          const Json zs = to_json_value(zones, "zones");
          if (!zs.is_array()) throw InputError("zones", "expected a list of zones, got " + describe_json(zs));
          for (std::size_t i = 0; i < zs.size(); ++i)
            p.zones.push_back(zone_from_json(zs[i], "zones[" + std::to_string(i) + "]"));
        }
        if (!goal.is_none()) {
          p.stop.goal = checked_vector(goal, "goal", false, 2, "numbers (x, y)");
          p.stop.goal_tolerance = goal_tolerance;
        }
        if (cost.is_none()) {
          if (!p.stop.goal) throw InputError("cost", "without a cost of your own, give a goal for the stock GoalCost");
          CostWeights w;
          w.zone = 1e4;
          p.cost = std::make_shared<GoalCost>(*p.stop.goal, w, p.zones, p.controls.dim(), false);
        } else {
          p.cost = std::make_shared<PythonCost>(cost);
        }
        const SolverSpec spec =
            solver.is_none() ? SolverSpec{} : solver_spec_from_json(to_json_value(solver, "solver"), "solver");
        p.solver = make_solver(spec);
        p.warm_start = warm_start || spec.warm_start;
        p.stop.max_steps = max_steps;
        Rng rng(seed);
        py::gil_scoped_release release;
        return simulate(p, rng, hooks_with_interrupt(), seed);
      },
      py::arg("model"), py::arg("cost") = py::none(), py::kw_only(), py::arg("lower"), py::arg("upper"),
      py::arg("start"), py::arg("h") = 2, py::arg("delta") = 0.5, py::arg("goal") = py::none(),
      py::arg("goal_tolerance") = 1.0, py::arg("zones") = py::none(), py::arg("solver") = py::none(),
      py::arg("max_steps") = 200, py::arg("substeps") = 1, py::arg("warm_start") = false, py::arg("seed") = 1,
      py::arg("name") = "python_problem",
      "simulate(model, cost=None, *, lower, upper, start, h=2, delta=0.5, goal=None, goal_tolerance=1.0, zones=None, solver=None, max_steps=200, substeps=1, warm_start=False, seed=1, name='python_problem') -> Trace\n"
      "\n"
      "The closed loop for a model of your own, or a built-in model's name ('unicycle').\n"
      "model: an object with name(), states() and controls() (names, or (name, unit) pairs; 1 to 32\n"
      "   each), optionally planar() ((x, y, heading) state indices; heading -1 for none), and\n"
      "   derivative(x, u) returning dx/dt, or step(x, u, dt) returning the next state (a discrete model).\n"
      "cost: an object with name(), term_names() and evaluate(p) returning one value per term, where p\n"
      "   has states (h + 1, n), controls (h, m), positions (h + 1, 2), time, delta and h; or None, with\n"
      "   a goal, for the stock cost of eq. 16/17 (zone weight 1e4).\n"
      "lower, upper: the control bounds (m each); start: the initial state (n values); h, delta: the\n"
      "   horizon's steps and step (s); goal: (x, y) to stop near, within goal_tolerance (m); zones: a\n"
      "   list of zone dicts as in a scene file; solver: a dict like a scene's solver block.\n"
      "Every call of derivative, step and evaluate is checked: a result of the wrong length or type, or\n"
      "not finite, raises InputError naming the callback, what it should return and what it returned.\n"
      "An exception raised by your code propagates as it is.");
}
