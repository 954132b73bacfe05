// A user's own model and cost through simulate(): the Problem interface, its checks, and the
// trace it produces.
#include "engine/mpc/problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "engine/io/error.hpp"
#include "engine/io/rng.hpp"
#include "engine/mpc/simulate.hpp"
#include "engine/mpc/trace.hpp"

#include "tests/support/point_mass.hpp"

using namespace egompc::engine;

namespace {

using egompc::test::PointMass;

// The same plant as a discrete model (explicit Euler), to check that advance() is used.
class EulerPointMass : public DiscreteModel {
public:
  std::string name() const override { return "euler_point_mass"; }
  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  std::vector<Variable> states() const override { return PointMass().states(); }
  std::vector<Variable> controls() const override { return PointMass().controls(); }
  PlanarIndices planar() const override { return {2, 3, -1}; }
  void step(const StateVector& x, const ControlVector& u, double dt, StateVector& next) const override {
    next.resize(4);
    next << x[0] + dt * u[0], x[1] + dt * u[1], x[2] + dt * x[0], x[3] + dt * x[1];
  }
};

// Distance of the final predicted position to a target, and control effort.
class TargetCost : public Cost {
public:
  std::string name() const override { return "target"; }
  std::vector<std::string> term_names() const override { return {"miss", "effort"}; }
  void evaluate(const Prediction& p, CostTerms& out) const override {
    double effort = 0.0;
    for (int k = 0; k < p.h; ++k) effort += 0.1 * p.control(k).squaredNorm();
    out.values = {(p.position(p.h) - Eigen::Vector2d(4.0, 3.0)).squaredNorm(), effort};
  }
};

Problem point_mass_problem() {
  Problem p;
  p.name = "point_mass_to_target";
  p.model = std::make_shared<PointMass>();
  p.cost = std::make_shared<TargetCost>();
  p.controls = Box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  p.horizon.h = 2;
  p.horizon.delta = 0.5;
  p.solver = std::make_shared<EgoSolver>(paper_ego_options());
  p.start = StateVector::Zero(4);
  p.stop.max_steps = 12;
  p.stop.goal = Eigen::Vector2d(4.0, 3.0);
  p.stop.goal_tolerance = 0.3;
  return p;
}

}  // namespace

TEST(Problem, AUserModelAndCostRunClosedLoopAndTheTraceNamesTheirVariables) {
  const Problem p = point_mass_problem();
  Rng rng(7);
  const Trace t = simulate(p, rng, {}, 7);
  ASSERT_FALSE(t.steps.empty());
  EXPECT_EQ(t.info.model, "point_mass");
  EXPECT_EQ(t.info.cost, "target");
  EXPECT_FALSE(t.info.builtin);
  ASSERT_EQ(t.info.states.size(), 4u);
  EXPECT_EQ(t.info.states[2].name, "px");
  EXPECT_EQ(t.info.controls[1].unit, "m/s^2");
  EXPECT_EQ(t.info.planar.x, 2);
  EXPECT_EQ(t.info.planar.heading, -1);
  EXPECT_EQ(t.info.cost_terms, (std::vector<std::string>{"miss", "effort"}));
  EXPECT_EQ(t.scene.model.type, "point_mass");
  EXPECT_EQ(t.scene.seed, 7u);
  // The closed loop moves the mass towards the target: the last position is closer than the start.
  const Eigen::Vector2d last(t.final_state[2], t.final_state[3]);
  EXPECT_LT((last - Eigen::Vector2d(4, 3)).norm(), 5.0 * 0.5);
  // Each step's terms add up to its predicted cost, and every step has h + 1 predicted states.
  for (const auto& st : t.steps) {
    ASSERT_EQ(st.cost_terms.values.size(), 2u);
    EXPECT_NEAR(st.cost_terms.total(), st.cost, 1e-9 * (1.0 + std::abs(st.cost)));
    EXPECT_EQ(st.predicted.size(), 3u);
  }
}

TEST(Problem, AUserTraceRoundTripsThroughJsonAndIsDeterministic) {
  const Problem p = point_mass_problem();
  Rng r1(3), r2(3);
  const Trace a = simulate(p, r1, {}, 3), b = simulate(p, r2, {}, 3);
  const std::string ja = to_json(a).dump(), jb = to_json(b).dump();
  EXPECT_EQ(ja, jb);
  const Trace back = trace_from_json(Json::parse(ja));
  EXPECT_EQ(to_json(back).dump(), ja);
  EXPECT_EQ(back.info.states[3].name, "py");
  // A user's model cannot be rebuilt from its trace: asked to, the scene says so by name.
  try {
    (void)back.scene.make_model();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "model.type");
    EXPECT_NE(std::string(e.what()).find("point_mass"), std::string::npos);
  }
}

TEST(Problem, ADiscreteModelUsesItsOwnStep) {
  Problem p = point_mass_problem();
  p.model = std::make_shared<EulerPointMass>();
  p.horizon.substeps = 4;  // ignored by a discrete model
  Rng rng(1);
  const Trace t = simulate(p, rng);
  ASSERT_GE(t.steps.size(), 1u);
  // One path entry per step, and the first applied step is explicit Euler from rest.
  EXPECT_EQ(t.path.size(), t.steps.size() + 1);
  const auto& u = t.steps[0].control;
  EXPECT_DOUBLE_EQ(t.path[1][0], 0.5 * u[0]);
  EXPECT_DOUBLE_EQ(t.path[1][2], 0.0);
}

namespace {
class NanModel : public PointMass {
public:
  std::string name() const override { return "nan_model"; }
  void derivative(const StateVector&, const ControlVector&, StateVector& dx) const override {
    dx = StateVector::Constant(4, std::numeric_limits<double>::quiet_NaN());
  }
};
class BadPlanar : public PointMass {
public:
  PlanarIndices planar() const override { return {2, 7, -1}; }
};
class NanCost : public TargetCost {
public:
  void evaluate(const Prediction& p, CostTerms& out) const override {
    TargetCost::evaluate(p, out);
    if (p.control(0)[0] > 0.5) out.values[0] = std::numeric_limits<double>::infinity();
  }
};
class ShortCost : public TargetCost {
public:
  void evaluate(const Prediction& p, CostTerms& out) const override {
    TargetCost::evaluate(p, out);
    out.values.pop_back();
  }
};

std::string error_of(const Problem& p) {
  try {
    Rng rng(1);
    (void)simulate(p, rng);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Problem, BadUserModelsAndCostsAreOneClearErrorBeforeOrDuringTheLoop) {
  Problem p = point_mass_problem();
  p.model = std::make_shared<NanModel>();
  EXPECT_NE(error_of(p).find("model \"nan_model\""), std::string::npos) << error_of(p);
  EXPECT_NE(error_of(p).find("non-finite"), std::string::npos);

  p = point_mass_problem();
  p.model = std::make_shared<BadPlanar>();
  EXPECT_NE(error_of(p).find("planar() position indices"), std::string::npos) << error_of(p);

  p = point_mass_problem();
  p.controls = Box(Eigen::VectorXd::Constant(3, -1), Eigen::VectorXd::Constant(3, 1));
  EXPECT_NE(error_of(p).find("controls: the model \"point_mass\" has 2 control input(s), the bounds have 3"),
            std::string::npos)
      << error_of(p);

  p = point_mass_problem();
  p.start = StateVector::Zero(3);
  EXPECT_NE(error_of(p).find("start: expected 4 state values"), std::string::npos) << error_of(p);

  p = point_mass_problem();
  p.cost = std::make_shared<ShortCost>();
  EXPECT_NE(error_of(p).find("returned 1 term values for 2 term names"), std::string::npos) << error_of(p);

  p = point_mass_problem();
  p.cost = std::make_shared<NanCost>();
  const std::string e = error_of(p);
  EXPECT_NE(e.find("cost \"target\" with model \"point_mass\" returned inf at step 0"), std::string::npos) << e;

  p = point_mass_problem();
  p.horizon.h = 11;  // m*h = 22 > kMaxDecisionDim
  EXPECT_NE(error_of(p).find("at most 20"), std::string::npos) << error_of(p);

  p = point_mass_problem();
  p.solver.reset();
  EXPECT_NE(error_of(p).find("solver: is required"), std::string::npos) << error_of(p);
}

TEST(Problem, AModelOfThirtyTwoStatesRunsAndThirtyThreeIsRefused) {
  class Chain : public Model {
  public:
    explicit Chain(int n) : n_(n) {}
    std::string name() const override { return "chain"; }
    int state_dim() const override { return n_; }
    int control_dim() const override { return 1; }
    std::vector<Variable> states() const override {
      std::vector<Variable> v;
      for (int i = 0; i < n_; ++i) {
        std::string name(1, 's');  // (not "s" + to_string: GCC 12 warns falsely, PR 105651)
        name += std::to_string(i);
        v.push_back({name, ""});
      }
      return v;
    }
    std::vector<Variable> controls() const override { return {{"u", ""}}; }
    PlanarIndices planar() const override { return {0, 1, -1}; }
    void derivative(const StateVector& x, const ControlVector& u, StateVector& dx) const override {
      dx.resize(n_);
      dx[0] = u[0];
      for (int i = 1; i < n_; ++i) dx[i] = x[i - 1] - x[i];
    }

  private:
    int n_;
  };
  class Origin : public Cost {
  public:
    std::string name() const override { return "origin"; }
    std::vector<std::string> term_names() const override { return {"distance"}; }
    void evaluate(const Prediction& p, CostTerms& out) const override {
      out.values = {(p.position(p.h) - Eigen::Vector2d(1, 1)).squaredNorm()};
    }
  };
  Problem p = point_mass_problem();
  p.model = std::make_shared<Chain>(kMaxStateDim);
  p.cost = std::make_shared<Origin>();
  p.controls = Box::cube(1, -1, 1);
  p.start = StateVector::Zero(kMaxStateDim);
  p.stop = {};
  p.stop.max_steps = 2;
  Rng rng(1);
  const Trace t = simulate(p, rng);
  EXPECT_EQ(t.steps.size(), 2u);
  EXPECT_EQ(t.steps[0].state.size(), kMaxStateDim);
  p.model = std::make_shared<Chain>(kMaxStateDim + 1);
  EXPECT_NE(error_of(p).find("state_dim() must be in [1, 32], got 33"), std::string::npos) << error_of(p);
}

TEST(Problem, AScenesProblemGivesTheSameTraceAsTheScene) {
  // make_problem + simulate(Problem) is the scene's own loop: same states, controls and costs.
  Scene s = default_scene();
  s.stop.max_steps = 5;
  Rng r1(s.seed), r2(s.seed);
  const Trace a = simulate(s, r1);
  const Trace b = simulate(make_problem(s), r2, {}, s.seed);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].u_h, b.steps[k].u_h);
    EXPECT_EQ(a.steps[k].cost, b.steps[k].cost);
    EXPECT_EQ(a.steps[k].cost_terms.values, b.steps[k].cost_terms.values);
  }
  EXPECT_EQ(a.summary.closed_loop_cost, b.summary.closed_loop_cost);
  EXPECT_TRUE(a.info.builtin);
  EXPECT_FALSE(b.info.builtin);
}

// A user's model that returns the wrong number of values, at its first call or any later one, is
// one error naming the model, the callback, what it returned and what was expected: never a run
// that goes on with memory past the state (issue: a 2-state model returning 3 values ran to the goal).
TEST(Problem, EveryCallOfAUsersModelIsCheckedForItsSize) {
  struct Case {
    const char* what;
    int returned;   // values the callback returns
    int from_call;  // the first call that returns them (0: the first)
    bool discrete;
    const char* expected;
  };
  const Case cases[] = {
      {"derivative() one short", 3, 0, false, "model \"bad_size\": derivative() returned 3 state values, expected 4"},
      {"derivative() one long", 5, 0, false, "derivative() returned 5 state values, expected 4"},
      {"derivative() empty", 0, 0, false, "derivative() returned 0 state values, expected 4"},
      {"derivative() short later in the loop", 3, 40, false, "derivative() returned 3 state values, expected 4"},
      {"step() one short", 3, 0, true, "model \"bad_size\": step() returned 3 state values, expected 4"},
      {"step() long later in the loop", 6, 25, true, "step() returned 6 state values, expected 4"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    auto calls = std::make_shared<int>(0);
    auto size_now = [c, calls] { return (*calls)++ >= c.from_call ? c.returned : 4; };
    std::shared_ptr<const Model> m;
    if (c.discrete) {
      class Bad : public DiscreteModel {
      public:
        explicit Bad(std::function<int()> n) : n_(std::move(n)) {}
        std::string name() const override { return "bad_size"; }
        int state_dim() const override { return 4; }
        int control_dim() const override { return 2; }
        std::vector<Variable> states() const override { return PointMass().states(); }
        std::vector<Variable> controls() const override { return PointMass().controls(); }
        PlanarIndices planar() const override { return {2, 3, -1}; }
        void step(const StateVector& x, const ControlVector&, double, StateVector& next) const override {
          next = StateVector::Constant(n_(), x.size() > 0 ? x[0] : 0.0);
        }
        std::function<int()> n_;
      };
      m = std::make_shared<Bad>(size_now);
    } else {
      class Bad : public Model {
      public:
        explicit Bad(std::function<int()> n) : n_(std::move(n)) {}
        std::string name() const override { return "bad_size"; }
        int state_dim() const override { return 4; }
        int control_dim() const override { return 2; }
        std::vector<Variable> states() const override { return PointMass().states(); }
        std::vector<Variable> controls() const override { return PointMass().controls(); }
        PlanarIndices planar() const override { return {2, 3, -1}; }
        void derivative(const StateVector&, const ControlVector& u, StateVector& dx) const override {
          dx = StateVector::Constant(n_(), 0.1 * u[0]);
        }
        std::function<int()> n_;
      };
      m = std::make_shared<Bad>(size_now);
    }
    Problem p = point_mass_problem();
    p.model = m;
    const std::string e = error_of(p);
    EXPECT_NE(e.find(c.expected), std::string::npos) << e;
    EXPECT_GE(*calls, c.from_call) << "the loop ran up to the bad call";
  }
}
