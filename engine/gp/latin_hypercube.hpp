// Latin hypercube designs (McKay et al. 1979), EGO's initial design (Algorithm 1, step 1):
// n points in a box with exactly one point in each of the n equal strata of every coordinate.
#pragma once

#include <Eigen/Dense>

#include "engine/opt/box.hpp"
#include "engine/io/rng.hpp"

namespace egompc::engine {

// n x d, one point a row. Each point sits at a uniform position inside its stratum.
Eigen::MatrixXd latin_hypercube(int n, const Box& box, Rng& rng);

// Best of `candidates` random Latin hypercubes by the maximin criterion (largest smallest
// pairwise distance, measured in the box scaled to [-1,1]^d). candidates = 1 is latin_hypercube.
Eigen::MatrixXd maximin_latin_hypercube(int n, const Box& box, int candidates, Rng& rng);

// Smallest pairwise distance between the rows of X in the box's scaled units.
double min_pairwise_distance(const Eigen::MatrixXd& X, const Box& box);

}  // namespace egompc::engine
