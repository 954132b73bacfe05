#include "render/frame.hpp"

#include <algorithm>

namespace egompc::render {

using engine::Trace;

SliceSpec frame_slice_spec(const Trace& t, const Layout& L, const FrameSpec& f) {
  SliceSpec spec;
  spec.step = std::clamp(f.step, 0, std::max(0, static_cast<int>(t.steps.size()) - 1));
  spec.iteration = f.iteration;
  spec.dim_x = f.dim_x;
  spec.dim_y = f.dim_y;
  spec.resolution = f.resolution;
  spec.partial_samples = f.partial_samples;
  spec.zoom = f.zoom;
  spec.threads = f.slice_threads;
  spec.with_truth = t.info.builtin && (L.needs_truth() || t.scene.decision_dim() == 1);  // 1-D: the truth is the point of the plot
  return spec;
}

std::optional<SliceRanges> sequence_colour_ranges(const Trace& t, const Layout& L, const std::vector<FrameSpec>& frames) {
  if (!L.needs_slices() || t.steps.empty() || frames.empty()) return std::nullopt;
  SliceRanges all;
  for (const FrameSpec& f : frames) widen(all, slice_ranges(compute_slice(t, frame_slice_spec(t, L, f))));
  return all;
}

Image render_frame(Renderer& r, const Layout& L, const Trace& t, const FrameSpec& f, int width, int height,
                   std::vector<SliceGrids>* grids_out, FrameHits* hits) {
  const int nsteps = static_cast<int>(t.steps.size());
  const int step = std::clamp(f.step, 0, std::max(0, nsteps - 1));
  // One set of grids per frame, shared by every slice panel.
  SliceGrids grids;
  const bool slices = L.needs_slices() && nsteps > 0;
  if (slices) {
    grids = compute_slice(t, frame_slice_spec(t, L, f));
    if (grids_out) grids_out->push_back(grids);
  }
  // The slice matrix: a quarter of the resolution per pair (d = 7: 21 pairs of 32 x 32).
  SliceMatrix matrix;
  if (L.needs_matrix() && nsteps > 0) {
    matrix = compute_slice_matrix(t, step, f.iteration, std::max(8, f.resolution / 4), t.info.builtin, f.partial_samples,
                                  f.slice_threads, f.zoom);
    if (grids_out) {
      grids_out->insert(grids_out->end(), matrix.diagonal.begin(), matrix.diagonal.end());
      grids_out->insert(grids_out->end(), matrix.pairs.begin(), matrix.pairs.end());
    }
    if (!slices && !matrix.diagonal.empty()) grids = matrix.diagonal.front();  // for the header
  }
  const float header = kHeaderHeight;
  // The slices' marks keyed once for the frame, in a strip under the header (every slice panel
  // of a frame draws the same marks of the same grids), with where the slices hold the rest.
  std::vector<Plot::LegendEntry> key;
  std::string key_note;
  if (slices && grids.has_model && grids.dim_y >= 0) {
    key = slice_marks(grids);
    key_note = slice_holds(t, grids);
  }
  const float key_h = key.empty() ? 0.0f : key_strip_height(r, key, key_note, static_cast<float>(width));
  if (hits) {
    *hits = FrameHits{};
    hits->step = step;
    if (nsteps > 0) hits->u_best = t.steps[static_cast<std::size_t>(step)].u_h;
  }
  AxisMap* map_out = hits ? &hits->map.emplace() : nullptr;
  std::vector<SliceRegion>* regions = hits ? &hits->slices : nullptr;
  bool drew_map = false;
  Image frame = r.render(width, height, [&](ImDrawList& dl) {
    ImFont* title = r.font(FontRole::Title);
    std::string h = (t.scene.name.empty() ? std::string("run") : t.scene.name) + "   step " + std::to_string(step) + " of " +
                    std::to_string(nsteps) + ",  t = " + format_value("%.2f s", nsteps ? t.steps[static_cast<std::size_t>(step)].time : 0.0);
    if ((slices || !matrix.diagonal.empty()) && grids.has_model)
      h += "   EGO iteration " + std::to_string(grids.iteration + 1) + " of " + std::to_string(grids.iterations) +
           "  (n = " + std::to_string(grids.points.rows()) + ")";
    h += "   solver " + (t.scene.solver.kind() == engine::SolverKind::Ego ? "EGO, " + t.scene.solver.mode + " mode" : t.scene.solver.type);
    dl.AddRectFilled({0, 0}, {static_cast<float>(width), header}, rgba(242, 244, 248));
    dl.AddLine({0, header}, {static_cast<float>(width), header}, rgba(200, 200, 210));
    dl.AddText(title, title->FontSize, {12, 7}, rgba(20, 20, 30), h.c_str());
    if (key_h > 0) {
      draw_key_strip(r, dl, {0, header, static_cast<float>(width), key_h}, key, key_note);
      dl.AddLine({0, header + key_h}, {static_cast<float>(width), header + key_h}, rgba(225, 225, 232));
    }
    for (const Panel& p : L.panels) {
      Rect rect = panel_rect(p, width, height);
      if (key_h > 0) {  // the panels share what is left under the key strip
        const float avail = static_cast<float>(height) - header;
        rect.y = header + key_h + (rect.y - header) * (avail - key_h) / avail;
        rect.h *= (avail - key_h) / avail;
      }
      // The first map or plans panel is the one the window links to the slices.
      switch (p.view) {
        case View::Map:
        case View::Plans:
          if (!drew_map && hits) hits->map_shows_plans = p.view == View::Plans;
          draw_map(r, dl, rect, t, step, p.view == View::Plans, drew_map ? nullptr : map_out);
          drew_map = true;
          break;
        case View::Controls: draw_controls(r, dl, rect, t, step); break;
        case View::Convergence: draw_convergence(r, dl, rect, t, step, grids.iteration); break;
        case View::Hyper: draw_hyperparameters(r, dl, rect, t, step, slices ? grids.iteration : f.iteration); break;
        case View::Slice:
          if (slices)
            draw_slice(r, dl, rect, t, grids, p.layer, f.colormap, f.ei_scale, regions, f.colour_ranges ? &*f.colour_ranges : nullptr);
          break;
        case View::Matrix:
          if (!matrix.diagonal.empty()) draw_slice_matrix(r, dl, rect, t, matrix, p.layer, f.colormap, f.ei_scale, regions);
          break;
      }
    }
  });
  if (hits && !drew_map) hits->map.reset();
  return frame;
}

}  // namespace egompc::render
