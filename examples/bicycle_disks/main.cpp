// A kinematic bicycle (acceleration and steering) through a field of disks to a goal, by EGO-NMPC,
// rendered to a video with the stock views. Usage: bicycle_disks [OUT.mp4]
#include <cmath>
#include <cstdio>
#include <egompc/egompc.hpp>
#include <egompc/render/export.hpp>

using namespace egompc::engine;

// State [x, y, psi, v] (m, m, rad, m/s); controls [a, steer] (m/s^2, rad); wheelbase L (m).
//   x' = v cos(psi), y' = v sin(psi), psi' = v tan(steer) / L, v' = a
class KinematicBicycle : public Model {
public:
  explicit KinematicBicycle(double wheelbase) : L_(wheelbase) {}
  std::string name() const override { return "kinematic_bicycle"; }
  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  std::vector<Variable> states() const override { return {{"x", "m"}, {"y", "m"}, {"psi", "rad"}, {"v", "m/s"}}; }
  std::vector<Variable> controls() const override { return {{"a", "m/s²"}, {"steer", "rad"}}; }
  PlanarIndices planar() const override { return {0, 1, 2}; }
  void derivative(const StateVector& s, const ControlVector& u, StateVector& ds) const override {
    ds.resize(4);
    ds << s[3] * std::cos(s[2]), s[3] * std::sin(s[2]), s[3] * std::tan(u[1]) / L_, u[0];
  }

private:
  double L_;
};

int main(int argc, char** argv) {
  const std::string video = argc > 1 ? argv[1] : "bicycle_disks.mp4";
  std::vector<Zone> disks;
  for (const auto& [cx, cy, r] : {std::array{8.0, 5.0, 2.0}, {14.0, 12.0, 2.5}, {20.0, 6.0, 2.0}, {7.0, 14.0, 1.5}}) {
    Zone z;
    z.shape = Zone::Shape::Disk;
    z.center = {cx, cy};
    z.radius = r;
    disks.push_back(z);
  }
  const Eigen::Vector2d goal(24, 16);
  CostWeights w;
  w.control = Eigen::Vector2d(0.1, 1.0);
  w.zone = 1e4;         // a zone must dominate the squared distance (~800 at the start)
  w.zone_margin = 0.3;  // m
  Problem p;
  p.name = "bicycle_disks";
  p.model = std::make_shared<KinematicBicycle>(2.5);
  p.cost = std::make_shared<GoalCost>(goal, w, disks, 2, /*check_substeps=*/true);
  p.controls = Box(Eigen::Vector2d(-2.0, -0.5), Eigen::Vector2d(2.0, 0.5));
  p.horizon.h = 3;  // 1.5 s ahead, m*h = 6
  p.horizon.delta = 0.5;
  p.horizon.substeps = 4;
  p.horizon.check_substeps = true;
  p.zones = disks;
  p.solver = std::make_shared<EgoSolver>(ml_ego_options());
  p.warm_start = true;
  StateVector start(4);
  start << 0.0, 0.0, 0.6, 2.0;
  p.start = start;
  p.stop.goal = goal;
  p.stop.goal_tolerance = 1.5;
  p.stop.max_steps = 80;
  Rng rng(1);
  const Trace trace = simulate(p, rng, {}, 1);
  save_trace(trace, "bicycle_disks_trace.jsonl");
  egompc::render::write_video(trace, video);
  std::printf("%s after %d steps, closest approach to a disk %.3f m; wrote %s\n", to_string(trace.summary.status).c_str(),
              trace.summary.steps, trace.summary.min_clearance, video.c_str());
  return trace.summary.status == RunStatus::GoalReached ? 0 : 1;
}
