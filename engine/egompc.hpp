// Public header: everything a program built on the engine needs, in one include,
// `#include <engine/egompc.hpp>` (the package puts include/egompc on the path). The public headers are:
//   engine/mpc/model.hpp     Model, DiscreteModel, Unicycle, rk4_step   (your own dynamics)
//   engine/mpc/cost.hpp      Cost, Prediction, GoalCost, zone_hit       (your own cost)
//   engine/mpc/zones.hpp     Zone: boxes, disks, polygons, clearance
//   engine/mpc/problem.hpp   Problem, StopRule                          (a closed loop, as objects)
//   engine/mpc/simulate.hpp  simulate(Problem or Scene)
//   engine/mpc/yardstick.hpp compute_yardstick, fly_controls     (the best known whole run)
//   engine/mpc/trace.hpp     Trace, save_trace, load_trace
//   engine/mpc/scene.hpp     Scene, load_scene, make_problem            (the JSON scenes)
//   engine/opt/ego.hpp       ego_minimize, EgoOptions, EgoSolver, Solver
//   engine/opt/baseline_solvers.hpp  MPPI, CEM, gradient NMPC, Subplex on the same budget
//   engine/gp/kriging.hpp    fit_kriging, predict                        (Kriging on its own)
//   engine/io/rng.hpp        Rng
// The other headers are the engine's own and may change between releases.
#pragma once

#include "engine/gp/expected_improvement.hpp"
#include "engine/gp/kriging.hpp"
#include "engine/io/error.hpp"
#include "engine/io/rng.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/mpc/model.hpp"
#include "engine/mpc/problem.hpp"
#include "engine/mpc/scene.hpp"
#include "engine/mpc/simulate.hpp"
#include "engine/mpc/trace.hpp"
#include "engine/mpc/yardstick.hpp"
#include "engine/mpc/zones.hpp"
#include "engine/opt/baseline_solvers.hpp"
#include "engine/opt/ego.hpp"
