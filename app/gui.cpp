// `egompc gui`: the views of `egompc render` in a window, with a scene editor, runs in a
// background thread, a timeline, and export. The panels are the very pixels render_frame
// draws offscreen (on this window's GL context), so what you see is what you export.
#include "render/gl_api.hpp"
#define GLFW_INCLUDE_NONE  // our GL declarations come from render/gl_api.hpp
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/gui_context.hpp"
#include "app/gui_script.hpp"
#include "app/render_support.hpp"
#include "app/run_support.hpp"
#include "engine/mpc/simulate.hpp"
#include "render/gl_api.hpp"
#include "render/linking.hpp"
#include "render/video.hpp"
#include "render/frame.hpp"
#include "render/views.hpp"

namespace egompc::app {

using namespace egompc::engine;
using namespace egompc::render;
namespace fs = std::filesystem;

namespace {

Trace preview_of(const Scene& s) {
  Trace t;
  t.scene = s;
  t.path.push_back(s.start);
  t.final_state = s.start;
  return t;
}

class GuiApp {
public:
  GuiApp(GlfwContext& ctx, Scene scene, std::optional<Trace> trace, std::string out, int view_w, int view_h)
      : ctx_(ctx), edit_(std::move(scene)), out_(std::move(out)), view_w_(view_w), view_h_(view_h) {
    if (trace) {
      trace_ = std::make_shared<Trace>(std::move(*trace));
      edit_ = trace_->scene;
    }
    imgui_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(imgui_);
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsLight();
    if (fs::exists(default_font_path()))
      ImGui::GetIO().Fonts->AddFontFromFileTTF(default_font_path(), 16.0f, nullptr, glyph_ranges());
    ImGui_ImplGlfw_InitForOpenGL(ctx_.window(), true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    renderer_ = std::make_unique<Renderer>(ctx_);  // its own ImGui context, on the same GL context
    ImGui::SetCurrentContext(imgui_);
    glGenTextures(1, &view_tex_);
  }

  ~GuiApp() {
    cancel_ = true;
    if (worker_.joinable()) worker_.join();
    ctx_.make_current();
    glDeleteTextures(1, &view_tex_);
    renderer_.reset();
    ImGui::SetCurrentContext(imgui_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext(imgui_);
  }

  // ------------------------------------------------------------ actions (UI and script alike)
  void start_run() {
    if (running_) {
      message_ = "a run is already going; Cancel it first";
      return;
    }
    if (!edit_.builtin_model()) {
      message_ = "not run: \"" + edit_.model.type + "\" is a model of your own; run the program that defines it";
      return;
    }
    try {
      edit_.validate();
    } catch (const InputError& e) {
      message_ = std::string("cannot run: ") + e.what();
      return;
    }
    if (worker_.joinable()) worker_.join();
    running_ = true;
    cancel_ = false;
    progress_ = 0;
    message_ = "running " + edit_.name + " ...";
    const Scene scene = edit_;
    worker_ = std::thread([this, scene] {
      try {
        Rng rng(scene.seed);
        SimulateHooks hooks;
        hooks.cancel = &cancel_;
        hooks.on_step = [this](const Trace& t) { progress_ = static_cast<int>(t.steps.size()); };
        Trace t = simulate(scene, rng, hooks);
        std::lock_guard<std::mutex> lock(mutex_);
        finished_ = std::move(t);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        run_error_ = e.what();
      }
      running_ = false;
    });
  }
  void cancel_run() { cancel_ = true; }

  void poll_worker() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) {
      const bool cancelled = finished_->summary.status == RunStatus::Cancelled;
      trace_ = std::make_shared<Trace>(std::move(*finished_));
      finished_.reset();
      edited_ = false;
      step_ = 0;
      iteration_ = -1;
      const auto& s = trace_->summary;
      message_ = (cancelled ? "cancelled after " : to_string(s.status) + " after ") + std::to_string(s.steps) +
                 " steps, closed-loop cost " + format_number(std::round(s.closed_loop_cost * 100) / 100);
      dirty_ = true;
    }
    if (!run_error_.empty()) {
      message_ = "run failed: " + run_error_ + " (the last good run is kept)";
      run_error_.clear();
    }
  }

  int steps() const { return trace_ && !edited_ ? static_cast<int>(trace_->steps.size()) : 0; }
  int iterations() const {
    if (steps() == 0) return 0;
    return static_cast<int>(trace_->steps[static_cast<std::size_t>(step_)].solve.iterations.size());
  }
  void set_step(int k) {
    step_ = std::clamp(k, 0, std::max(0, steps() - 1));
    iteration_ = -1;
    dirty_ = true;
  }
  void set_iteration(int i) {
    iteration_ = std::clamp(i, -1, iterations() - 1);
    dirty_ = true;
  }
  void scene_changed() {
    edited_ = true;
    dirty_ = true;
  }

  void press(const std::string& key) {
    if (key == "space") playing_ = !playing_;
    else if (key == "right") set_step(step_ + 1);
    else if (key == "left") set_step(step_ - 1);
    else if (key == "home") set_step(0);
    else if (key == "end") set_step(steps() - 1);
    else if (key == "ctrl+s") save_scene((fs::path(out_) / "scene.json").string());
    else if (key == "ctrl+e") export_frame((fs::path(out_) / "frame.png").string());
    else message_ = "unknown key \"" + key + "\"";
  }

  // A click on the map at world coordinates moves the goal there.
  void click_map(double x, double y) {
    const Eigen::Vector2d old = edit_.goal;
    edit_.goal = {x, y};
    try {
      edit_.validate();
      message_ = "goal moved to [" + format_number(std::round(x * 100) / 100) + ", " + format_number(std::round(y * 100) / 100) + "]; press Run";
      scene_changed();
    } catch (const InputError& e) {
      edit_.goal = old;
      message_ = std::string("goal not moved: ") + e.what();
    }
  }

  bool ensure_out() {
    try {
      prepare_output_folder(out_, "--out");
      return true;
    } catch (const InputError& e) {
      message_ = e.what();
      return false;
    }
  }
  void export_frame(const std::string& file) {
    if (!ensure_out()) return;
    refresh_view();
    try {
      write_png(view_, file);
      message_ = "wrote " + file;
    } catch (const InputError& e) {
      message_ = e.what();
    }
  }
  void save_scene(const std::string& file) {
    if (!ensure_out()) return;
    try {
      write_file_atomically(file, to_json(edit_).dump(2) + "\n");
      message_ = "wrote " + file;
    } catch (const InputError& e) {
      message_ = e.what();
    }
  }
  void save_trace_to(const std::string& file) {
    if (!trace_) return void(message_ = "nothing to save: no run yet");
    if (!ensure_out()) return;
    try {
      save_trace(*trace_, file);
      message_ = "wrote " + file;
    } catch (const InputError& e) {
      message_ = e.what();
    }
  }
  // A video is rendered one frame per window frame (advance_export), so the window stays live
  // while it is written; the trace and the view settings are held, so a re-run or a change of
  // slice meanwhile does not change it. The video
  // appears under its name only when complete (VideoWriter); cancelling removes the partial file.
  void export_video(const std::string& file) {
    if (steps() == 0) return void(message_ = "nothing to export: run the scene first");
    if (export_) return void(message_ = "an export is in progress: " + export_->file);
    if (!ensure_out()) return;
    try {
      export_.emplace(Export{std::make_unique<VideoWriter>(file, view_w_, view_h_, 6), current_layout(),
                             frame_spec(0, -1), trace_, 0, steps(), file});
      message_ = "exporting " + file + ": 0 of " + std::to_string(export_->total) + " frames";
    } catch (const InputError& e) {
      message_ = e.what();
    }
  }
  void advance_export() {
    if (!export_) return;
    try {
      Export& x = *export_;
      x.spec.step = x.next;
      x.video->add(render_frame(*renderer_, x.layout, *x.trace, x.spec, view_w_, view_h_));
      if (++x.next < x.total) {
        message_ = "exporting " + x.file + ": " + std::to_string(x.next) + " of " + std::to_string(x.total) + " frames";
        return;
      }
      x.video->finish();
      message_ = "wrote " + x.file + " (" + std::to_string(x.video->frames()) + " frames)";
    } catch (const InputError& e) {
      message_ = e.what();
    }
    export_.reset();
  }
  void cancel_export() {
    if (!export_) return;
    message_ = "export cancelled: " + export_->file + " not written";
    export_.reset();  // ~VideoWriter removes the partial video
  }

  // "set FIELD VALUE" of a script, the same fields the editor changes.
  void set_field(const std::string& field, const Json& v) {
    try {
      Scene s = edit_;
      if (field == "goal") s.goal = {json_vector(v, "goal")[0], json_vector(v, "goal")[1]};
      else if (field == "start") s.start = json_vector(v, "start");
      else if (field == "h") s.horizon.h = v.get<int>();
      else if (field == "delta") s.horizon.delta = json_number(v, "delta");
      else if (field == "seed") s.seed = v.get<std::uint64_t>();
      else if (field == "solver") s.solver.type = v.get<std::string>();
      else if (field == "mode") s.solver.mode = v.get<std::string>(), s.solver.ego = ego_preset(s.solver.mode);
      else if (field == "iterations") s.solver.ego.iterations = v.get<int>();
      else if (field == "lower") s.controls.lo = json_vector(v, "lower");
      else if (field == "upper") s.controls.hi = json_vector(v, "upper");
      else if (field == "dims") {
        dim_x_ = v[0].get<int>();
        dim_y_ = v[1].get<int>();
        dirty_ = true;
        return;
      } else if (field == "layout") {
        layout_ = v.get<std::string>();
        dirty_ = true;
        return;
      } else if (field == "layers") {  // e.g. ["mean", "truth"]
        for (int k = 0; k < 4; ++k)
          show_layer_[k] = std::any_of(v.begin(), v.end(), [&](const Json& x) { return x.get<std::string>() == to_string(kSliceLayers[k]); });
        dirty_ = true;
        return;
      } else if (field == "colormap") {
        colormap_ = v.get<std::string>();
        dirty_ = true;
        return;
      } else if (field == "ei_scale") {
        ei_scale_ = v.get<std::string>();
        dirty_ = true;
        return;
      } else if (field == "partial_samples") {
        partial_samples_ = v.get<int>();
        dirty_ = true;
        return;
      } else {
        message_ = "unknown field \"" + field + "\"";
        return;
      }
      s.validate();
      edit_ = s;
      scene_changed();
    } catch (const std::exception& e) {
      message_ = "not applied: " + std::string(e.what());  // an invalid edit never replaces the last good scene
    }
  }

  // ------------------------------------------------------------ drawing
  // The named layout; the dashboard's right side shows the layers ticked in the View section
  // (and the convergence plot), two columns.
  Layout current_layout() const {
    Layout L = layout_by_name_or_file(layout_);
    if (layout_ != "dashboard") return L;
    std::vector<Panel> right;
    for (int k = 0; k < 4; ++k)
      if (show_layer_[k]) {
        Panel p;
        p.view = View::Slice;
        p.layer = kSliceLayers[k];
        right.push_back(p);
      }
    Panel conv;
    conv.view = View::Convergence;
    right.push_back(conv);
    // Keep the map and the controls; the slices and the convergence plot are laid out anew.
    L.panels.erase(std::remove_if(L.panels.begin(), L.panels.end(),
                                  [](const Panel& p) { return p.view == View::Slice || p.view == View::Convergence; }),
                   L.panels.end());
    const int rows = (static_cast<int>(right.size()) + 1) / 2;
    for (std::size_t i = 0; i < right.size(); ++i) {
      Panel p = right[i];
      p.x = 0.36f + 0.32f * static_cast<float>(i % 2);
      p.w = 0.32f;
      p.y = static_cast<float>(i / 2) / rows;
      p.h = 1.0f / rows;
      L.panels.push_back(p);
    }
    return L;
  }

  FrameSpec frame_spec(int step, int iteration) const {
    FrameSpec f;
    f.step = step;
    f.iteration = iteration;
    f.dim_x = dim_x_;
    f.dim_y = dim_y_;
    f.colormap = colormap_;
    f.ei_scale = ei_scale_;
    f.partial_samples = partial_samples_;
    return f;
  }

  void refresh_view() {
    const Trace& shown = shown_trace();
    try {
      const int d = shown.scene.decision_dim();
      if (d > 1 && (dim_x_ >= d || dim_y_ >= d || dim_x_ == dim_y_)) dim_x_ = 0, dim_y_ = 1;
      view_ = render_frame(*renderer_, current_layout(), shown, frame_spec(step_, iteration_), view_w_, view_h_, nullptr, &hits_);
      plans_ = hits_.map ? plan_paths(shown, hits_.step) : std::vector<PlanPath>{};  // the hover's plans on the map
    } catch (const std::exception& e) {
      message_ = std::string("cannot draw: ") + e.what();
    }
    ImGui::SetCurrentContext(imgui_);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindTexture(GL_TEXTURE_2D, view_tex_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, view_.width, view_.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, view_.rgba.data());
    dirty_ = false;
  }

  void draw_ui() {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    const float side = 330.0f, bottom = 92.0f;
    ImGui::SetNextWindowPos(vp->Pos);
    ImGui::SetNextWindowSize({side, vp->Size.y});
    ImGui::Begin("egompc", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    scene_editor();
    ImGui::End();

    ImGui::SetNextWindowPos({vp->Pos.x + side, vp->Pos.y});
    ImGui::SetNextWindowSize({vp->Size.x - side, vp->Size.y - bottom});
    ImGui::Begin("view", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float scale = std::min(avail.x / view_w_, avail.y / view_h_);
    const ImVec2 size{view_w_ * scale, view_h_ * scale};
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    view_origin_ = origin;
    view_scale_ = scale;
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(view_tex_)), size);
    const ImVec2 m = ImGui::GetMousePos();
    const float fx = (m.x - origin.x) / scale, fy = (m.y - origin.y) / scale;
    if (ImGui::IsItemHovered() && drag_.kind == Drag::None) hover(fx, fy);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) press_map(fx, fy);
    if (drag_.kind != Drag::None && ImGui::IsMouseDown(ImGuiMouseButton_Left)) drag_map(fx, fy);
    if (drag_.kind != Drag::None && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) release_map(fx, fy);
    ImGui::End();

    ImGui::SetNextWindowPos({vp->Pos.x + side, vp->Pos.y + vp->Size.y - bottom});
    ImGui::SetNextWindowSize({vp->Size.x - side, bottom});
    ImGui::Begin("timeline", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    timeline();
    ImGui::End();
  }

  // The link between the decision space and the map: a point on a slice is a plan, drawn as its
  // predicted path on the map; a plan's path under the mouse on the map marks its coordinates on
  // every slice (render/linking.hpp). Drawn over the frame's image, so the frame is not redrawn.
  void hover(float fx, float fy) {
    const Trace& shown = shown_trace();
    const auto h = hover_at(shown, hits_, plans_, fx, fy);
    if (!h) return;
    draw_hover(*ImGui::GetWindowDrawList(), hits_, *h, view_origin_, view_scale_);
    std::string u;
    for (Eigen::Index j = 0; j < h->u.size() && j < 8; ++j) u += (j ? ", " : "") + format_value("%.3g", h->u[j]);
    if (h->u.size() > 8) u += ", ...";
    const char* kinds[] = {"plan evaluated", "EI point", "plan applied"};
    const std::string what = h->plan < 0 ? "plan at this point of the slice"
                                         : kinds[std::clamp(plans_[static_cast<std::size_t>(h->plan)].kind, 0, 2)];
    ImGui::SetTooltip("%s\nu_h = [%s]\ncost %s", what.c_str(), u.c_str(),
                      std::isfinite(h->cost) ? format_value("%.6g", h->cost).c_str() : "(a user's cost: not in the trace)");
  }

  // Frame pixel -> world point on the map panel (none outside it); px_per_m: its scale.
  std::optional<Eigen::Vector2d> frame_to_world(float fx, float fy, double* px_per_m = nullptr) {
    const auto& m = hits_.map;  // the map (or plans) panel as the frame on screen drew it
    if (!m || !m->contains(fx, fy)) return std::nullopt;
    if (px_per_m) *px_per_m = m->area.w / (m->x1 - m->x0);
    return m->data(fx, fy);
  }
  // The run on screen, or (before a run, or after an edit) a preview of the edited scene; by
  // reference, since this is asked on every redraw and mouse move.
  const Trace& shown_trace() {
    if (trace_ && !edited_) return *trace_;
    preview_ = preview_of(edit_);
    return preview_;
  }

  // Press on the map: on a box corner, a disk's rim or a polygon's vertex, reshape; inside a
  // zone, move it; elsewhere, the release moves the goal.
  void press_map(float fx, float fy) {
    double scale = 1.0;
    const auto w = frame_to_world(fx, fy, &scale);
    if (!w) return;
    const double grab = 8.0 / scale;  // 8 pixels, in metres
    drag_ = Drag{};
    drag_.from = *w;
    for (int i = static_cast<int>(edit_.zones.size()) - 1; i >= 0 && drag_.kind == Drag::None; --i) {
      const Zone& z = edit_.zones[static_cast<std::size_t>(i)];
      if (z.shape == Zone::Shape::Box) {
        const Eigen::Vector2d c[4] = {z.lo, {z.hi.x(), z.lo.y()}, z.hi, {z.lo.x(), z.hi.y()}};
        for (int k = 0; k < 4; ++k)
          if ((c[k] - *w).norm() < grab) drag_.kind = Drag::Corner, drag_.corner = k;
      } else if (z.shape == Zone::Shape::Disk && std::abs((z.center - *w).norm() - z.radius) < grab) {
        drag_.kind = Drag::Radius;
      } else if (z.shape == Zone::Shape::Polygon) {
        for (std::size_t k = 0; k < z.vertices.size(); ++k)
          if ((z.vertices[k] - *w).norm() < grab) drag_.kind = Drag::Vertex, drag_.corner = static_cast<int>(k);
      }
      if (drag_.kind == Drag::None && z.contains(*w)) drag_.kind = Drag::Move;
      if (drag_.kind != Drag::None) drag_.zone = i, drag_.original = z;
    }
    if (drag_.kind == Drag::None) drag_.kind = Drag::Goal;
  }
  void drag_map(float fx, float fy) {
    const auto w = frame_to_world(fx, fy);
    if (!w || drag_.kind == Drag::Goal) return;
    Zone z = drag_.original;
    const Eigen::Vector2d d = *w - drag_.from;
    if (drag_.kind == Drag::Move) {
      z.lo += d, z.hi += d, z.center += d;
      for (auto& v : z.vertices) v += d;
    } else if (drag_.kind == Drag::Radius) {
      z.radius = std::max(0.1, (*w - z.center).norm());
    } else if (drag_.kind == Drag::Vertex) {  // the dragged vertex follows the mouse
      z.vertices[static_cast<std::size_t>(drag_.corner)] = *w;
    } else {  // the dragged corner follows the mouse, the opposite one stays
      const Eigen::Vector2d opposite = drag_.corner == 0 ? z.hi : drag_.corner == 1 ? Eigen::Vector2d(z.lo.x(), z.hi.y())
                                       : drag_.corner == 2 ? z.lo : Eigen::Vector2d(z.hi.x(), z.lo.y());
      z.lo = opposite.cwiseMin(*w);
      z.hi = opposite.cwiseMax(*w);
    }
    try_zone(static_cast<std::size_t>(drag_.zone), z);  // an invalid shape (over the start, say) is refused
  }
  void release_map(float fx, float fy) {
    const auto w = frame_to_world(fx, fy);
    if (drag_.kind == Drag::Goal && w) click_map(w->x(), w->y());
    drag_ = Drag{};
  }
  // Script: the window pixel where the map shows world point (x, y), printed for external drivers.
  void locate(double x, double y, bool on_slice = false) {
    if (on_slice) {  // (x, y): coordinates of u_h on the first 2-D slice panel
      for (const SliceRegion& s : hits_.slices) {
        if (s.dim_y < 0) continue;
        const ImVec2 q = s.axes.px(x, y);
        std::printf("locate slice %g %g: window pixel %d %d\n", x, y, static_cast<int>(std::lround(view_origin_.x + q.x * view_scale_)),
                    static_cast<int>(std::lround(view_origin_.y + q.y * view_scale_)));
        std::fflush(stdout);
        return;
      }
      return void(message_ = "the layout has no 2-D slice");
    }
    const auto& m = hits_.map;
    if (!m) return void(message_ = "the layout has no map");
    const ImVec2 q = m->px(x, y);
    std::printf("locate %g %g: window pixel %d %d\n", x, y, static_cast<int>(std::lround(view_origin_.x + q.x * view_scale_)),
                static_cast<int>(std::lround(view_origin_.y + q.y * view_scale_)));
    std::fflush(stdout);
  }

  // Script: move zone i so that its centre is at `to` (the same path as a mouse drag).
  void drag_zone(int i, const Eigen::Vector2d& to) {
    if (i < 0 || i >= static_cast<int>(edit_.zones.size())) return void(message_ = "no zone " + std::to_string(i));
    Zone z = edit_.zones[static_cast<std::size_t>(i)];
    const Eigen::Vector2d c = z.shape == Zone::Shape::Box ? Eigen::Vector2d(0.5 * (z.lo + z.hi)) : z.center;
    const Eigen::Vector2d d = to - c;
    z.lo += d, z.hi += d, z.center += d;
    for (auto& v : z.vertices) v += d;
    try_zone(static_cast<std::size_t>(i), z);
  }

  // Script: move vertex k of polygon zone i to `to` (what dragging the vertex does).
  void drag_vertex(int i, int k, const Eigen::Vector2d& to) {
    if (i < 0 || i >= static_cast<int>(edit_.zones.size())) return void(message_ = "no zone " + std::to_string(i));
    Zone z = edit_.zones[static_cast<std::size_t>(i)];
    if (z.shape != Zone::Shape::Polygon || k < 0 || k >= static_cast<int>(z.vertices.size()))
      return void(message_ = "zone " + std::to_string(i) + " has no vertex " + std::to_string(k));
    z.vertices[static_cast<std::size_t>(k)] = to;
    try_zone(static_cast<std::size_t>(i), z);
  }

  // A trace of a user's own model: what it is, read-only. Its model and cost live in the
  // program that made it, so the window can show and export it but not re-run it.
  void user_problem_panel() {
    if (!trace_) return;
    const TraceInfo& info = trace_->info;
    if (ImGui::CollapsingHeader("Problem (your own model)", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::TextWrapped("model \"%s\", cost \"%s\"", info.model.c_str(), info.cost.c_str());
      for (std::size_t i = 0; i < info.states.size() && i < static_cast<std::size_t>(edit_.start.size()); ++i)
        ImGui::Text("start %s = %.3f %s", info.states[i].name.c_str(), edit_.start[static_cast<Eigen::Index>(i)],
                    info.states[i].unit.c_str());
      for (std::size_t j = 0; j < info.controls.size(); ++j)
        ImGui::Text("%s in [%.3f, %.3f] %s", info.controls[j].name.c_str(), edit_.controls.lo[static_cast<Eigen::Index>(j)],
                    edit_.controls.hi[static_cast<Eigen::Index>(j)], info.controls[j].unit.c_str());
      ImGui::Text("h = %d, delta = %.3f s, %zu zone(s)", edit_.horizon.h, edit_.horizon.delta, edit_.zones.size());
      ImGui::TextWrapped("View and export only: to re-run it, run the program that defines the model.");
    }
  }

  void scene_editor() {
    ImGui::PushItemWidth(-118.0f);  // room for the labels
    ImGui::TextWrapped("%s", edit_.name.empty() ? "(unnamed scene)" : edit_.name.c_str());
    if (!edit_.builtin_model()) {
      user_problem_panel();
    } else {
    if (ImGui::CollapsingHeader("Vehicle and goal", ImGuiTreeNodeFlags_DefaultOpen)) {
      double st[3] = {edit_.start[0], edit_.start[1], edit_.start[2]};
      if (ImGui::InputScalarN("start x,y,\u03B8", ImGuiDataType_Double, st, 3, nullptr, nullptr, "%.3f"))
        set_field("start", Json{st[0], st[1], st[2]});
      double g[2] = {edit_.goal.x(), edit_.goal.y()};
      if (ImGui::InputScalarN("goal (or click)", ImGuiDataType_Double, g, 2, nullptr, nullptr, "%.2f"))
        set_field("goal", Json{g[0], g[1]});
      Json lo = vector_to_json(edit_.controls.lo), hi = vector_to_json(edit_.controls.hi);
      double l0 = edit_.controls.lo[0], h0 = edit_.controls.hi[0];
      if (ImGui::InputDouble("\u03C9 lower", &l0, 0.1, 0.5, "%.3f")) lo[0] = l0, set_field("lower", lo);
      if (ImGui::InputDouble("\u03C9 upper", &h0, 0.1, 0.5, "%.3f")) hi[0] = h0, set_field("upper", hi);
    }
    if (ImGui::CollapsingHeader("Horizon and solver", ImGuiTreeNodeFlags_DefaultOpen)) {
      int h = edit_.horizon.h;
      if (ImGui::InputInt("h (steps)", &h)) set_field("h", h);
      double delta = edit_.horizon.delta;
      if (ImGui::InputDouble("delta (s)", &delta, 0.05, 0.25, "%.3f")) set_field("delta", delta);
      const std::vector<std::string>& types = solver_types();  // the scene reader's list
      int ti = static_cast<int>(std::find(types.begin(), types.end(), edit_.solver.type) - types.begin());
      if (ImGui::Combo(
              "solver", &ti,
              [](void* data, int k, const char** out) {
                *out = (*static_cast<const std::vector<std::string>*>(data))[static_cast<std::size_t>(k)].c_str();
                return true;
              },
              const_cast<std::vector<std::string>*>(&types), static_cast<int>(types.size())))
        set_field("solver", types[static_cast<std::size_t>(ti)]);
      int mode = edit_.solver.mode == "ml" ? 1 : 0;
      if (ImGui::Combo("EGO mode", &mode, "paper\0ml\0")) set_field("mode", mode ? "ml" : "paper");
      int iters = edit_.solver.ego.iterations;
      if (ImGui::InputInt("EI iterations", &iters)) set_field("iterations", iters);
      int seed = static_cast<int>(edit_.seed);
      if (ImGui::InputInt("seed", &seed) && seed >= 0) set_field("seed", seed);
    }
    if (ImGui::CollapsingHeader("Zones", ImGuiTreeNodeFlags_DefaultOpen)) {
      for (std::size_t i = 0; i < edit_.zones.size(); ++i) {
        Zone& z = edit_.zones[i];
        ImGui::PushID(static_cast<int>(i));
        if (ImGui::SmallButton("delete")) {
          edit_.zones.erase(edit_.zones.begin() + static_cast<std::ptrdiff_t>(i));
          scene_changed();
          ImGui::PopID();
          break;
        }
        ImGui::SameLine();
        bool changed = false;
        if (z.shape == Zone::Shape::Box) {
          double lo[2] = {z.lo.x(), z.lo.y()}, hi[2] = {z.hi.x(), z.hi.y()};
          ImGui::TextUnformatted("box");
          const bool a = ImGui::InputScalarN("min x,y", ImGuiDataType_Double, lo, 2, nullptr, nullptr, "%.2f");
          const bool b = ImGui::InputScalarN("max x,y", ImGuiDataType_Double, hi, 2, nullptr, nullptr, "%.2f");
          if (a || b) {
            Zone nz = z;
            nz.lo = {lo[0], lo[1]};
            nz.hi = {hi[0], hi[1]};
            changed = try_zone(i, nz);
          }
        } else if (z.shape == Zone::Shape::Disk) {
          double c[3] = {z.center.x(), z.center.y(), z.radius};
          ImGui::TextUnformatted("disk");
          if (ImGui::InputScalarN("x, y, r", ImGuiDataType_Double, c, 3, nullptr, nullptr, "%.2f")) {
            Zone nz = z;
            nz.center = {c[0], c[1]};
            nz.radius = c[2];
            changed = try_zone(i, nz);
          }
        } else {
          ImGui::Text("polygon, %zu vertices", z.vertices.size());
        }
        (void)changed;
        ImGui::PopID();
      }
      if (ImGui::Button("add a box zone")) {
        Zone z;
        z.lo = {edit_.goal.x() - 6, edit_.goal.y() - 8};
        z.hi = {edit_.goal.x() - 3, edit_.goal.y() - 5};
        add_zone(z);
      }
      ImGui::SameLine();
      if (ImGui::Button("add a disk")) {
        Zone z;
        z.shape = Zone::Shape::Disk;
        z.center = 0.5 * (edit_.goal + Eigen::Vector2d(edit_.start[0], edit_.start[1]));
        z.radius = 2.0;
        add_zone(z);
      }
    }
    ImGui::Separator();
    if (!running_) {
      if (ImGui::Button(trace_ ? "Re-run" : "Run", {140, 0})) start_run();
    } else {
      const float frac = static_cast<float>(progress_) / std::max(1, edit_.stop.max_steps);
      ImGui::ProgressBar(frac, {140, 0}, (std::to_string(progress_.load()) + " steps").c_str());
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) cancel_run();
    }
    }  // built-in model
    if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
      const int d = edit_.decision_dim();
      int dx = dim_x_, dy = dim_y_;
      if (ImGui::SliderInt("slice x (u_h)", &dx, 0, std::max(0, d - 1)) && dx != dy) dim_x_ = dx, dirty_ = true;
      if (d > 1 && ImGui::SliderInt("slice y (u_h)", &dy, 0, d - 1) && dx != dy) dim_y_ = dy, dirty_ = true;
      // The named layouts, from the one list render/views.hpp keeps.
      static const std::vector<std::string> names = layout_names();
      std::vector<const char*> layouts;
      for (const auto& n : names) layouts.push_back(n.c_str());
      int li = static_cast<int>(std::find(names.begin(), names.end(), layout_) - names.begin());
      if (ImGui::Combo("layout", &li, layouts.data(), static_cast<int>(layouts.size()))) layout_ = names[static_cast<std::size_t>(li)], dirty_ = true;
      if (layout_ == "dashboard") {
        ImGui::TextUnformatted("slices:");
        const char* names[4] = {"mean", "std", "true cost", "EI"};
        for (int k = 0; k < 4; ++k) {
          ImGui::SameLine();
          if (ImGui::Checkbox(names[k], &show_layer_[k])) dirty_ = true;
        }
      }
      const char* cmaps[] = {"default", "viridis", "magma", "diverging"};
      int ci = colormap_.empty() ? 0 : static_cast<int>(std::find(std::begin(cmaps), std::end(cmaps), colormap_) - std::begin(cmaps));
      if (ImGui::Combo("colormap", &ci, cmaps, 4)) colormap_ = ci == 0 ? "" : cmaps[ci], dirty_ = true;
      const char* scales[] = {"auto", "linear", "log"};
      int si = static_cast<int>(std::find(std::begin(scales), std::end(scales), ei_scale_) - std::begin(scales));
      if (ImGui::Combo("EI scale", &si, scales, 3)) ei_scale_ = scales[si], dirty_ = true;
      // Partial dependence: the slices averaged over samples of the other coordinates (0: exact slices).
      bool pd = partial_samples_ > 0;
      if (ImGui::Checkbox("partial dependence", &pd)) partial_samples_ = pd ? 64 : 0, dirty_ = true;
      if (pd) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90);
        int n = partial_samples_;
        if (ImGui::InputInt("samples", &n, 16, 64, ImGuiInputTextFlags_EnterReturnsTrue))
          partial_samples_ = std::clamp(n, 1, kMaxPartialSamples), dirty_ = true;
      }
    }
    if (ImGui::CollapsingHeader("Export", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::TextDisabled("into %s/", out_.c_str());
      if (ImGui::Button("frame PNG (Ctrl+E)")) export_frame((fs::path(out_) / "frame.png").string());
      if (export_) {  // on a line of its own: the bar and its button
        ImGui::ProgressBar(static_cast<float>(export_->next) / static_cast<float>(std::max(1, export_->total)), {120, 0});
        ImGui::SameLine();
        if (ImGui::Button("cancel export")) cancel_export();
      } else {
        ImGui::SameLine();
        if (ImGui::Button("run MP4")) export_video((fs::path(out_) / "run.mp4").string());
        ImGui::SameLine();
        if (ImGui::Button("GIF")) export_video((fs::path(out_) / "run.gif").string());
      }
      if (ImGui::Button("scene JSON (Ctrl+S)")) save_scene((fs::path(out_) / "scene.json").string());
      ImGui::SameLine();
      if (ImGui::Button("trace JSON")) save_trace_to((fs::path(out_) / "trace.jsonl").string());
    }
    ImGui::Separator();
    ImGui::TextWrapped("%s", message_.c_str());
    ImGui::PopItemWidth();
  }

  bool try_zone(std::size_t i, const Zone& z) {
    Scene s = edit_;
    s.zones[i] = z;
    try {
      s.validate();
      edit_ = s;
      scene_changed();
      return true;
    } catch (const InputError& e) {
      message_ = std::string("not applied: ") + e.what();
      return false;
    }
  }
  void add_zone(const Zone& z) {
    Scene s = edit_;
    s.zones.push_back(z);
    try {
      s.validate();
      edit_ = s;
      if (edit_.cost.zone < 100) edit_.cost.zone = 1e4;  // eq. 17's weight of 1 changes nothing
      scene_changed();
    } catch (const InputError& e) {
      message_ = std::string("zone not added: ") + e.what();
    }
  }

  void timeline() {
    if (ImGui::Button(playing_ ? "Pause" : "Play")) playing_ = !playing_;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(140);
    ImGui::SliderFloat("steps/s", &speed_, 0.5f, 20.0f, "%.1f");
    ImGui::SameLine();
    ImGui::TextDisabled("space: play   left/right: step   Home/End   Ctrl+S   Ctrl+E");
    int k = step_;
    ImGui::SetNextItemWidth(-1);
    if (ImGui::SliderInt("##step", &k, 0, std::max(0, steps() - 1), steps() ? "step %d" : "no run yet")) set_step(k);
    // Counted from 1, as in the frame's header.
    int it = (iteration_ < 0 ? iterations() - 1 : iteration_) + 1;
    ImGui::SetNextItemWidth(-1);
    const std::string fmt = iterations() ? "EGO iteration %d of " + std::to_string(iterations()) : std::string("no EGO iterations");
    if (ImGui::SliderInt("##iteration", &it, 1, std::max(1, iterations()), fmt.c_str())) set_iteration(it - 1);
  }

  void handle_keys() {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE)) press("space");
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) press("right");
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) press("left");
    if (ImGui::IsKeyPressed(GLFW_KEY_HOME)) press("home");
    if (ImGui::IsKeyPressed(GLFW_KEY_END)) press("end");
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S)) press("ctrl+s");
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_E)) press("ctrl+e");
  }

  // ------------------------------------------------------------ script and main loop
  // One action per frame; "wait" holds until the run in progress ends.
  bool script_step() {
    if (script_pos_ >= script_.size()) return !export_;
    const Json& a = script_[script_pos_];
    const std::string what = a.value("action", "");
    // An export_video holds the script until the video is written, but for the actions that
    // watch the window live meanwhile (sleep, screenshot) and cancel_export.
    if (export_ && what != "sleep" && what != "screenshot" && what != "cancel_export") return false;
    if (what == "sleep") {  // keep the window live (for an external driver such as xdotool)
      if (sleep_until_ == std::chrono::steady_clock::time_point{})
        sleep_until_ = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(1000 * a.value("seconds", 1.0)));
      if (std::chrono::steady_clock::now() < sleep_until_) return false;
      sleep_until_ = {};
      ++script_pos_;
      return false;
    }
    if (what == "wait") {
      if (running_ || finished_pending()) return false;
      ++script_pos_;
      return false;
    }
    ++script_pos_;
    if (what == "set") set_field(a.at("field").get<std::string>(), a.at("value"));
    else if (what == "run") start_run();
    else if (what == "cancel") cancel_run();
    else if (what == "key") press(a.at("key").get<std::string>());
    else if (what == "step") set_step(a.at("value").get<int>());
    else if (what == "iteration") set_iteration(a.at("value").get<int>());
    else if (what == "click_map") click_map(a.at("x").get<double>(), a.at("y").get<double>());
    else if (what == "locate") locate(a.at("x").get<double>(), a.at("y").get<double>(), a.value("slice", false));
    else if (what == "drag_zone") drag_zone(a.at("zone").get<int>(), {a.at("to")[0].get<double>(), a.at("to")[1].get<double>()});
    else if (what == "drag_vertex")
      drag_vertex(a.at("zone").get<int>(), a.at("vertex").get<int>(), {a.at("to")[0].get<double>(), a.at("to")[1].get<double>()});
    else if (what == "export_png") export_frame(a.at("file").get<std::string>());
    else if (what == "export_video") export_video(a.at("file").get<std::string>());
    else if (what == "cancel_export") cancel_export();
    else if (what == "save_scene") save_scene(a.at("file").get<std::string>());
    else if (what == "save_trace") save_trace_to(a.at("file").get<std::string>());
    else if (what == "screenshot") screenshot_file_ = a.at("file").get<std::string>();
    else if (what == "quit") quit_ = true;
    else if (what == "measure_fps") measure_frames_ = a.value("frames", 60), measure_start_ = std::chrono::steady_clock::now(), measured_ = 0;
    else message_ = "script: unknown action \"" + what + "\"";
    return false;
  }
  bool finished_pending() {
    std::lock_guard<std::mutex> lock(mutex_);
    return finished_.has_value();
  }

  void write_screenshot(const std::string& file) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(ctx_.window(), &w, &h);
    glReadBuffer(GL_BACK);
    Image img = read_back(w, h);
    for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
    try {
      write_png(img, file);
    } catch (const InputError& e) {
      message_ = e.what();
    }
  }

  int run(const Json& script, const std::string& screenshot_at_end) {
    script_ = script.is_array() ? script : Json::array();
    dirty_ = true;
    auto last = std::chrono::steady_clock::now();
    double play_acc = 0.0;
    int frames_after_script = 0;
    while (!glfwWindowShouldClose(ctx_.window()) && !quit_) {
      glfwPollEvents();
      poll_worker();
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      if (playing_ && steps() > 0) {
        play_acc += dt * speed_;
        while (play_acc >= 1.0) {
          play_acc -= 1.0;
          set_step(step_ + 1 >= steps() ? 0 : step_ + 1);
        }
      }
      const bool script_done = measure_frames_ > 0 ? false : script_step();
      if (measure_frames_ > 0) {  // the worst case: the dashboard redrawn every frame, at the next step
        set_step(steps() ? (step_ + 1) % steps() : 0);
        if (++measured_ == measure_frames_) {
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - measure_start_).count();
          std::printf("gui: %d frames, dashboard %dx%d redrawn every frame, window %s: %.1f frames/s\n", measured_, view_w_,
                      view_h_, ctx_.renderer().c_str(), measured_ / s);
          std::fflush(stdout);
          measure_frames_ = 0;
        }
      }
      advance_export();
      if (dirty_) refresh_view();
      ImGui::SetCurrentContext(imgui_);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      draw_ui();
      handle_keys();
      ImGui::Render();
      int w = 0, h = 0;
      glfwGetFramebufferSize(ctx_.window(), &w, &h);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, w, h);
      glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (!screenshot_file_.empty()) {
        write_screenshot(screenshot_file_);
        screenshot_file_.clear();
      }
      if (script_done && !script_.empty() && ++frames_after_script > 2) {
        if (!screenshot_at_end.empty()) write_screenshot(screenshot_at_end);
        break;  // a scripted session ends when its script does
      }
      glfwSwapBuffers(ctx_.window());
      if (script_.empty() && !running_ && !playing_ && !export_) glfwWaitEventsTimeout(0.05);  // idle: do not spin
    }
    if (script_.empty() && !screenshot_at_end.empty()) write_screenshot(screenshot_at_end);
    return 0;
  }

private:
  GlfwContext& ctx_;
  Scene edit_;
  std::shared_ptr<Trace> trace_;
  struct Export {  // what was shown when the export started: layout, slice settings, trace
    std::unique_ptr<VideoWriter> video;
    Layout layout;
    FrameSpec spec;
    std::shared_ptr<const Trace> trace;
    int next = 0, total = 0;
    std::string file;
  };
  std::optional<Export> export_;
  Trace preview_;
  bool edited_ = false;
  std::string out_;
  int view_w_, view_h_;
  ImGuiContext* imgui_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
  unsigned view_tex_ = 0;
  Image view_;
  bool dirty_ = true;
  int step_ = 0, iteration_ = -1, dim_x_ = 0, dim_y_ = 1;
  std::string layout_ = "dashboard";
  std::string colormap_;
  std::string ei_scale_ = "auto";
  int partial_samples_ = 0;
  FrameHits hits_;               // where the frame on screen shows what (hover)
  std::vector<PlanPath> plans_;  // the shown step's plans on the map
  bool show_layer_[4] = {true, true, false, true};  // mean, std, true cost, EI
  struct Drag {
    enum Kind { None, Goal, Move, Corner, Radius, Vertex } kind = None;
    int zone = -1, corner = 0;  // corner: a box's corner (0..3) or a polygon's vertex
    Eigen::Vector2d from{0, 0};
    Zone original;
  } drag_;
  bool playing_ = false;
  float speed_ = 4.0f;
  std::string message_ = "edit the scene, then Run";
  std::thread worker_;
  std::atomic<bool> running_{false}, cancel_{false};
  std::atomic<int> progress_{0};
  std::mutex mutex_;
  std::optional<Trace> finished_;
  std::string run_error_;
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

}  // namespace

int gui_command(int argc, char** argv, int first) {
  Args args("egompc gui [SCENE.json | TRACE.json] [flags]",
            "The views of egompc render in a window, with a scene editor (start, goal - also by a\n"
            "click on the map -, control bounds, h, delta, solver, zones, seed), runs in the\n"
            "background with progress and Cancel, a timeline with step and EGO-iteration\n"
            "scrubbers, and export of the frame, the run, the scene and the trace.\n"
            "Keys: space play/pause, left/right one step, Home/End, Ctrl+S save the scene,\n"
            "Ctrl+E export the frame.",
            {{"--out", "DIR", "folder for exports (default out/gui)"},
             {"--size", "WxH", "window size (default 1600x900)"},
             {"--script", "FILE", "play a JSON list of UI actions, then exit (for tests and demos)"},
             {"--screenshot", "FILE", "write the window's pixels to FILE.png when the session ends"}},
            0, 1);
  if (!args.parse(argc, argv, first)) return 0;
  int w = 1600, h = 900;
  if (args.has("--size")) std::tie(w, h) = parse_size(args.value("--size"), "--size");
  Json script = Json::array();
  if (args.has("--script")) {
    script = read_json_file(args.value("--script"));
    validate_script(script, args.value("--script"));
  }
  Scene scene = default_scene();
  std::optional<Trace> trace;
  if (!args.positional().empty()) {
    const std::string file = args.positional()[0];
    const Json j = read_json_file(file);
    if (j.is_object() && j.contains("format")) trace = load_trace(file);
    else scene = load_scene(file);
  }
  if (const std::string why = display_problem(); !why.empty())
    throw InputError("gui", why + "; use 'egompc render' to draw frames without a window");
  std::unique_ptr<GlfwContext> ctx;
  try {
    ctx = std::make_unique<GlfwContext>(w, h, "egompc");
  } catch (const RenderError& e) {
    throw InputError("gui", std::string(e.what()) + "; use 'egompc render' to draw frames without a window");
  }
  // The views are drawn at the window's size less the side panel and the timeline.
  const int vw = std::max(640, (w - 340) / 2 * 2), vh = std::max(360, (h - 100) / 2 * 2);
  GuiApp app(*ctx, scene, std::move(trace), args.value("--out", "out/gui"), vw, vh);
  return app.run(script, args.value("--screenshot", ""));
}

}  // namespace egompc::app
