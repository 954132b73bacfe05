// The decision space tied to the map: a point of a slice is a whole plan u_h, and a plan is a
// predicted trajectory on the map. Given what a drawn frame shows where (FrameHits), these
// functions read a mouse position as a plan and draw the link over the frame: the window's hover.
// No GL here; the numbers are tested directly.
#pragma once

#include <optional>
#include <vector>

#include "render/frame.hpp"
#include "render/views.hpp"

namespace egompc::render {

// The plan under a frame pixel on a slice panel: the slices' u_h* with the panel's coordinates
// (one for a 1-D slice) set from the pixel. None off every slice panel or without u_h*.
std::optional<Eigen::VectorXd> decision_at(const FrameHits&, float fx, float fy);

// The plan whose predicted path passes nearest a frame pixel on the map panel, within max_px
// pixels of one of its segments; -1 if none. Ties go to the plan evaluated last (drawn on top).
// applied_only: only the applied plan (kind 2) counts, as on the map view.
int plan_near(const std::vector<PlanPath>&, const AxisMap& map, float fx, float fy, float max_px = 8.0f,
              bool applied_only = false);

// What the mouse points at: a plan, its predicted path and its true cost (NaN for a user's
// cost), and which plan of the step it is (-1 for a point of a slice that was not evaluated).
struct Hover {
  Eigen::VectorXd u;
  std::vector<Eigen::Vector2d> path;
  double cost = 0.0;
  int plan = -1;
};
// A slice panel first, then the plans the map draws (all of them in the plans view, the applied
// one in the map view); none elsewhere.
std::optional<Hover> hover_at(const engine::Trace&, const FrameHits&, const std::vector<PlanPath>& plans, float fx, float fy);

// Over a frame drawn at `origin` with `scale` screen pixels per frame pixel: the hovered plan's
// path on the map, and its coordinates marked on every slice panel (a cross on a 2-D slice, a
// vertical line on a 1-D one).
void draw_hover(ImDrawList&, const FrameHits&, const Hover&, ImVec2 origin, float scale);

}  // namespace egompc::render
