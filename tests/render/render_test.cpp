#include <gtest/gtest.h>
#include <stb_image.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <sched.h>
#include <unistd.h>

#include "engine/gp/expected_improvement.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/mpc/simulate.hpp"
#include "engine/opt/ego.hpp"
#include "render/canvas.hpp"
#include "render/contours.hpp"
#include "render/image.hpp"
#include "render/linking.hpp"
#include "render/map_parts.hpp"
#include "render/plot.hpp"
#include "render/slices.hpp"
#include "render/frame.hpp"
#include "render/views.hpp"

#include "tests/support/point_mass.hpp"

using namespace egompc::engine;
using namespace egompc::render;

namespace {

const Trace& fig8_trace() {
  static const Trace t = [] {
    Scene s = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / "fig8.json").string());
    s.stop.max_steps = 8;
    Rng rng(s.seed);
    return simulate(s, rng);
  }();
  return t;
}

GlContext& context() {
  static std::unique_ptr<GlContext> c = create_offscreen_context("auto");
  return *c;
}

// Where the map view of a frame put its plot, as the frame recorded it while drawing.
std::optional<AxisMap> map_axes(Renderer& r, const Trace& t, int w, int h, int step = 0) {
  FrameHits hits;
  FrameSpec f;
  f.step = step;
  (void)render_frame(r, layout_by_name_or_file("map"), t, f, w, h, nullptr, &hits);
  return hits.map;
}

// The pixel where the map view puts a world point, from the view's own transform.
ImVec2 map_pixel(Renderer& r, const Trace& t, int w, int h, double x, double y) {
  return map_axes(r, t, w, h)->px(x, y);
}

const std::uint8_t* at(const Image& img, ImVec2 p) {
  return img.pixel(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
}

}  // namespace

TEST(Render, MapFrameHasTheRequestedSizeAndPutsWorldPointsOnTheirPixels) {
  Renderer r(context());
  const Trace& t = fig8_trace();
  const int w = 900, h = 700;
  const Image img = render_frame(r, layout_by_name_or_file("map"), t, {}, w, h);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  ASSERT_EQ(img.rgba.size(), static_cast<std::size_t>(w) * h * 4);
  // The transform a click on the map uses is the inverse of the one that drew it.
  const auto m = map_axes(r, t, w, h);
  ASSERT_TRUE(m.has_value());
  const ImVec2 q = m->px(12.5, 7.25);
  EXPECT_NEAR(m->data(q.x, q.y).x(), 12.5, 1e-4);
  EXPECT_NEAR(m->data(q.x, q.y).y(), 7.25, 1e-4);
  EXPECT_FALSE(m->contains(2.0f, 2.0f)) << "the frame's corner is outside the plot area";
  // The goal marker's colour at the goal's pixel.
  const std::uint8_t* goal = at(img, map_pixel(r, t, w, h, t.scene.goal.x(), t.scene.goal.y()));
  EXPECT_NEAR(goal[0], 250, 12);
  EXPECT_NEAR(goal[1], 190, 12);
  EXPECT_NEAR(goal[2], 20, 12);
  // The zone's fill inside the zone [7, 10] x [12, 16]: green over white.
  const std::uint8_t* zone = at(img, map_pixel(r, t, w, h, 9.3, 15.3));
  EXPECT_GT(zone[1], zone[0] + 15);
  EXPECT_GT(zone[1], zone[2] + 10);
  // The background far from everything: white or a light grid line.
  const std::uint8_t* bg = at(img, map_pixel(r, t, w, h, 21.3, 6.3));
  EXPECT_GE(bg[0], 215);
  EXPECT_NEAR(bg[0], bg[1], 4);
  EXPECT_NEAR(bg[1], bg[2], 4);
}

TEST(Render, HeatmapOfAKnownFunctionHasItsMinimumWhereItShouldBe) {
  Renderer r(context());
  const int n = 96;
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0), ys = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  Eigen::MatrixXd v(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) v(i, j) = std::hypot(xs[j] - 0.3, ys[i] + 0.4);  // a cone: its minimum is sharp
  const Rect rect{0, 0, 600, 600};
  Rect area;
  const Image img = r.render(600, 600, [&](ImDrawList& dl) {
    Plot p(r, dl, rect);
    p.set_range(-1, 1, -1, 1);
    p.heatmap(xs, ys, v, v.minCoeff(), v.maxCoeff(), viridis());
    area = p.area();
  });
  // viridis starts at (68, 1, 84): find the darkest pixel of the plot area.
  int bx = 0, by = 0, best = 1 << 30;
  for (int y = static_cast<int>(area.y) + 2; y < static_cast<int>(area.bottom()) - 2; ++y)
    for (int x = static_cast<int>(area.x) + 2; x < static_cast<int>(area.right()) - 2; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      const int score = std::abs(p[0] - 68) + p[1] + std::abs(p[2] - 84);
      if (score < best) best = score, bx = x, by = y;
    }
  const double dx = -1.0 + 2.0 * (bx - area.x) / area.w, dy = 1.0 - 2.0 * (by - area.y) / area.h;
  EXPECT_NEAR(dx, 0.3, 0.05);
  EXPECT_NEAR(dy, -0.4, 0.05);
}

TEST(Render, TheSameTraceRendersToIdenticalPngBytesTwice) {
  Renderer r(context());
  const Trace& t = fig8_trace();
  FrameSpec f;
  f.step = 3;
  const auto a = encode_png(render_frame(r, layout_by_name_or_file("dashboard"), t, f, 1280, 720));
  const auto b = encode_png(render_frame(r, layout_by_name_or_file("dashboard"), t, f, 1280, 720));
  EXPECT_EQ(a, b);
  f.step = 4;
  EXPECT_NE(a, encode_png(render_frame(r, layout_by_name_or_file("dashboard"), t, f, 1280, 720)));
}

TEST(Render, TheDriversRowOrderAndOursGiveTheSamePixels) {
  Renderer r(context());
  const Trace& t = fig8_trace();
  FrameSpec f;
  f.step = 3;
  const Image by_driver = render_frame(r, layout_by_name_or_file("dashboard"), t, f, 1280, 720);
  // Mesa offers GL_MESA_pack_invert on every driver; the comparison below is only worth
  // something if the driver's path was the one taken.
  if (r.context().renderer().find("llvmpipe") != std::string::npos) {
    EXPECT_TRUE(gl_has_pack_invert());
  }
  r.set_driver_flip(false);
  const Image by_us = render_frame(r, layout_by_name_or_file("dashboard"), t, f, 1280, 720);
  ASSERT_EQ(by_driver.width, by_us.width);
  ASSERT_EQ(by_driver.height, by_us.height);
  EXPECT_TRUE(by_driver.rgba == by_us.rgba);
  // And top row first in both: the header band is at the top.
  const std::uint8_t* top = by_us.pixel(640, 2);
  const std::uint8_t* bottom = by_us.pixel(640, 717);
  EXPECT_EQ(top[0], 242);
  EXPECT_EQ(top[1], 244);
  EXPECT_EQ(top[2], 248);
  EXPECT_FALSE(bottom[0] == 242 && bottom[1] == 244 && bottom[2] == 248);
}

TEST(Render, ColormapsRoundEachChannelAsLroundDoes) {
  for (const char* name : {"viridis", "magma", "diverging"}) {
    const Colormap& c = colormap_by_name(name);
    for (int i = 0; i <= 200000; ++i) {
      const double t = i / 200000.0;
      // The reference: the same interpolation, rounded by the C library.
      double u = t * static_cast<double>(c.stops.size() - 1);
      const auto k = std::min(static_cast<std::size_t>(u), c.stops.size() - 2);
      const float w = static_cast<float>(u - static_cast<double>(k));
      int rgb[3];
      for (int j = 0; j < 3; ++j) rgb[j] = static_cast<int>(std::lround(c.stops[k][j] + w * (c.stops[k + 1][j] - c.stops[k][j])));
      ASSERT_EQ(c.at(t), rgba(rgb[0], rgb[1], rgb[2])) << name << " at " << t;
    }
  }
}

TEST(Render, OsmesaAndEglGiveTheSamePictureWithinASmallTolerance) {
  std::string why;
  if (!offscreen_backend_available("osmesa", &why)) GTEST_SKIP() << "OSMesa unavailable: " << why;
  if (!offscreen_backend_available("egl", &why)) GTEST_SKIP() << "EGL unavailable: " << why;
  auto a_ctx = create_offscreen_context("osmesa");
  auto b_ctx = create_offscreen_context("egl");
  FrameSpec f;
  f.step = 2;
  Image a, b;
  {
    Renderer ra(*a_ctx);
    a = render_frame(ra, layout_by_name_or_file("dashboard"), fig8_trace(), f, 1280, 720);
  }
  {
    Renderer rb(*b_ctx);
    b = render_frame(rb, layout_by_name_or_file("dashboard"), fig8_trace(), f, 1280, 720);
  }
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  double sum = 0;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    const int d = std::abs(a.rgba[i] - b.rgba[i]);
    sum += d;
    differing += d > 8;
  }
  EXPECT_LT(sum / a.rgba.size(), 0.5);
  EXPECT_LT(static_cast<double>(differing) / a.rgba.size(), 0.005);
}

TEST(Render, SlicesCarryTheTrustRegionEachIterationSearchedIn) {
  // ml mode searches within a trust region: the slice reports it (the views draw it dashed)
  // and it holds the point the criterion picked; paper mode searches the whole box.
  Scene s = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / "fig8.json").string());
  s.stop.max_steps = 2;
  s.solver.mode = "ml";
  s.solver.ego = ego_preset("ml");
  Rng rng(3);
  const Trace ml = simulate(s, rng);
  const Box box = s.decision_box();
  int points = 0;
  for (int k = 0; k < 10; ++k) {
    SliceSpec spec;
    spec.iteration = k;
    spec.resolution = 8;
    spec.with_truth = false;
    const SliceGrids g = compute_slice(ml, spec);
    ASSERT_EQ(g.search_lo.size(), box.dim()) << k;
    const Eigen::ArrayXd width = (g.search_hi - g.search_lo).array();
    EXPECT_TRUE((width > 0.0).all() && (width <= 0.25 * (box.hi - box.lo).array() + 1e-12).all()) << k;
    if (ml.steps[0].solve.iterations[static_cast<std::size_t>(k)].skipped) {
      EXPECT_EQ(g.x_next.size(), 0) << "a skipped point (a duplicate) is not drawn, " << k;
      continue;
    }
    ASSERT_GT(g.x_next.size(), 0) << k;
    EXPECT_TRUE(((g.x_next - g.search_lo).array() >= 0.0).all() && ((g.search_hi - g.x_next).array() >= 0.0).all()) << k;
    ++points;
  }
  EXPECT_GE(points, 5) << "most iterations evaluate their point";
  SliceSpec spec;
  spec.resolution = 8;
  EXPECT_EQ(compute_slice(fig8_trace(), spec).search_lo.size(), 0);
}

TEST(Render, AZoomedSliceSpansTheStepsSamplesForEveryIterationAndComputesTheSameCells) {
  // ml mode with a warm start and a design round the last plan: from step 1 the samples fill a
  // small part of the box, and the zoomed slice spans them (a tenth wider each side).
  Scene s = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / "fig8.json").string());
  s.stop.max_steps = 3;
  s.solver.mode = "ml";
  s.solver.ego = ego_preset("ml");
  s.solver.warm_start = true;
  s.solver.ego.warm_design_region = 0.25;
  Rng rng(2);
  const Trace t = simulate(s, rng);
  ASSERT_EQ(t.steps.size(), 3u);
  const Box box = s.decision_box();
  for (int step = 1; step < 3; ++step) {
    SliceSpec spec;
    spec.step = step;
    spec.resolution = 16;
    spec.with_truth = false;
    spec.dim_x = 0;
    spec.dim_y = 2;
    const SliceGrids whole = compute_slice(t, spec);
    spec.zoom = true;
    const SliceGrids g = compute_slice(t, spec);
    EXPECT_TRUE(g.zoomed && !whole.zoomed);
    const SolveResult& solve = t.steps[static_cast<std::size_t>(step)].solve;
    for (const auto& [c, xs] : {std::pair{0, g.xs}, std::pair{2, g.ys}}) {
      const auto [lo, hi] = slice_extent(t, step, c);
      EXPECT_EQ(xs[0], lo);
      EXPECT_EQ(xs[xs.size() - 1], hi);
      EXPECT_GE(lo, box.lo[c]);
      EXPECT_LE(hi, box.hi[c]);
      // Every point the step evaluated, u_h*, each chosen point and search region lie inside,
      // and the rule's pad: a tenth of that span each side, within the box.
      double pmin = std::min(solve.X.col(c).minCoeff(), g.u_best[c]), pmax = std::max(solve.X.col(c).maxCoeff(), g.u_best[c]);
      for (const EgoIteration& it : solve.iterations) {
        if (!it.skipped) pmin = std::min(pmin, it.x_next[c]), pmax = std::max(pmax, it.x_next[c]);
        if (it.search_lo.size()) pmin = std::min(pmin, it.search_lo[c]), pmax = std::max(pmax, it.search_hi[c]);
      }
      const double pad = std::max(0.1 * (pmax - pmin), 0.02 * (box.hi[c] - box.lo[c]));
      EXPECT_DOUBLE_EQ(lo, std::max(box.lo[c], pmin - pad)) << step << " " << c;
      EXPECT_DOUBLE_EQ(hi, std::min(box.hi[c], pmax + pad)) << step << " " << c;
      EXPECT_LT(hi - lo, 0.75 * (box.hi[c] - box.lo[c])) << "a warm design round the last plan is narrower than the box";
    }
    // The same model: a cell of the zoomed grid is the step model's prediction at that point.
    Eigen::MatrixXd q(1, box.dim());
    q.row(0) = g.u_best.transpose();
    q(0, 0) = g.xs[5];
    q(0, 2) = g.ys[7];
    Eigen::VectorXd mean, var;
    predict(ego_model_at(t.steps[static_cast<std::size_t>(step)].solve, g.iteration, box, s.solver.ego.kriging), q, mean, var);
    EXPECT_EQ(g.mean(7, 5), mean[0]);
    // One extent for the step: its first iteration's slice has the last one's axes.
    spec.iteration = 0;
    const SliceGrids first = compute_slice(t, spec);
    EXPECT_EQ(first.xs, g.xs);
    EXPECT_EQ(first.ys, g.ys);
    EXPECT_LT(first.points.rows(), g.points.rows());
  }
  // Paper mode's design spans the box: the zoom takes nearly all of it.
  const Trace& paper = fig8_trace();
  for (int c = 0; c < box.dim(); ++c) {
    const auto [lo, hi] = slice_extent(paper, 0, c);
    EXPECT_GT(hi - lo, 0.9 * (box.hi[c] - box.lo[c])) << c;
  }
  EXPECT_THROW(slice_extent(t, 3, 0), InputError);
  EXPECT_THROW(slice_extent(t, 1, box.dim()), InputError);
  EXPECT_THROW(slice_extent(t, 1, -1), InputError);
  // The matrix zooms every slice, each coordinate to the same extent in every pair.
  const SliceMatrix m = compute_slice_matrix(t, 1, -1, 8, false, 0, 1, true);
  const auto [lo1, hi1] = slice_extent(t, 1, 1);
  EXPECT_EQ(m.diagonal[1].xs[0], lo1);
  EXPECT_EQ(m.pair(1, 0).ys[m.pair(1, 0).ys.size() - 1], hi1);
  EXPECT_EQ(m.pair(2, 1).xs[0], lo1);
}

TEST(Plot, AxesGetTwoTicksWhereOneWouldDoAndNeverALoopOnARangeBelowTheValuesResolution) {
  double step = 0;
  // 0.62 wide at a target of 2: a step of 0.5 gives one tick, so 0.2 and three.
  const std::vector<double> t = nice_ticks(-0.9, -0.28, 2, &step);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(step, 0.2, 1e-15);
  EXPECT_NEAR(t[0], -0.8, 1e-12);
  // Where the finer step would crowd the axis (more than target + 1 ticks), one tick stays.
  EXPECT_EQ(nice_ticks(-0.9, -0.28, 1, &step).size(), 1u);
  EXPECT_EQ(step, 0.5);
  // The usual cases are unchanged: [-1, 1] at 2 gives -1, 0, 1.
  EXPECT_EQ(nice_ticks(-1, 1, 2, &step), (std::vector<double>{-1, 0, 1}));
  // Neighbouring doubles, and values far beyond 2^53 steps: a few ticks at most, and no endless loop.
  EXPECT_LE(nice_ticks(1.0, std::nextafter(1.0, 2.0), 8, &step).size(), 2u);
  EXPECT_TRUE(nice_ticks(1e300, 1e300 * (1 + 1e-15), 3, &step).size() <= 4u);
}

TEST(Render, SlicesRebuildTheStepModelAndExportEveryCell) {
  const Trace& t = fig8_trace();
  SliceSpec spec;
  spec.step = 1;
  spec.resolution = 32;
  const SliceGrids g = compute_slice(t, spec);
  ASSERT_TRUE(g.has_model);
  EXPECT_EQ(g.mean.rows(), 32);
  EXPECT_EQ(g.mean.cols(), 32);
  EXPECT_TRUE(g.mean.allFinite() && g.sd.allFinite() && g.ei.allFinite() && g.truth.allFinite());
  EXPECT_GE(g.sd.minCoeff(), 0.0);
  EXPECT_GE(g.ei.minCoeff(), 0.0);
  // The true cost at u_h* (a grid point only by chance) is bounded below by the step's best value.
  EXPECT_GE(g.truth.minCoeff(), t.steps[1].cost - 1e-9 - 1e4);
  const std::string csv = slice_csv(g);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 32 * 32 + 1);
  EXPECT_EQ(csv.rfind("u0,u1,mean,sd,truth,ei\n", 0), 0u);
  spec.dim_y = 0;
  EXPECT_THROW(compute_slice(t, spec), InputError);
}

namespace {
using egompc::test::PointMass;

Trace point_mass_trace() {
  Problem p;
  p.name = "point_mass";
  p.model = std::make_shared<PointMass>();
  p.controls = Box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  p.cost = std::make_shared<GoalCost>(Eigen::Vector2d(6, 4), CostWeights{}, std::vector<Zone>{}, 2, false);
  p.horizon.h = 2;
  p.solver = std::make_shared<EgoSolver>(paper_ego_options());
  p.start = StateVector::Zero(4);
  p.stop.max_steps = 6;
  Rng rng(2);
  return simulate(p, rng, {}, 2);
}
}  // namespace

TEST(Render, AUsersTraceIsDrawnFromItsPlanarIndicesWithItsOwnLabels) {
  const Trace t = point_mass_trace();
  EXPECT_EQ(decision_label(t.info, 0), "ax₀");
  EXPECT_EQ(decision_label(t.info, 3), "ay₁");
  // The map's range covers the flown positions (state indices 2 and 3), not the velocities.
  double x0, x1, y0, y1;
  map_range(t, x0, x1, y0, y1);
  for (const auto& q : t.path) {
    EXPECT_GE(q[2], x0);
    EXPECT_LE(q[2], x1);
    EXPECT_GE(q[3], y0);
    EXPECT_LE(q[3], y1);
  }
  // The dashboard renders (no truth layer: the user's cost is not in the trace).
  Renderer r(context());
  std::vector<SliceGrids> grids;
  const Image img = render_frame(r, layout_by_name_or_file("dashboard"), t, {}, 640, 400, &grids);
  EXPECT_EQ(img.width, 640);
  ASSERT_FALSE(grids.empty());
  EXPECT_TRUE(grids[0].has_model);
  EXPECT_EQ(grids[0].truth.size(), 0);
  // The flown path is drawn where the position components put it: the last position's pixel is
  // the flown colour (blue), or the vehicle dot over it (near black).
  const auto m = map_axes(r, t, 640, 400);
  ASSERT_TRUE(m.has_value());
  FrameSpec last;
  last.step = static_cast<int>(t.steps.size()) - 1;
  const Image map = render_frame(r, layout_by_name_or_file("map"), t, last, 640, 400);
  const Eigen::VectorXd& q = t.path[2];
  const std::uint8_t* px = at(map, m->px(q[2], q[3]));
  EXPECT_LT(px[0], 80);
  EXPECT_GT(px[2], 150) << "expected the blue of the flown path (31, 94, 191)";
  if (const char* dir = std::getenv("EGOMPC_TEST_PICTURES")) write_png(img, std::string(dir) + "/point_mass.png");
}

TEST(Render, APngDecodesToTheSamePixelsItWasMadeFrom) {
  Renderer r(context());
  FrameSpec f;
  f.step = 2;
  const Image img = render_frame(r, layout_by_name_or_file("dashboard"), fig8_trace(), f, 640, 360);
  const auto png = encode_png(img);
  int w = 0, h = 0, n = 0;
  unsigned char* back = stbi_load_from_memory(png.data(), static_cast<int>(png.size()), &w, &h, &n, 4);
  ASSERT_NE(back, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, img.width);
  EXPECT_EQ(h, img.height);
  EXPECT_EQ(n, 4);
  EXPECT_TRUE(std::equal(img.rgba.begin(), img.rgba.end(), back)) << "PNG is lossless";
  stbi_image_free(back);
  EXPECT_EQ(encode_png(img), png) << "the same image, the same bytes";
  Image bad(4, 3);
  bad.rgba.resize(7);
  EXPECT_THROW(encode_png(bad), SystemError);
}

TEST(Render, PngFilesSayWhichVersionMadeThemInATextChunkWithAValidCrc) {
  Image img(4, 3);
  const auto png = encode_png(img);
  const std::string bytes(png.begin(), png.end());
  const auto at_text = bytes.find("tEXtSoftware");
  ASSERT_NE(at_text, std::string::npos);
  EXPECT_EQ(at_text, 8u + 25u + 4u) << "right after the IHDR chunk";
  EXPECT_NE(bytes.find(version_string()), std::string::npos);
  // Recompute the chunk's CRC with a bitwise CRC-32 and compare with the stored one.
  const std::size_t len = (static_cast<unsigned char>(bytes[33]) << 24) | (static_cast<unsigned char>(bytes[34]) << 16) |
                          (static_cast<unsigned char>(bytes[35]) << 8) | static_cast<unsigned char>(bytes[36]);
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 37; i < 37 + 4 + len; ++i) {
    c ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  c ^= 0xFFFFFFFFu;
  const std::size_t at_crc = 37 + 4 + len;
  const std::uint32_t stored = (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at_crc])) << 24) |
                               (static_cast<unsigned char>(bytes[at_crc + 1]) << 16) |
                               (static_cast<unsigned char>(bytes[at_crc + 2]) << 8) |
                               static_cast<unsigned char>(bytes[at_crc + 3]);
  EXPECT_EQ(stored, c);
}

TEST(Views, ThePlansViewRollsOutEveryEvaluatedPlanAndShadesMppiSamplesByWeight) {
  const Trace& t = fig8_trace();
  const int k = 3;
  const auto paths = plan_paths(t, k);
  const TraceStep& st = t.steps[k];
  ASSERT_EQ(static_cast<Eigen::Index>(paths.size()), st.solve.X.rows());
  int ei = 0, applied = 0, applied_ei = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    ASSERT_EQ(static_cast<int>(paths[i].points.size()), t.scene.horizon.h + 1);
    EXPECT_EQ(paths[i].cost, st.solve.y[static_cast<Eigen::Index>(i)]);
    ei += paths[i].kind == 1;
    if (paths[i].kind == 2) {  // the applied plan's path is the step's predicted states
      ++applied;
      applied_ei += st.solve.origin[i] >= 1;
      for (std::size_t j = 0; j < paths[i].points.size(); ++j) {
        EXPECT_NEAR(paths[i].points[j].x(), st.predicted[j][0], 1e-12);
        EXPECT_NEAR(paths[i].points[j].y(), st.predicted[j][1], 1e-12);
      }
    }
  }
  EXPECT_EQ(applied, 1);
  EXPECT_EQ(ei + applied_ei, static_cast<int>(std::count_if(st.solve.origin.begin(), st.solve.origin.end(),
                                                            [](int o) { return o >= 1; })))
      << "every EI point (the applied plan may be one of them)";
  // MPPI: weights over the largest, in [0, 1], the heaviest sample at 1.
  Scene s = t.scene;
  s.solver.type = "mppi";
  s.stop.max_steps = 4;
  Rng rng(1);
  const Trace m = simulate(s, rng);
  const auto mp = plan_paths(m, 2);
  ASSERT_EQ(static_cast<Eigen::Index>(mp.size()), m.steps[2].solve.X.rows());
  double heaviest = 0;
  for (const auto& p : mp) {
    EXPECT_GE(p.weight, 0.0);
    EXPECT_LE(p.weight, 1.0);
    heaviest = std::max(heaviest, p.weight);
  }
  EXPECT_EQ(heaviest, 1.0);
  // A user's model cannot be rolled out from the trace: no plans, and the view still draws.
  Trace user = t;
  user.info.builtin = false;
  EXPECT_TRUE(plan_paths(user, k).empty());
  Renderer r(context());
  FrameSpec f;
  f.step = k;
  const Image img = render_frame(r, layout_by_name_or_file("plans"), t, f, 640, 400);
  EXPECT_EQ(img.width, 640);
}

namespace {
std::string slurp_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
int count_of(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

TEST(Render, FiguresWriteAsVectorPagesWithRealTextLinesAndEmbeddedHeatmaps) {
  Renderer r(context());
  const int n = 16;
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0), ys = xs;
  Eigen::MatrixXd v(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) v(i, j) = xs[j] * xs[j] + ys[i];
  Rect area;
  auto draw = [&](Canvas c) {
    Plot p(r, c, {0, 0, 640, 480});
    p.set_title("Vector & test <1>");
    p.set_range(-1, 1, -1, 1);
    p.heatmap(xs, ys, v, v.minCoeff(), v.maxCoeff(), viridis());
    p.axes("x (m)", "y (m)");
    p.line({{-1, -1}, {0, 0.5}, {1, -0.5}}, rgba(0, 114, 178), 2.0f);
    area = p.area();
  };
  const auto dir = std::filesystem::temp_directory_path() / ("egompc_vector_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_vector((dir / "f.svg").string(), 640, 480, draw);
  write_vector((dir / "f.pdf").string(), 640, 480, draw);
  const std::string svg = slurp_file(dir / "f.svg");
  // Text as text (escaped), lines as lines, the heatmap as one embedded PNG over the plot area.
  EXPECT_NE(svg.find(">Vector &amp; test &lt;1&gt;</text>"), std::string::npos);
  EXPECT_NE(svg.find(">x (m)</text>"), std::string::npos);
  EXPECT_NE(svg.find("<polyline points=\""), std::string::npos);
  EXPECT_EQ(count_of(svg, "data:image/png;base64,"), 1);
  // Clipped to the plot area the raster frame has (the image itself reaches half a cell beyond).
  char where[128];
  std::snprintf(where, sizeof where, "<clipPath id=\"c0\"><rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\"", area.x, area.y, area.w, area.h);
  EXPECT_NE(svg.find(where), std::string::npos) << where;
  EXPECT_EQ(count_of(svg, "<g "), count_of(svg, "</g>"));
  EXPECT_NE(svg.find("width=\"480pt\" height=\"360pt\""), std::string::npos) << "a pixel is 0.75 pt";
  // PDF: the font embedded (text stays text), and one image.
  const std::string pdf = slurp_file(dir / "f.pdf");
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_NE(pdf.find("/FontFile2"), std::string::npos);
  EXPECT_NE(pdf.find("DejaVuSans"), std::string::npos);
  EXPECT_NE(pdf.find("/Subtype /Image"), std::string::npos);
  EXPECT_NE(pdf.find("/Creator <FEFF0065006700"), std::string::npos) << "the PDF's creator names egompc (UTF-16: \"eg\"...)";
  EXPECT_THROW(write_vector((dir / "f.eps").string(), 10, 10, draw), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "f.eps"));
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

TEST(Views, TheEiLayerHasItsLogWithoutUnderflowAndSwitchesToItWhereEiSpansManyDecades) {
  const Trace& t = fig8_trace();
  SliceSpec spec;
  spec.step = 3;
  spec.resolution = 48;
  const SliceGrids g = compute_slice(t, spec);
  ASSERT_EQ(g.log_ei.rows(), g.ei.rows());
  ASSERT_EQ(g.log_ei.cols(), g.ei.cols());
  int underflowed = 0;
  for (Eigen::Index i = 0; i < g.ei.size(); ++i) {
    const double ei = g.ei.data()[i], lei = g.log_ei.data()[i];
    if (ei > 1e-300) EXPECT_NEAR(lei, std::log(ei), 1e-6 * std::max(1.0, std::abs(std::log(ei)))) << i;
    else if (std::isfinite(lei)) ++underflowed;  // EI is 0 in double precision, its log is not
  }
  EXPECT_GT(underflowed, 0) << "paper mode at step 3 has cells where EI underflows";
  // What the panel prints is the iteration's own record.
  const EgoIteration& it = t.steps[3].solve.iterations.back();
  EXPECT_EQ(g.ei_max, it.ei_max);
  EXPECT_EQ(g.log_ei_max, it.log_ei_max);
  EXPECT_EQ(g.skipped, it.skipped);
  // The scale: forced either way, and automatic by the median cell against the largest.
  EXPECT_TRUE(ei_on_log_scale(g, "log"));
  EXPECT_FALSE(ei_on_log_scale(g, "linear"));
  std::vector<double> cells(g.ei.data(), g.ei.data() + g.ei.size());
  std::nth_element(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(cells.size() / 2), cells.end());
  EXPECT_EQ(ei_on_log_scale(g, "auto"), cells[cells.size() / 2] < 1e-6 * g.ei.maxCoeff());
  SliceGrids flat = g;
  flat.ei.setConstant(0.5);
  EXPECT_FALSE(ei_on_log_scale(flat, "auto")) << "EI of one order everywhere: linear";
  flat.ei.setZero();
  EXPECT_TRUE(ei_on_log_scale(flat, "auto")) << "EI 0 over the whole slice: log";
  flat.ei.setConstant(1e-12);
  flat.ei(0, 0) = 1.0;
  EXPECT_TRUE(ei_on_log_scale(flat, "auto")) << "the median a trillionth of the top: log";
}

TEST(Views, TheHyperParameterViewPlotsEachIterationsAndEachStepsLastValues) {
  const Trace& t = fig8_trace();
  const int d = t.scene.decision_dim();
  const auto within = hyper_series_of_step(t, 3);
  ASSERT_EQ(static_cast<int>(within.size()), d + 3);  // length-scales, sigma^2, nugget, jitter
  const auto& its = t.steps[3].solve.iterations;
  ASSERT_EQ(within[0].x.size(), its.size());
  for (std::size_t i = 0; i < its.size(); ++i) {
    EXPECT_EQ(within[0].x[i], its[i].iteration);
    EXPECT_DOUBLE_EQ(within[0].log10_value[i], std::log10(its[i].length_scales[0]));
    EXPECT_DOUBLE_EQ(within[static_cast<std::size_t>(d)].log10_value[i], std::log10(its[i].sigma2));
    EXPECT_TRUE(std::isnan(within[static_cast<std::size_t>(d) + 1].log10_value[i])) << "paper mode has no nugget: not drawn";
  }
  EXPECT_NE(within[0].label.find("length-scale"), std::string::npos);
  const auto over = hyper_series_of_run(t);
  ASSERT_EQ(over[0].x.size(), t.steps.size());
  for (std::size_t k = 0; k < t.steps.size(); ++k)
    EXPECT_DOUBLE_EQ(over[static_cast<std::size_t>(d)].log10_value[k], std::log10(t.steps[k].solve.iterations.back().sigma2));
  // From a streamed trace, whose steps hold no history until focused, the run's series are the same.
  const std::string file = (std::filesystem::path(EGOMPC_SOURCE_DIR) / "tests" / "data" / "traces" / "fig8_two_steps_v3.jsonl").string();
  const TraceFile light(file);
  const Trace whole = load_trace(file);
  ASSERT_TRUE(light.trace().steps[1].solve.iterations.empty());
  const auto a = hyper_series_of_run(light.trace()), b = hyper_series_of_run(whole);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t s = 0; s < a.size(); ++s) {
    ASSERT_EQ(a[s].log10_value.size(), b[s].log10_value.size());
    for (std::size_t k = 0; k < a[s].log10_value.size(); ++k)
      if (!std::isnan(b[s].log10_value[k])) {
        EXPECT_EQ(a[s].log10_value[k], b[s].log10_value[k]) << s << " " << k;
      }
  }
}

TEST(Views, PastSixLengthScalesTheHyperParameterLegendGivesThemOneRow) {
  Renderer r(context());
  const auto dir = std::filesystem::temp_directory_path() / ("egompc_hyper_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto legend_of = [&](const Trace& t) {
    write_vector((dir / "h.svg").string(), 640, 480, [&](Canvas c) { draw_hyperparameters(r, c, {0, 0, 640, 480}, t, 0, -1); });
    return slurp_file(dir / "h.svg");
  };
  // d = 3: a row each.
  const std::string few = legend_of(fig8_trace());
  EXPECT_NE(few.find(">length-scale \u03c9\u2080</text>"), std::string::npos);
  EXPECT_NE(few.find(">length-scale \u03c9\u2082</text>"), std::string::npos);
  EXPECT_EQ(few.find("(dark) to"), std::string::npos);
  // d = 10 (long_h10, one step): one row for the ten, dark to light, and sigma^2 keeps its own.
  Scene s = load_scene((std::filesystem::path(EGOMPC_SOURCE_DIR) / "scenes" / "long_h10.json").string());
  s.stop.max_steps = 1;
  Rng rng(s.seed);
  const Trace t = simulate(s, rng);
  ASSERT_EQ(t.steps[0].solve.iterations.back().length_scales.size(), 10);
  const std::string many = legend_of(t);
  EXPECT_NE(many.find(">length-scales \u03c9\u2080 (dark) to \u03c9\u2089 (light)</text>"), std::string::npos);
  EXPECT_EQ(many.find(">length-scale \u03c9"), std::string::npos) << "no row per length-scale";
  EXPECT_NE(many.find(">\u03c3\u00b2</text>"), std::string::npos);
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

TEST(Views, TheSliceMatrixHoldsEveryPairAndA1DSliceAlongEachCoordinateThroughTheBestPlan) {
  const Trace& t = fig8_trace();
  const int d = t.scene.decision_dim();
  const SliceMatrix m = compute_slice_matrix(t, 2, -1, 12, true);
  ASSERT_EQ(m.d, d);
  ASSERT_EQ(static_cast<int>(m.diagonal.size()), d);
  ASSERT_EQ(static_cast<int>(m.pairs.size()), d * (d - 1) / 2);
  for (int i = 1; i < d; ++i)
    for (int j = 0; j < i; ++j) {
      EXPECT_EQ(m.pair(i, j).dim_x, j);
      EXPECT_EQ(m.pair(i, j).dim_y, i);
      EXPECT_EQ(m.pair(i, j).mean.rows(), 12);
    }
  // Diagonal i: the model's prediction at u_h* with coordinate i moved along the slice, and the
  // true cost there; the others held.
  const TraceStep& st = t.steps[2];
  const KrigingModel model = ego_model_at(st.solve, static_cast<int>(st.solve.iterations.size()) - 1, t.scene.decision_box(),
                                          t.scene.solver.ego.kriging);
  for (int i = 0; i < d; ++i) {
    const SliceGrids& g = m.diagonal[static_cast<std::size_t>(i)];
    EXPECT_EQ(g.dim_x, i);
    EXPECT_LT(g.dim_y, 0);
    ASSERT_EQ(g.mean.rows(), 1);
    ASSERT_EQ(g.mean.cols(), 48);  // four times the pairs' resolution
    Eigen::MatrixXd Q(g.xs.size(), d);
    for (Eigen::Index k = 0; k < g.xs.size(); ++k) {
      Q.row(k) = st.u_h.transpose();
      Q(k, i) = g.xs[k];
    }
    Eigen::VectorXd mean, var;
    PredictWorkspace ws;
    predict(model, Q, mean, var, ws);
    for (Eigen::Index k = 0; k < g.xs.size(); ++k) {
      EXPECT_NEAR(g.mean(0, k), mean[k], 1e-9 * std::max(1.0, std::abs(mean[k])));
      EXPECT_NEAR(g.sd(0, k), std::sqrt(var[k]), 1e-9);
    }
    ASSERT_EQ(g.truth.cols(), 48);
    EXPECT_GE(g.truth.minCoeff(), st.cost - 1e-6) << "no plan on the slice beats the step's best evaluated one by much";
  }
  // The matrix builds the step's model once for all its slices: each is, to the bit, the slice
  // compute_slice makes alone, at the iteration asked for.
  ASSERT_GE(st.solve.iterations.size(), 2u);
  const SliceMatrix early = compute_slice_matrix(t, 2, 1, 12, true);
  SliceSpec alone_spec;
  alone_spec.step = 2;
  alone_spec.iteration = 1;
  alone_spec.resolution = 12;
  alone_spec.with_truth = true;
  alone_spec.dim_x = 0;
  alone_spec.dim_y = 1;
  const SliceGrids alone = compute_slice(t, alone_spec);
  EXPECT_EQ(early.pair(1, 0).iteration, 1);
  EXPECT_TRUE((early.pair(1, 0).mean.array() == alone.mean.array()).all());
  EXPECT_TRUE((early.pair(1, 0).sd.array() == alone.sd.array()).all());
  EXPECT_TRUE((early.pair(1, 0).log_ei.array() == alone.log_ei.array()).all());
  EXPECT_FALSE((early.pair(1, 0).mean.array() == m.pair(1, 0).mean.array()).all()) << "iteration 1's model is not the last one's";
  alone_spec.one_dim = true;
  alone_spec.resolution = 48;
  alone_spec.dim_x = d - 1;
  const SliceGrids alone_1d = compute_slice(t, alone_spec);
  EXPECT_TRUE((early.diagonal.back().mean.array() == alone_1d.mean.array()).all());
  EXPECT_TRUE((early.diagonal.back().truth.array() == alone_1d.truth.array()).all());
  // The matrix layout exports every grid.
  Renderer r(context());
  std::vector<SliceGrids> grids;
  FrameSpec f;
  f.step = 2;
  f.resolution = 32;
  (void)render_frame(r, layout_by_name_or_file("matrix"), t, f, 800, 600, &grids);
  EXPECT_EQ(static_cast<int>(grids.size()), d + d * (d - 1) / 2);
  // Every cell's plot area has the same size: the first column's and the last row's cells hold
  // the tick labels outside their areas, and no area overlaps another.
  std::vector<SliceRegion> regions;
  const auto svg = std::filesystem::temp_directory_path() / ("egompc_matrix_" + std::to_string(::getpid()) + ".svg");
  write_vector(svg.string(), 800, 600,
               [&](Canvas c) { draw_slice_matrix(r, c, {0, 0, 800, 600}, t, m, SliceLayer::Mean, "", "auto", &regions); });
  std::filesystem::remove(svg);
  ASSERT_EQ(static_cast<int>(regions.size()), d + d * (d - 1) / 2);
  for (const SliceRegion& a : regions) {
    EXPECT_NEAR(a.axes.area.w, regions[0].axes.area.w, 1e-3);
    EXPECT_NEAR(a.axes.area.h, regions[0].axes.area.h, 1e-3);
    for (const SliceRegion& b : regions)
      if (&a != &b) {
        const bool apart = a.axes.area.right() <= b.axes.area.x || b.axes.area.right() <= a.axes.area.x ||
                           a.axes.area.bottom() <= b.axes.area.y || b.axes.area.bottom() <= a.axes.area.y;
        EXPECT_TRUE(apart) << a.dim_x << "," << a.dim_y << " overlaps " << b.dim_x << "," << b.dim_y;
      }
  }
}

TEST(Views, ThePlansViewColoursByCostFromTheCheapestToThe90thPercentile) {
  std::vector<PlanPath> paths(11);
  for (std::size_t i = 0; i < paths.size(); ++i) paths[i].cost = static_cast<double>(i);  // 0 .. 10
  paths[10].cost = 1e4;  // a plan through a zone
  const auto [lo, hi] = plan_cost_range(paths);
  EXPECT_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 9.0) << "the 90th percentile of 0..9 and 1e4: the penalty does not set the scale";
  paths.assign(3, PlanPath{});
  for (auto& p : paths) p.cost = 5.0;
  const auto [a, b] = plan_cost_range(paths);
  EXPECT_EQ(a, 5.0);
  EXPECT_GT(b, a) << "equal costs still give a range to colour by";
  EXPECT_EQ(plan_cost_range({}), (std::pair<double, double>{0.0, 1.0}));
  // The step's plans carry the costs the solver saw.
  const Trace& t = fig8_trace();
  const auto plans = plan_paths(t, 2);
  ASSERT_FALSE(plans.empty());
  const auto& y = t.steps[2].solve.y;
  EXPECT_EQ(plans.front().cost, y[0]);
}

TEST(Views, PartialDependenceAveragesTheModelOverSamplesOfTheOtherCoordinates) {
  const Trace& t = fig8_trace();
  const int d = t.scene.decision_dim();
  ASSERT_GE(d, 3) << "partial dependence needs coordinates to average over";
  SliceSpec spec;
  spec.step = 2;
  spec.resolution = 6;
  spec.partial_samples = 16;
  const SliceGrids g = compute_slice(t, spec);
  ASSERT_EQ(g.partial_samples, 16);
  ASSERT_EQ(g.partial_points.rows(), 16);
  ASSERT_EQ(g.partial_points.cols(), d);
  const TraceStep& st = t.steps[2];
  const Box box = t.scene.decision_box();
  for (Eigen::Index s = 0; s < 16; ++s)  // samples inside the box
    for (int j = 0; j < d; ++j) {
      EXPECT_GE(g.partial_points(s, j), box.lo[j]);
      EXPECT_LE(g.partial_points(s, j), box.hi[j]);
    }
  const KrigingModel model = ego_model_at(st.solve, static_cast<int>(st.solve.iterations.size()) - 1, box, t.scene.solver.ego.kriging);
  const auto plant = t.scene.make_model();
  const HorizonCost cost(*plant, st.state, t.scene.goal, t.scene.horizon, t.scene.cost, t.scene.zones);
  for (const auto& [r, c] : {std::pair{0, 0}, std::pair{2, 3}, std::pair{5, 5}}) {
    Eigen::MatrixXd Q = g.partial_points;
    Q.col(0).setConstant(g.xs[c]);
    Q.col(1).setConstant(g.ys[r]);
    Eigen::VectorXd mean, var;
    PredictWorkspace ws;
    predict(model, Q, mean, var, ws);
    const Eigen::ArrayXd sd = var.array().sqrt();
    const double y_min = model.y.minCoeff();
    EXPECT_NEAR(g.mean(r, c), mean.mean(), 1e-9 * std::max(1.0, std::abs(mean.mean())));
    EXPECT_NEAR(g.sd(r, c), sd.mean(), 1e-9 * std::max(1.0, sd.mean()));
    const double ei = expected_improvement(mean.array(), sd, y_min).mean();
    EXPECT_NEAR(g.ei(r, c), ei, 1e-12 + 1e-9 * ei);
    if (ei > 1e-200) {
      EXPECT_NEAR(g.log_ei(r, c), std::log(ei), 1e-8) << "log EI is the log of the averaged EI";
    }
    double truth = 0.0;
    for (Eigen::Index s = 0; s < Q.rows(); ++s) truth += cost(Q.row(s).transpose());
    EXPECT_NEAR(g.truth(r, c), truth / 16.0, 1e-9 * std::max(1.0, std::abs(truth / 16.0)));
  }
  // The same step gives the same samples and grids; 0 samples is the exact slice through u_h*.
  const SliceGrids again = compute_slice(t, spec);
  EXPECT_EQ(again.partial_points, g.partial_points);
  EXPECT_EQ(again.mean, g.mean);
  spec.partial_samples = 0;
  const SliceGrids exact = compute_slice(t, spec);
  EXPECT_EQ(exact.partial_samples, 0);
  EXPECT_NE(exact.mean, g.mean);
  spec.partial_samples = kMaxPartialSamples + 1;
  EXPECT_THROW(compute_slice(t, spec), InputError);
}

// Worker counts follow the affinity mask (taskset, a Slurm allocation), not the machine's CPUs.
namespace {
Eigen::MatrixXd grid_of(const Eigen::VectorXd& xs, const Eigen::VectorXd& ys, double (*f)(double, double)) {
  Eigen::MatrixXd v(ys.size(), xs.size());
  for (Eigen::Index r = 0; r < ys.size(); ++r)
    for (Eigen::Index c = 0; c < xs.size(); ++c) v(r, c) = f(xs[c], ys[r]);
  return v;
}
// Grid edges whose two values lie on either side of `level`: each is one point of a line.
int crossings(const Eigen::MatrixXd& v, double level) {
  int n = 0;
  for (Eigen::Index r = 0; r < v.rows(); ++r)
    for (Eigen::Index c = 0; c < v.cols(); ++c) {
      if (c + 1 < v.cols()) n += (v(r, c) > level) != (v(r, c + 1) > level);
      if (r + 1 < v.rows()) n += (v(r, c) > level) != (v(r + 1, c) > level);
    }
  return n;
}
}  // namespace

TEST(Contours, ACircleIsOneClosedLineThroughEveryEdgeItCrosses) {
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(65, -1.0, 1.0), ys = Eigen::VectorXd::LinSpaced(57, -1.0, 1.0);
  const Eigen::MatrixXd v = grid_of(xs, ys, [](double x, double y) { return x * x + y * y; });
  const auto lines = contour_lines(xs, ys, v, 0.25);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].closed);
  EXPECT_EQ(static_cast<int>(lines[0].points.size()), crossings(v, 0.25));
  const std::vector<Eigen::Vector2d>& p = lines[0].points;
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(p[k].norm(), 0.5, 0.01);
    // Consecutive points are in one cell: the line goes round, not across.
    const Eigen::Vector2d step = p[(k + 1) % p.size()] - p[k];
    EXPECT_LE(std::abs(step.x()), 2.0 / 64 + 1e-12);
    EXPECT_LE(std::abs(step.y()), 2.0 / 56 + 1e-12);
  }
}

TEST(Contours, APlaneGivesOneOpenLineFromBorderToBorderAndAGapWhereAValueIsMissing) {
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(21, 0.0, 1.0), ys = Eigen::VectorXd::LinSpaced(11, 0.0, 2.0);
  Eigen::MatrixXd v = grid_of(xs, ys, [](double x, double y) { return x + 0.0 * y; });
  auto lines = contour_lines(xs, ys, v, 0.33);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_FALSE(lines[0].closed);
  ASSERT_EQ(lines[0].points.size(), 11u);  // one edge in each grid row
  const double y_first = lines[0].points.front().y(), y_last = lines[0].points.back().y();
  EXPECT_EQ(std::min(y_first, y_last), 0.0);
  EXPECT_EQ(std::max(y_first, y_last), 2.0);
  for (const auto& q : lines[0].points) EXPECT_NEAR(q.x(), 0.33, 1e-12);
  // A value that is not a number: the cells around it have no crossing, the line two pieces.
  v(5, 6) = std::nan("");
  lines = contour_lines(xs, ys, v, 0.33);
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& l : lines) {
    EXPECT_FALSE(l.closed);
    for (const auto& q : l.points) EXPECT_TRUE(q.allFinite());
  }
  // No crossing at all: no line; too small a grid: none either.
  EXPECT_TRUE(contour_lines(xs, ys, v, 5.0).empty());
  EXPECT_TRUE(contour_lines(xs.head(1), ys, v.leftCols(1), 0.33).empty());
}

TEST(Contours, TwoBumpsGiveTwoLoops) {
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(81, -2.0, 2.0), ys = Eigen::VectorXd::LinSpaced(41, -1.0, 1.0);
  const Eigen::MatrixXd v = grid_of(xs, ys, [](double x, double y) {
    return std::exp(-4 * ((x - 1) * (x - 1) + y * y)) + std::exp(-4 * ((x + 1) * (x + 1) + y * y));
  });
  const auto lines = contour_lines(xs, ys, v, 0.5);
  ASSERT_EQ(lines.size(), 2u);
  int points = 0;
  for (const auto& l : lines) {
    EXPECT_TRUE(l.closed);
    points += static_cast<int>(l.points.size());
    // Each loop round one bump: every point on one side of x = 0.
    const double side = l.points.front().x();
    for (const auto& q : l.points) EXPECT_GT(q.x() * side, 0.0);
  }
  EXPECT_EQ(points, crossings(v, 0.5));
}

TEST(Contours, ASaddleCellIsResolvedByItsMeanAndTheLinesStayApart) {
  // x y just above 0: the cells at the origin have their high corners on a diagonal, and a
  // centre below the level, so the two branches of the hyperbola do not join there.
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(20, -1.0, 1.0), ys = xs;
  const Eigen::MatrixXd v = grid_of(xs, ys, [](double x, double y) { return x * y; });
  const auto lines = contour_lines(xs, ys, v, 0.001);
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& l : lines) {
    EXPECT_FALSE(l.closed);
    const double sx = l.points.front().x() + l.points.back().x();
    for (const auto& q : l.points) EXPECT_GT(q.x() * sx, 0.0) << "a branch stays in its quadrant";
  }
  // Just below 0 the same cells join the other pair of corners: two branches again, in the
  // other two quadrants.
  const auto below = contour_lines(xs, ys, v, -0.001);
  ASSERT_EQ(below.size(), 2u);
  for (const auto& l : below)
    for (const auto& q : l.points) EXPECT_LT(q.x() * q.y(), 0.0);
}

TEST(Contours, SimplifyingKeepsEveryDroppedPointWithinTheTolerance) {
  // Collinear points go; the ends stay.
  std::vector<Eigen::Vector2d> straight;
  for (int k = 0; k <= 10; ++k) straight.emplace_back(k, 2.0 * k);
  const auto s = simplify_polyline(straight, false, 0.1);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.front(), straight.front());
  EXPECT_EQ(s.back(), straight.back());
  // A circle of 200 points: far fewer kept, each dropped one within the tolerance of the result.
  std::vector<Eigen::Vector2d> circle;
  for (int k = 0; k < 200; ++k) circle.emplace_back(50 * std::cos(k * 2 * M_PI / 200), 50 * std::sin(k * 2 * M_PI / 200));
  for (const double tol : {0.1, 1.0}) {
    const auto kept = simplify_polyline(circle, true, tol);
    EXPECT_LT(kept.size(), circle.size() / 2);
    EXPECT_GE(kept.size(), 4u);
    EXPECT_EQ(kept.front(), circle.front());
    for (const auto& p : circle) {
      double best = 1e300;
      for (std::size_t k = 0; k < kept.size(); ++k) {  // closed: the last point joins the first
        const Eigen::Vector2d a = kept[k], b = kept[(k + 1) % kept.size()], ab = b - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (p - (a + t * ab)).norm());
      }
      EXPECT_LE(best, tol + 1e-9);
    }
  }
  // A zigzag taller than the tolerance keeps every corner.
  std::vector<Eigen::Vector2d> zigzag;
  for (int k = 0; k < 9; ++k) zigzag.emplace_back(k, k % 2 ? 1.0 : 0.0);
  EXPECT_EQ(simplify_polyline(zigzag, false, 0.5).size(), zigzag.size());
}

TEST(Image, UsableCpusFollowTheAffinityMask) {
  cpu_set_t saved;
  ASSERT_EQ(sched_getaffinity(0, sizeof saved, &saved), 0);
  EXPECT_EQ(usable_cpus(), CPU_COUNT(&saved));
  EXPECT_LE(usable_cpus(), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &saved)) {
      CPU_SET(c, &one);
      break;
    }
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  const int pinned = usable_cpus();
  ASSERT_EQ(sched_setaffinity(0, sizeof saved, &saved), 0);
  EXPECT_EQ(pinned, 1);
}

// The grid's batches of 1024 cells shared out among threads: the same bits for any count, a
// last partial batch (90 x 90 = 8100 cells) and partial dependence included; and the slice
// matrix's slices.
TEST(Views, SlicesAreTheSameBitsWhateverTheThreads) {
  const Trace& t = fig8_trace();
  for (int samples : {0, 3}) {
    SliceSpec spec;
    spec.step = 3;
    spec.resolution = 90;
    spec.partial_samples = samples;
    spec.with_truth = false;
    spec.threads = 1;
    const SliceGrids one = compute_slice(t, spec);
    ASSERT_TRUE(one.has_model);
    for (int threads : {2, 3, kMaxSliceThreads, 0}) {
      spec.threads = threads;
      const SliceGrids g = compute_slice(t, spec);
      EXPECT_TRUE((g.mean.array() == one.mean.array()).all()) << threads << " threads, " << samples << " samples";
      EXPECT_TRUE((g.sd.array() == one.sd.array()).all()) << threads;
      EXPECT_TRUE((g.ei.array() == one.ei.array()).all()) << threads;
      EXPECT_TRUE((g.log_ei.array() == one.log_ei.array() || (g.log_ei.array() != g.log_ei.array())).all()) << threads;
    }
  }
  SliceSpec bad;
  bad.step = 3;
  bad.threads = kMaxSliceThreads + 1;
  EXPECT_THROW(compute_slice(t, bad), InputError);
  // The slice matrix, its slices shared out among threads, true costs included.
  const SliceMatrix one = compute_slice_matrix(t, 3, -1, 10, true, 0, 1);
  ASSERT_FALSE(one.pairs.empty());
  ASSERT_EQ(one.pairs.front().truth.size(), 100) << "a built-in problem's slices carry the true cost";
  for (int threads : {2, 5, 0}) {
    const SliceMatrix m = compute_slice_matrix(t, 3, -1, 10, true, 0, threads);
    ASSERT_EQ(m.diagonal.size(), one.diagonal.size());
    ASSERT_EQ(m.pairs.size(), one.pairs.size());
    for (std::size_t k = 0; k < m.pairs.size(); ++k) {
      EXPECT_EQ(m.pairs[k].dim_x, one.pairs[k].dim_x) << threads;
      EXPECT_EQ(m.pairs[k].dim_y, one.pairs[k].dim_y) << threads;
      EXPECT_TRUE((m.pairs[k].mean.array() == one.pairs[k].mean.array()).all()) << threads << " threads, pair " << k;
      EXPECT_TRUE((m.pairs[k].truth.array() == one.pairs[k].truth.array()).all()) << threads << " threads, pair " << k;
    }
    for (std::size_t k = 0; k < m.diagonal.size(); ++k) {
      EXPECT_EQ(m.diagonal[k].dim_x, one.diagonal[k].dim_x) << threads;
      EXPECT_TRUE((m.diagonal[k].sd.array() == one.diagonal[k].sd.array()).all()) << threads << " threads, diagonal " << k;
    }
  }
  EXPECT_THROW(compute_slice_matrix(t, 3, -1, 10, true, 0, kMaxSliceThreads + 1), InputError);
}

TEST(Views, HoverReadsASlicePixelAsAPlanAndAMapPixelAsTheNearestEvaluatedPlan) {
  const Trace& t = fig8_trace();
  const int d = t.scene.decision_dim();
  Renderer r(context());
  FrameSpec f;
  f.step = 2;
  f.resolution = 24;
  FrameHits hits;
  (void)render_frame(r, layout_by_name_or_file("dashboard"), t, f, 1280, 720, nullptr, &hits);
  ASSERT_TRUE(hits.map.has_value());
  ASSERT_EQ(hits.step, 2);
  ASSERT_EQ(hits.u_best, t.steps[2].u_h);
  ASSERT_GE(hits.slices.size(), 2u);
  const SliceRegion& s = hits.slices.front();
  ASSERT_EQ(s.dim_x, 0);
  ASSERT_EQ(s.dim_y, 1);
  // The pixel where u_h* is drawn reads back as u_h*, to within a pixel; the others are u_h*'s.
  const ImVec2 at = s.axes.px(hits.u_best[0], hits.u_best[1]);
  const auto u = decision_at(hits, at.x, at.y);
  ASSERT_TRUE(u.has_value());
  const double per_px_x = (s.axes.x1 - s.axes.x0) / s.axes.area.w, per_px_y = (s.axes.y1 - s.axes.y0) / s.axes.area.h;
  EXPECT_NEAR((*u)[0], hits.u_best[0], per_px_x);
  EXPECT_NEAR((*u)[1], hits.u_best[1], per_px_y);
  for (int j = 2; j < d; ++j) EXPECT_EQ((*u)[j], hits.u_best[j]);
  // The slice's corner is the box's corner.
  const auto corner = decision_at(hits, s.axes.area.x, s.axes.area.bottom());
  ASSERT_TRUE(corner.has_value());
  EXPECT_NEAR((*corner)[0], t.scene.decision_box().lo[0], 1e-9);
  EXPECT_NEAR((*corner)[1], t.scene.decision_box().lo[1], 1e-9);
  EXPECT_FALSE(decision_at(hits, 1.0f, 1.0f).has_value()) << "the header is no slice";
  // The hovered point's path and cost: the model's prediction of that plan.
  const auto plans = plan_paths(t, 2);
  const auto h = hover_at(t, hits, plans, at.x, at.y);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->plan, -1);
  EXPECT_EQ(h->path, predicted_path(t, 2, h->u));
  ASSERT_EQ(static_cast<int>(h->path.size()), t.scene.horizon.h + 1);
  const auto plant = t.scene.make_model();
  const HorizonCost cost(*plant, t.steps[2].state, t.scene.goal, t.scene.horizon, t.scene.cost, t.scene.zones);
  EXPECT_EQ(h->cost, cost(h->u));
  // The applied plan's path is the one the plans carry.
  for (const auto& p : plans) {
    if (p.kind == 2) {
      EXPECT_EQ(predicted_path(t, 2, p.u), p.points);
    }
  }
  // On the dashboard's map only the applied plan is drawn: its end point picks it.
  EXPECT_FALSE(hits.map_shows_plans);
  std::size_t applied = plans.size();
  for (std::size_t k = 0; k < plans.size(); ++k)
    if (plans[k].kind == 2) applied = k;
  ASSERT_LT(applied, plans.size());
  const ImVec2 tip = hits.map->px(plans[applied].points.back().x(), plans[applied].points.back().y());
  const auto ha = hover_at(t, hits, plans, tip.x, tip.y);
  ASSERT_TRUE(ha.has_value());
  EXPECT_EQ(ha->plan, static_cast<int>(applied));
  EXPECT_EQ(ha->u, t.steps[2].u_h);
  // In the plans view, every plan is drawn: the end point of one picks a plan passing there.
  FrameHits ph;
  (void)render_frame(r, layout_by_name_or_file("plans"), t, f, 1280, 720, nullptr, &ph);
  ASSERT_TRUE(ph.map.has_value());
  EXPECT_TRUE(ph.map_shows_plans);
  const std::size_t i = applied == 0 ? 1 : 0;
  const ImVec2 end = ph.map->px(plans[i].points.back().x(), plans[i].points.back().y());
  const int near = plan_near(plans, *ph.map, end.x, end.y);
  ASSERT_GE(near, 0);
  const auto& q = plans[static_cast<std::size_t>(near)].points;
  double nearest = 1e9;
  for (std::size_t k = 0; k + 1 < q.size(); ++k)  // the picked path passes within a pixel (a segment, or a vertex)
    for (double a = 0; a <= 1.0; a += 1.0 / 256) {
      const ImVec2 pp = ph.map->px(q[k].x() + a * (q[k + 1].x() - q[k].x()), q[k].y() + a * (q[k + 1].y() - q[k].y()));
      nearest = std::min(nearest, static_cast<double>(std::hypot(pp.x - end.x, pp.y - end.y)));
    }
  EXPECT_LT(nearest, 1.0);
  const auto hm = hover_at(t, ph, plans, end.x, end.y);
  ASSERT_TRUE(hm.has_value());
  EXPECT_EQ(hm->plan, near);
  EXPECT_EQ(hm->u, plans[static_cast<std::size_t>(near)].u);
  EXPECT_EQ(hm->cost, cost(hm->u));
  // Far from every path (the map's corner), nothing.
  EXPECT_EQ(plan_near(plans, *hits.map, hits.map->area.x + 1, hits.map->area.y + 1), -1);
  // The matrix layout: a region per cell, d on the diagonal and d (d - 1) / 2 pairs, and no map.
  FrameHits mh;
  (void)render_frame(r, layout_by_name_or_file("matrix"), t, f, 1280, 720, nullptr, &mh);
  EXPECT_FALSE(mh.map.has_value());
  EXPECT_EQ(static_cast<int>(mh.slices.size()), d + d * (d - 1) / 2);
}

TEST(Views, TheMapDrawsTheGeodesicDistancesLevelLinesWhenTheCostUsesIt) {
  // The same trace twice, its scene's distance the straight line and then the geodesic one: only
  // the second map has the level lines' blue-grey, and more of it than a stray pixel or two.
  Renderer r(context());
  Trace geo = fig8_trace();
  geo.scene.cost.metric = CostWeights::Metric::Geodesic;
  const auto level_pixels = [&](const Trace& t) {
    const Image img = render_frame(r, layout_by_name_or_file("map"), t, {}, 800, 600);
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = img.pixel(x, y);
        const int red = p[0], green = p[1], blue = p[2];
        n += std::abs(red - green) <= 8 && blue - red >= 20 && blue - red <= 60 && red >= 120 && red <= 200;
      }
    return n;
  };
  const int plain = level_pixels(fig8_trace()), with_levels = level_pixels(geo);
  EXPECT_GT(with_levels, plain + 1000) << plain << " against " << with_levels;
  // The spacing is a round number, about a fifteenth of the range; none for the straight line.
  double none = -1, spacing = -1;
  (void)r.render(800, 600, [&](ImDrawList& dl) {
    Plot p(r, dl, Rect{0, 0, 800, 600});
    p.set_range(0, 30, 0, 30);
    none = map_parts::draw_geodesic_levels(p, fig8_trace().scene, 0, 30, 0, 30);
    spacing = map_parts::draw_geodesic_levels(p, geo.scene, 0, 30, 0, 30);
  });
  EXPECT_EQ(none, 0.0);
  EXPECT_EQ(spacing, 2.0);
}

TEST(Views, ASlicesKeyNamesTheMarksItDrawsAndWhereItHoldsTheOtherCoordinates) {
  const Trace& t = fig8_trace();
  SliceSpec spec;
  spec.step = 3;
  spec.resolution = 16;
  spec.iteration = 0;
  const SliceGrids first = compute_slice(t, spec);
  spec.iteration = -1;
  const SliceGrids last = compute_slice(t, spec);
  auto labels = [](const SliceGrids& g) {
    std::vector<std::string> out;
    for (const auto& e : slice_marks(g)) out.push_back(e.label);
    return out;
  };
  // At the first EI iteration the model knows the design alone: no EI point is drawn, so none is keyed.
  EXPECT_EQ(labels(first), (std::vector<std::string>{"initial design", "this iteration's pick", "best plan u\u2095*"}));
  EXPECT_EQ(labels(last), (std::vector<std::string>{"initial design", "EI points", "this iteration's pick", "best plan u\u2095*"}));
  // Each key entry's mark is the one the slice draws.
  const auto marks = slice_marks(last);
  EXPECT_EQ(marks[0].marker, Marker::Circle);
  EXPECT_EQ(marks[1].marker, Marker::FilledCircle);
  EXPECT_EQ(marks[2].marker, Marker::Cross);
  EXPECT_EQ(marks[3].marker, Marker::Star);
  SliceGrids warm = last;
  warm.origin[0] = -1;
  warm.search_lo = warm.search_hi = warm.u_best;
  const auto with_warm = labels(warm);
  EXPECT_NE(std::find(with_warm.begin(), with_warm.end(), "warm start"), with_warm.end());
  EXPECT_EQ(with_warm.back(), "search region");
  // d = 3: the third coordinate is held at u_h*; at d = 2 nothing is held; partial dependence averages.
  EXPECT_EQ(slice_holds(t, last), "\u03C9\u2082 held at u\u2095*");
  SliceGrids two = last;
  two.u_best = two.u_best.head(2);
  EXPECT_EQ(slice_holds(t, two), "");
  SliceGrids partial = last;
  partial.partial_samples = 8;
  EXPECT_EQ(slice_holds(t, partial), "the other 1 coordinates averaged over the samples");
  SliceGrids seven = last;
  seven.u_best = Eigen::VectorXd::Zero(7);
  EXPECT_EQ(slice_holds(t, seven), "the other 5 coordinates (\u03C9\u2082 to \u03C9\u2086) held at u\u2095*");
}

TEST(Views, TheConvergencePanelShowsOnlyWhatHadHappenedByTheIteration) {
  const Trace& t = fig8_trace();
  const SolveResult& s = t.steps[3].solve;
  int design = 0;
  for (int o : s.origin) design += o == 0 || o == -1;
  EXPECT_EQ(convergence_shown(s, -1), static_cast<std::size_t>(s.y.size()));
  EXPECT_EQ(convergence_shown(s, 0), static_cast<std::size_t>(design) + 1) << "the design and the first pick";
  for (int it = 0; it + 1 < static_cast<int>(s.iterations.size()); ++it) EXPECT_LE(convergence_shown(s, it), convergence_shown(s, it + 1));
  EXPECT_EQ(convergence_shown(s, static_cast<int>(s.iterations.size()) - 1), static_cast<std::size_t>(s.y.size()));
}

TEST(Views, AnIterationSequenceSharesOneColourScaleThatHoldsEveryFramesValues) {
  const Trace& t = fig8_trace();
  const Layout L = layout_by_name_or_file("dashboard");
  std::vector<FrameSpec> frames;
  for (int i = 0; i < static_cast<int>(t.steps[3].solve.iterations.size()); ++i) {
    FrameSpec f;
    f.step = 3;
    f.iteration = i;
    f.resolution = 24;
    frames.push_back(f);
  }
  const std::optional<SliceRanges> all = sequence_colour_ranges(t, L, frames);
  ASSERT_TRUE(all.has_value());
  bool differ = false;
  for (const auto& f : frames) {
    const SliceRanges own = slice_ranges(compute_slice(t, frame_slice_spec(t, L, f)));
    for (int k = 0; k < 5; ++k) {
      if (!(own.hi[k] >= own.lo[k])) continue;
      EXPECT_LE(all->lo[k], own.lo[k]) << "layer " << k;
      EXPECT_GE(all->hi[k], own.hi[k]) << "layer " << k;
      differ |= own.lo[k] != all->lo[k] || own.hi[k] != all->hi[k];
    }
  }
  EXPECT_TRUE(differ) << "the frames' own ranges differ, which is why the sequence needs one";
  // The shared scale changes the picture of a frame whose own range is narrower, and the map layout has no slice to scale.
  Renderer r(context());
  FrameSpec f = frames.front();
  const Image own = render_frame(r, L, t, f, 640, 360);
  f.colour_ranges = all;
  const Image shared = render_frame(r, L, t, f, 640, 360);
  EXPECT_NE(own.rgba, shared.rgba);
  EXPECT_FALSE(sequence_colour_ranges(t, layout_by_name_or_file("map"), frames).has_value());
}

TEST(Views, AFrameKeysItsSliceMarksOnceInAStripUnderTheHeader) {
  const Trace& t = fig8_trace();
  Renderer r(context());
  FrameSpec f;
  f.step = 3;
  f.resolution = 16;
  FrameHits hits;
  std::vector<SliceGrids> grids;
  (void)render_frame(r, layout_by_name_or_file("dashboard"), t, f, 1280, 720, &grids, &hits);
  ASSERT_FALSE(grids.empty());
  ASSERT_EQ(hits.slices.size(), 3u);
  const float key_h = key_strip_height(r, slice_marks(grids[0]), slice_holds(t, grids[0]), 1280);
  EXPECT_GT(key_h, 10.0f);
  for (const auto& s : hits.slices) EXPECT_GE(s.axes.area.y, kHeaderHeight + key_h) << "a slice under the strip";
  ASSERT_TRUE(hits.map.has_value());
  EXPECT_GE(hits.map->area.y, kHeaderHeight + key_h) << "every panel moves down, the map too";
  // The map layout draws no slice: no strip, its plot higher up.
  FrameHits map_hits;
  (void)render_frame(r, layout_by_name_or_file("map"), t, f, 1280, 720, nullptr, &map_hits);
  EXPECT_LT(map_hits.map->area.y, hits.map->area.y);
  // A strip wraps onto more rows where the frame is narrow.
  const auto marks = slice_marks(grids[0]);
  EXPECT_GT(key_strip_height(r, marks, slice_holds(t, grids[0]), 300), key_h);
  EXPECT_EQ(key_strip_height(r, {}, "", 1280), 0.0f);
}
