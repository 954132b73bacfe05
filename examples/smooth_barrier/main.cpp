// Your own cost on the built-in unicycle: the paper's indicator penalty of eq. 17 replaced by a
// smooth barrier, w exp(-clearance / s), and both closed loops of the Fig. 8 scene drawn in
// one figure. Usage: smooth_barrier [SCENE.json] [OUT.png]
#include <cmath>
#include <cstdio>
#include <egompc/egompc.hpp>
#include <egompc/render/gl_context.hpp>
#include <egompc/render/renderer.hpp>
#include <egompc/render/figure_views.hpp>

using namespace egompc::engine;

class SmoothBarrierCost : public Cost {
public:
  SmoothBarrierCost(Eigen::Vector2d goal, std::vector<Zone> zones, double weight, double scale)
      : goal_(goal), zones_(std::move(zones)), w_(weight), s_(scale) {}
  std::string name() const override { return "smooth_barrier"; }
  std::vector<std::string> term_names() const override { return {"distance", "control", "barrier"}; }
  void evaluate(const Prediction& p, CostTerms& out) const override {
    double distance = 0, control = 0, barrier = 0;
    for (int k = 0; k < p.h; ++k) {
      const Eigen::Vector2d q = p.position(k + 1);
      distance += (q - goal_).squaredNorm();
      control += p.control(k).squaredNorm();
      barrier += w_ * std::exp(-std::max(clearance(zones_, q), -s_) / s_);  // grows smoothly towards a zone
    }
    out.values = {distance, control, barrier};
  }

private:
  Eigen::Vector2d goal_;
  std::vector<Zone> zones_;
  double w_, s_;
};

int main(int argc, char** argv) {
  const std::string scene_file = argc > 1 ? argv[1] : std::string(EGOMPC_SCENES_DIR) + "/fig8.json";
  const std::string out = argc > 2 ? argv[2] : "smooth_barrier.png";
  const Scene scene = load_scene(scene_file);
  Problem stock = make_problem(scene);  // the scene's own problem: GoalCost with eq. 17
  Problem smooth = stock;
  smooth.cost = std::make_shared<SmoothBarrierCost>(scene.goal, scene.zones, 200.0, 0.5);
  Rng r1(scene.seed), r2(scene.seed);
  const Trace a = simulate(stock, r1, {}, scene.seed);
  const Trace b = simulate(smooth, r2, {}, scene.seed);
  std::printf("stock cost (eq. 17):  %s after %d steps, min clearance %.3f m\n", to_string(a.summary.status).c_str(),
              a.summary.steps, a.summary.min_clearance);
  std::printf("smooth barrier:       %s after %d steps, min clearance %.3f m\n", to_string(b.summary.status).c_str(),
              b.summary.steps, b.summary.min_clearance);
  auto context = egompc::render::create_offscreen_context("auto");
  egompc::render::Renderer renderer(*context);
  const egompc::render::Image img = renderer.render(900, 800, [&](ImDrawList& dl) {
    egompc::render::draw_trajectories(renderer, dl, {0, 0, 900, 800}, {&a, &b},
                                      {"indicator penalty (eq. 17)", "smooth barrier (ours)"},
                                      "Fig. 8 scene: two costs, one solver");
  });
  egompc::render::write_png(img, out);
  std::printf("wrote %s\n", out.c_str());
  return a.summary.status == RunStatus::GoalReached && b.summary.status == RunStatus::GoalReached ? 0 : 1;
}
