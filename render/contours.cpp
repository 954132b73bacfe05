#include "render/contours.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace egompc::render {

std::vector<ContourLine> contour_lines(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, const Eigen::MatrixXd& v,
                                       double level) {
  std::vector<ContourLine> lines;
  const Eigen::Index nx = xs.size(), ny = ys.size();
  if (nx < 2 || ny < 2 || v.rows() != ny || v.cols() != nx) return lines;
  // Grid edges, each a possible point of a line: horizontal ones, (r, c) to (r, c + 1), then
  // vertical ones, (r, c) to (r + 1, c). A segment of a cell joins two of its edges; an edge is
  // in two cells, so it has at most two segments: links[2 k] and links[2 k + 1].
  const Eigen::Index n_horizontal = ny * (nx - 1);
  auto horizontal = [&](Eigen::Index r, Eigen::Index c) { return r * (nx - 1) + c; };
  auto vertical = [&](Eigen::Index r, Eigen::Index c) { return n_horizontal + r * nx + c; };
  const Eigen::Index n_edges = n_horizontal + (ny - 1) * nx;
  std::vector<Eigen::Index> links(static_cast<std::size_t>(2 * n_edges), -1);
  std::vector<Eigen::Index> touched;  // edges with a segment, in the order the cells met them
  auto link = [&](Eigen::Index p, Eigen::Index q) {
    for (const auto& [from, to] : {std::pair{p, q}, std::pair{q, p}}) {
      Eigen::Index* slot = &links[static_cast<std::size_t>(2 * from)];
      if (slot[0] < 0) {
        slot[0] = to;
        touched.push_back(from);
      } else {
        slot[1] = to;
      }
    }
  };
  const double L = level;
  for (Eigen::Index r = 0; r + 1 < ny; ++r) {
    for (Eigen::Index c = 0; c + 1 < nx; ++c) {
      const double a = v(r, c), b = v(r, c + 1), d = v(r + 1, c), e = v(r + 1, c + 1);  // a b / d e (row r at bottom)
      // A cell with a value that is not finite has no place to interpolate a crossing in.
      if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(d) || !std::isfinite(e)) continue;
      const int idx = (a > L) | ((b > L) << 1) | ((e > L) << 2) | ((d > L) << 3);
      if (idx == 0 || idx == 15) continue;
      const Eigen::Index bottom = horizontal(r, c), top = horizontal(r + 1, c), left = vertical(r, c), right = vertical(r, c + 1);
      const bool centre_high = 0.25 * (a + b + d + e) > L;
      switch (idx) {
        case 1: case 14: link(left, bottom); break;
        case 2: case 13: link(bottom, right); break;
        case 3: case 12: link(left, right); break;
        case 4: case 11: link(right, top); break;
        case 6: case 9: link(bottom, top); break;
        case 7: case 8: link(left, top); break;
        case 5:
          if (centre_high) link(left, top), link(bottom, right);
          else link(left, bottom), link(right, top);
          break;
        case 10:
          if (centre_high) link(left, bottom), link(right, top);
          else link(left, top), link(bottom, right);
          break;
        default: break;
      }
    }
  }
  // Where a line crosses edge k, interpolated between the edge's two grid values.
  auto point = [&](Eigen::Index k) -> Eigen::Vector2d {
    if (k < n_horizontal) {
      const Eigen::Index r = k / (nx - 1), c = k % (nx - 1);
      const double t = (L - v(r, c)) / (v(r, c + 1) - v(r, c));
      return {xs[c] + t * (xs[c + 1] - xs[c]), ys[r]};
    }
    const Eigen::Index r = (k - n_horizontal) / nx, c = (k - n_horizontal) % nx;
    const double t = (L - v(r, c)) / (v(r + 1, c) - v(r, c));
    return {xs[c], ys[r] + t * (ys[r + 1] - ys[r])};
  };
  std::vector<char> visited(static_cast<std::size_t>(n_edges), 0);
  auto walk = [&](Eigen::Index start, bool closed) {
    ContourLine line;
    line.closed = closed;
    Eigen::Index k = start;
    while (k >= 0 && !visited[static_cast<std::size_t>(k)]) {
      visited[static_cast<std::size_t>(k)] = 1;
      line.points.push_back(point(k));
      const Eigen::Index* slot = &links[static_cast<std::size_t>(2 * k)];
      k = slot[0] >= 0 && !visited[static_cast<std::size_t>(slot[0])] ? slot[0] : slot[1];
    }
    lines.push_back(std::move(line));
  };
  // Lines with ends first (an edge with one segment: the grid's border, or a cell left out), then loops.
  for (const Eigen::Index k : touched)
    if (!visited[static_cast<std::size_t>(k)] && links[static_cast<std::size_t>(2 * k + 1)] < 0) walk(k, false);
  for (const Eigen::Index k : touched)
    if (!visited[static_cast<std::size_t>(k)]) walk(k, true);
  return lines;
}

namespace {
double distance_to_line(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Douglas-Peucker on pts[first..last], both kept; marks the kept points in `keep`.
void simplify_span(const std::vector<Eigen::Vector2d>& pts, std::size_t first, std::size_t last, double tolerance,
                   std::vector<char>& keep) {
  std::vector<std::pair<std::size_t, std::size_t>> spans{{first, last}};
  while (!spans.empty()) {
    const auto [i, j] = spans.back();
    spans.pop_back();
    double worst = -1.0;
    std::size_t at = i;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double dist = distance_to_line(pts[k], pts[i], pts[j]);
      if (dist > worst) worst = dist, at = k;
    }
    if (worst > tolerance) {
      keep[at] = 1;
      spans.push_back({i, at});
      spans.push_back({at, j});
    }
  }
}
}  // namespace

std::vector<Eigen::Vector2d> simplify_polyline(const std::vector<Eigen::Vector2d>& pts, bool closed, double tolerance) {
  if (pts.size() < 3) return pts;
  std::vector<char> keep(pts.size(), 0);
  keep.front() = 1;
  if (closed) {
    std::size_t far = 0;
    for (std::size_t k = 1; k < pts.size(); ++k)
      if ((pts[k] - pts[0]).squaredNorm() > (pts[far] - pts[0]).squaredNorm()) far = k;
    keep[far] = 1;
    // The two arcs: first to farthest, and farthest round to the first again.
    std::vector<Eigen::Vector2d> ring(pts.begin() + static_cast<std::ptrdiff_t>(far), pts.end());
    ring.push_back(pts.front());
    std::vector<char> keep_ring(ring.size(), 0);
    if (far > 0) simplify_span(pts, 0, far, tolerance, keep);
    simplify_span(ring, 0, ring.size() - 1, tolerance, keep_ring);
    for (std::size_t k = 1; k + 1 < ring.size(); ++k)
      if (keep_ring[k]) keep[far + k] = 1;
  } else {
    keep.back() = 1;
    simplify_span(pts, 0, pts.size() - 1, tolerance, keep);
  }
  std::vector<Eigen::Vector2d> out;
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (keep[k]) out.push_back(pts[k]);
  return out;
}

}  // namespace egompc::render
