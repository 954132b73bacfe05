// The window's application object (app/gui.cpp): the scene being edited, the run on screen, the
// view settings, the action queue and what applies it, and the main loop; its panels (the
// widgets, each emitting actions) are in app/gui_panels.cpp. The app's own header.
#pragma once

#include <imgui.h>

#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui_context.hpp"
#include "app/gui_fields.hpp"
#include "app/run_job.hpp"
#include "app/video_export.hpp"
#include "engine/mpc/scene.hpp"
#include "engine/mpc/trace.hpp"
#include "render/frame.hpp"
#include "render/linking.hpp"
#include "render/renderer.hpp"
#include "render/views.hpp"

namespace egompc::app::window {

// The names this header uses, one by one (a header's `using namespace` would reach every file
// that includes it).
using engine::Json;
using engine::Scene;
using engine::SolverSpec;
using engine::Trace;
using engine::Zone;
using render::FrameHits;
using render::FrameSpec;
using render::Image;
using render::Layout;
using render::PlanPath;
using render::Renderer;

// An action: {"action": "set", "field": "h", "value": 4}, {"action": "key", "key": "space"}, ...
Json action(const std::string& what, Json args = Json::object());
// The solver options the window shows for a solver: the field-list prefix ("solver.mppi").
std::string options_prefix(const SolverSpec& solver);

class GuiApp {
public:
  GuiApp(GlfwContext& ctx, Scene scene, std::optional<Trace> trace, std::string out, int view_w, int view_h);
  ~GuiApp();

  // ------------------------------------------------------------ actions
  // Widgets, keys, the mouse and the script all emit; apply_pending() applies, in order.
  void emit(Json a) { pending_.push_back(std::move(a)); }
  void emit_set(const std::string& field, Json value);
  void apply_pending();

  // The one place an action changes the window: a script's actions are checked whole before the
  // window opens (app/gui_script.hpp), and the widgets emit only well-formed ones.
  void apply(const Json& a);
  void start_run();
  void poll_run();
  int steps() const { return trace_ && !edited_ ? static_cast<int>(trace_->steps.size()) : 0; }
  int iterations() const;
  void set_step(int k);
  void set_iteration(int i);
  void scene_changed();
  void press(const std::string& key);

  // "set FIELD VALUE": a field of the one list (app/gui_fields.hpp). An invalid value never
  // replaces the last good scene.
  void set_field(const std::string& field, const Json& v);

  // A click on the map at world coordinates moves the goal there.
  void click_map(double x, double y);
  bool try_zone(std::size_t i, const Zone& z);
  void set_zone(int i, const Json& definition);
  void add_zone(const Json& definition);
  void delete_zone(int i);
  // Script: move zone i so that its centre is at `to` (the same path as a mouse drag).
  void drag_zone(int i, const Eigen::Vector2d& to);
  // Script: move vertex k of polygon zone i to `to` (what dragging the vertex does).
  void drag_vertex(int i, int k, const Eigen::Vector2d& to);
  bool ensure_out();
  void export_frame(const std::string& file);
  void save_scene(const std::string& file);
  void save_trace_to(const std::string& file);
  void export_video(const std::string& file);
  void advance_export();
  void cancel_export();

  // Script: the window pixel where the map shows world point (x, y), printed for external drivers.
  void locate(double x, double y, bool on_slice = false);

  // ------------------------------------------------------------ drawing
  // The named layout; the dashboard's right side shows the layers ticked in the View section
  // (and the convergence plot), two columns.
  Layout current_layout() const;
  FrameSpec frame_spec(int step, int iteration) const;
  void refresh_view();
  void draw_ui();

  // The link between the decision space and the map: a point on a slice is a plan, drawn as its
  // predicted path on the map; a plan's path under the mouse on the map marks its coordinates on
  // every slice (render/linking.hpp). Drawn over the frame's image, so the frame is not redrawn.
  void hover(float fx, float fy);

  // Frame pixel -> world point on the map panel (none outside it); px_per_m: its scale.
  std::optional<Eigen::Vector2d> frame_to_world(float fx, float fy, double* px_per_m = nullptr);
  // The run on screen, or (before a run, or after an edit) a preview of the edited scene; by
  // reference, since this is asked on every redraw and mouse move.
  const Trace& shown_trace();

  // Press on the map: on a box corner, a disk's rim or a polygon's vertex, reshape; inside a
  // zone, move it; elsewhere, the release moves the goal. The drag emits set_zone actions.
  void press_map(float fx, float fy);
  void drag_map(float fx, float fy);
  void release_map(float fx, float fy);

  // A trace of a user's own model: what it is, read-only. Its model and cost live in the
  // program that made it, so the window can show and export it but not re-run it.
  void user_problem_panel();

  // A combo over `names`; emits `field` = the chosen name.
  void combo(const char* label, const std::string& field, const std::vector<std::string>& names, const std::string& current,
             const std::vector<std::string>& shown = {});

  // The rows of the options' field lists under `prefix` ("solver.mppi", ...): one widget a field,
  // by the type of its value, emitting `set` with the field's name. Nested lists (kriging, ars)
  // are tree nodes.
  void option_rows(const std::string& prefix, const Json& scene_json);
  // The side panel and its sections, and the timeline under the view (app/gui_panels.cpp).
  void scene_editor();
  void vehicle_and_goal();
  void horizon_and_solver();
  void zones();
  void view_section();
  void export_section();
  void timeline();
  void handle_keys();

  // ------------------------------------------------------------ script and main loop
  // One action per frame, emitted like a widget's; "sleep" and "wait" (until the run in progress
  // ends) hold the script. Returns true when the script is done.
  bool script_step();
  void write_screenshot(const std::string& file);
  int run(const Json& script, const std::string& screenshot_at_end);

private:
  GlfwContext& ctx_;
  Scene edit_;                    // the scene being edited
  std::shared_ptr<Trace> trace_;  // the last run (or the trace opened)
  bool edited_ = false;           // the scene changed since that run
  Trace preview_;
  ViewSettings view_;             // what the view shows (app/gui_fields.hpp)
  std::string out_;
  int view_w_, view_h_;
  ImGuiContext* imgui_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
  unsigned view_tex_ = 0;
  Image frame_;                   // the frame on screen
  bool dirty_ = true;
  int step_ = 0, iteration_ = -1;
  FrameHits hits_;                // where the frame on screen shows what (hover)
  std::vector<PlanPath> plans_;   // the shown step's plans on the map
  struct Drag {                   // a mouse drag on the map in progress
    enum Kind { None, Goal, Move, Corner, Radius, Vertex } kind = None;
    int zone = -1, corner = 0;    // corner: a box's corner (0..3) or a polygon's vertex
    Eigen::Vector2d from{0, 0};
    Zone original;
  } drag_;
  bool playing_ = false;
  std::string message_ = "edit the scene, then Run";
  std::unique_ptr<RunJob> job_ = std::make_unique<RunJob>();
  std::unique_ptr<VideoExport> export_;
  std::deque<Json> pending_;      // actions emitted, applied at the start of the next frame
  Json script_ = Json::array();
  std::size_t script_pos_ = 0;
  std::string screenshot_file_;
  bool quit_ = false;
  int measure_frames_ = 0, measured_ = 0;
  ImVec2 view_origin_{0, 0};
  float view_scale_ = 1.0f;
  std::chrono::steady_clock::time_point sleep_until_{};
  std::chrono::steady_clock::time_point measure_start_;
};

}  // namespace egompc::app::window
