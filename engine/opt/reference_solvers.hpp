// Reference solvers for judging quality, not for real time: what the exact optimum of each
// NMPC step would give. A dense grid over the box (d <= 3), polished by a derivative-free local
// search, and multi-start local search for larger d (Subplex, from Debian's NLopt, which
// copes with the discontinuous zone penalty).
#pragma once

#include "engine/opt/ego.hpp"

namespace egompc::engine {

struct ReferenceOptions {
  int grid_points = 0;             // per dimension; 0: 2001 (d = 1), 201 (d = 2), 41 (d = 3)
  int starts = 10;                 // multi-start: Latin-hypercube starting points (plus warm starts)
  int evaluations_per_start = 2000;
  int screen_points = 20000;       // multi-start: uniform draws screened (with piecewise-constant plans and the
                                   // warm start) before the local searches start from the best `starts`
  double xtol_rel = 1e-10;         // local search stops when steps shrink below this (relative)

  void validate(const std::string& path = "reference") const;
};
Json to_json(const ReferenceOptions&);
// Keys present override `base`; checked by the scene's validate() (the grid's size needs d).
ReferenceOptions reference_options_from_json(const Json&, const std::string& path = "reference",
                                             const ReferenceOptions& base = {});
// The options' one field list (engine/io/options.hpp).
const OptionFields<ReferenceOptions>& reference_option_fields();

// Grid, then a local polish from the best grid point. d must be <= 3.
SolveResult grid_minimize(const Objective& f, const Box& box, const ReferenceOptions& o, const WarmStart& warm = {});
// Local searches from the `starts` best of a screen (warm-start points, piecewise-constant plans,
// `screen_points` uniform draws and `starts` Latin-hypercube points); best kept.
SolveResult multistart_minimize(const Objective& f, const Box& box, const ReferenceOptions& o, Rng& rng,
                                const WarmStart& warm = {});

// Grid for d <= 3, multi-start above: "the exact optimum of each step".
class ReferenceSolver : public Solver {
public:
  enum class Kind { Auto, Grid, Multistart };
  ReferenceSolver(ReferenceOptions o, Kind kind) : options_(o), kind_(kind) { options_.validate(); }
  std::string name() const override;
  int evaluations_for(int d) const override;
  SolveResult minimize(const Objective& f, const Box& box, Rng& rng, const WarmStart& warm) const override;

private:
  ReferenceOptions options_;
  Kind kind_;
};

}  // namespace egompc::engine
