#include "render/linking.hpp"

#include <cmath>
#include <limits>

#include "engine/mpc/cost.hpp"

namespace egompc::render {

using namespace egompc::engine;

std::optional<Eigen::VectorXd> decision_at(const FrameHits& hits, float fx, float fy) {
  if (hits.u_best.size() == 0) return std::nullopt;
  for (const SliceRegion& s : hits.slices) {
    if (!s.axes.contains(fx, fy)) continue;
    const Eigen::Vector2d p = s.axes.data(fx, fy);
    Eigen::VectorXd u = hits.u_best;
    if (s.dim_x < 0 || s.dim_x >= u.size() || s.dim_y >= u.size()) return std::nullopt;
    u[s.dim_x] = p.x();
    if (s.dim_y >= 0) u[s.dim_y] = p.y();
    return u;
  }
  return std::nullopt;
}

int plan_near(const std::vector<PlanPath>& plans, const AxisMap& map, float fx, float fy, float max_px, bool applied_only) {
  if (!map.contains(fx, fy)) return -1;
  const Eigen::Vector2d m(fx, fy);
  int best = -1;
  double best_d = max_px;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (applied_only && plans[i].kind != 2) continue;
    const auto& pts = plans[i].points;
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {  // distance to each segment, in pixels
      const ImVec2 a0 = map.px(pts[k].x(), pts[k].y()), b0 = map.px(pts[k + 1].x(), pts[k + 1].y());
      const Eigen::Vector2d a(a0.x, a0.y), b(b0.x, b0.y), ab = b - a;
      const double len2 = ab.squaredNorm();
      const double s = len2 > 0 ? std::clamp((m - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double dist = (a + s * ab - m).norm();
      if (dist <= best_d) best_d = dist, best = static_cast<int>(i);
    }
  }
  return best;
}

std::optional<Hover> hover_at(const Trace& t, const FrameHits& hits, const std::vector<PlanPath>& plans, float fx, float fy) {
  Hover h;
  if (const auto u = decision_at(hits, fx, fy)) {
    h.u = *u;
    h.path = predicted_path(t, hits.step, h.u);
  } else if (hits.map) {
    h.plan = plan_near(plans, *hits.map, fx, fy, 8.0f, /*applied_only=*/!hits.map_shows_plans);  // the map view draws only it
    if (h.plan < 0) return std::nullopt;
    const PlanPath& p = plans[static_cast<std::size_t>(h.plan)];
    h.u = p.u;
    h.path = p.points;
  } else {
    return std::nullopt;
  }
  h.cost = std::numeric_limits<double>::quiet_NaN();
  if (t.info.builtin && hits.step >= 0 && hits.step < static_cast<int>(t.steps.size())) {
    const Scene& s = t.scene;
    const auto model = s.make_model();
    const StateVector x0 = t.steps[static_cast<std::size_t>(hits.step)].state;
    h.cost = HorizonCost(*model, x0, s.goal, s.horizon, s.cost, s.zones)(h.u);
  }
  return h;
}

void draw_hover(ImDrawList& dl, const FrameHits& hits, const Hover& h, ImVec2 origin, float scale) {
  auto screen = [&](ImVec2 p) { return ImVec2(origin.x + p.x * scale, origin.y + p.y * scale); };
  const ImU32 dark = rgba(20, 20, 20, 230), bright = rgba(255, 140, 0, 255);
  if (hits.map && h.path.size() > 1) {
    std::vector<ImVec2> pts;
    for (const auto& q : h.path) pts.push_back(screen(hits.map->px(q.x(), q.y())));
    dl.PushClipRect(screen({hits.map->area.x, hits.map->area.y}), screen({hits.map->area.right(), hits.map->area.bottom()}), true);
    dl.AddPolyline(pts.data(), static_cast<int>(pts.size()), dark, 0, 5.0f);  // an outline, so it shows on any colour
    dl.AddPolyline(pts.data(), static_cast<int>(pts.size()), bright, 0, 2.5f);
    for (const auto& p : pts) dl.AddCircleFilled(p, 3.0f, bright);
    dl.PopClipRect();
  }
  for (const SliceRegion& s : hits.slices) {
    if (s.dim_x < 0 || s.dim_x >= h.u.size() || s.dim_y >= h.u.size()) continue;
    const AxisMap& a = s.axes;
    dl.PushClipRect(screen({a.area.x, a.area.y}), screen({a.area.right(), a.area.bottom()}), true);
    if (s.dim_y < 0) {
      const float x = screen(a.px(h.u[s.dim_x], a.y0)).x;
      dl.AddLine({x, screen({0, a.area.y}).y}, {x, screen({0, a.area.bottom()}).y}, dark, 3.0f);
      dl.AddLine({x, screen({0, a.area.y}).y}, {x, screen({0, a.area.bottom()}).y}, bright, 1.5f);
    } else {
      const ImVec2 c = screen(a.px(h.u[s.dim_x], h.u[s.dim_y]));
      dl.AddCircle(c, 7.0f, dark, 0, 3.5f);
      dl.AddCircle(c, 7.0f, bright, 0, 2.0f);
      dl.AddLine({c.x - 11, c.y}, {c.x + 11, c.y}, bright, 1.5f);
      dl.AddLine({c.x, c.y - 11}, {c.x, c.y + 11}, bright, 1.5f);
    }
    dl.PopClipRect();
  }
}

}  // namespace egompc::render
