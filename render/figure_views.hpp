// The figure views: what a paper's figures show beyond one run's dashboard. Drawn on any Canvas
// (a frame, or PDF and SVG through Cairo).
#pragma once

#include <string>
#include <vector>

#include "engine/mpc/trace.hpp"
#include "render/canvas.hpp"
#include "render/plot.hpp"
#include "render/renderer.hpp"

namespace egompc::render {

// Several runs on one map (Fig. 2, 4, 6, 7): each trace's flown path with its label, every
// distinct goal, the shared start and the zones of the first trace. Colours from the Okabe-Ito
// palette. With `series` (one entry per trace), trace i takes the colour of series[i] and
// `labels` name the series (a sweep's runs grouped by solver, say).
void draw_trajectories(Renderer&, Canvas, Rect, const std::vector<const engine::Trace*>&,
                       const std::vector<std::string>& labels, const std::string& title,
                       const std::vector<int>& series = {});

}  // namespace egompc::render
