// Level lines of a gridded function, as polylines: marching squares (a saddle resolved by the
// cell's mean), its segments joined through the grid edges they share. Drawn joined, a line has
// no overlapping ends at its joints (translucent lines showed a bead at each one), and
// simplified to what a pixel can show it needs fewer triangles.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace egompc::render {

struct ContourLine {
  std::vector<Eigen::Vector2d> points;  // in data coordinates (x, y)
  bool closed = false;                  // a loop: the last point joins the first
};

// The lines where values(r, c), at (xs[c], ys[r]), crosses `level`. Each point is where the line
// crosses a grid edge, interpolated linearly; a line ends where it leaves the grid, and at a
// cell with a value that is not finite (no crossing can be placed in it).
std::vector<ContourLine> contour_lines(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, const Eigen::MatrixXd& values,
                                       double level);

// Drops the points of `pts` (pixels) that lie within `tolerance` of the line through the ones
// kept (Douglas and Peucker, 1973). The first and last points stay; a closed line keeps its first
// point and the one farthest from it.
std::vector<Eigen::Vector2d> simplify_polyline(const std::vector<Eigen::Vector2d>& pts, bool closed, double tolerance);

}  // namespace egompc::render
