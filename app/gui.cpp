// `egompc gui`: the views of `egompc render` in a window, with a scene editor, runs in a
// background thread (RunJob), a timeline, and export (VideoExport). The panels are the very
// pixels render_frame draws offscreen (on this window's GL context), so what you see is what you
// export. After MuJoCo's `simulate`: every widget, key, mouse drag and script line emits one
// Action (a JSON object, the script's own form), queued and applied by one function, apply(),
// at the start of the next frame; the fields they set are app/gui_fields.hpp's one list.
#include "render/gl_api.hpp"
#define GLFW_INCLUDE_NONE  // our GL declarations come from render/gl_api.hpp
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/gui_app.hpp"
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
namespace window {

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

}  // namespace

Json action(const std::string& what, Json args) {
  args["action"] = what;
  return args;
}

std::string options_prefix(const SolverSpec& solver) {
  const auto kind = solver.kind();
  if (!kind) return "solver." + solver.type;
  switch (*kind) {
    case SolverKind::Ego:
    case SolverKind::Random: return "solver.ego";
    case SolverKind::Grid:
    case SolverKind::Multistart:
    case SolverKind::Reference: return "solver.reference";
    default: return "solver." + to_string(*kind);
  }
}

GuiApp::GuiApp(GlfwContext& ctx, Scene scene, std::optional<Trace> trace, std::string out, int view_w, int view_h)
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

GuiApp::~GuiApp() {
  job_.reset();  // cancels and joins the run in progress
  export_.reset();
  ctx_.make_current();
  glDeleteTextures(1, &view_tex_);
  renderer_.reset();
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(imgui_);
}

void GuiApp::emit_set(const std::string& field, Json value) {
  emit(action("set", {{"field", field}, {"value", std::move(value)}}));
}

void GuiApp::apply_pending() {
  while (!pending_.empty()) {
    const Json a = std::move(pending_.front());
    pending_.pop_front();
    apply(a);
  }
}

void GuiApp::apply(const Json& a) {
  const std::string what = a.value("action", "");
  const auto point = [&](const char* key) { return Eigen::Vector2d(a.at(key)[0].get<double>(), a.at(key)[1].get<double>()); };
  if (what == "set") set_field(a.at("field").get<std::string>(), a.at("value"));
  else if (what == "run") start_run();
  else if (what == "cancel") job_->cancel();
  else if (what == "key") press(a.at("key").get<std::string>());
  else if (what == "step") set_step(a.at("value").get<int>());
  else if (what == "iteration") set_iteration(a.at("value").get<int>());
  else if (what == "click_map") click_map(a.at("x").get<double>(), a.at("y").get<double>());
  else if (what == "locate") locate(a.at("x").get<double>(), a.at("y").get<double>(), a.value("slice", false));
  else if (what == "drag_zone") drag_zone(a.at("zone").get<int>(), point("to"));
  else if (what == "drag_vertex") drag_vertex(a.at("zone").get<int>(), a.at("vertex").get<int>(), point("to"));
  else if (what == "set_zone") set_zone(a.at("zone").get<int>(), a.at("definition"));
  else if (what == "add_zone") add_zone(a.at("definition"));
  else if (what == "delete_zone") delete_zone(a.at("zone").get<int>());
  else if (what == "export_png") export_frame(a.at("file").get<std::string>());
  else if (what == "export_video") export_video(a.at("file").get<std::string>());
  else if (what == "cancel_export") cancel_export();
  else if (what == "save_scene") save_scene(a.at("file").get<std::string>());
  else if (what == "save_trace") save_trace_to(a.at("file").get<std::string>());
  else if (what == "screenshot") screenshot_file_ = a.at("file").get<std::string>();
  else if (what == "quit") quit_ = true;
  else if (what == "measure_fps")
    measure_frames_ = a.value("frames", 60), measure_start_ = std::chrono::steady_clock::now(), measured_ = 0;
  else message_ = "unknown action \"" + what + "\"";
}

void GuiApp::start_run() {
  if (job_->running()) return void(message_ = "a run is already going; Cancel it first");
  if (!edit_.builtin_model())
    return void(message_ = "not run: \"" + edit_.model.type + "\" is a model of your own; run the program that defines it");
  try {
    edit_.validate();
  } catch (const InputError& e) {
    return void(message_ = std::string("cannot run: ") + e.what());
  }
  job_->start(edit_);
  message_ = "running " + edit_.name + " ...";
}

void GuiApp::poll_run() {
  auto outcome = job_->take();
  if (!outcome) return;
  if (!outcome->trace) return void(message_ = "run failed: " + outcome->error + " (the last good run is kept)");
  const bool cancelled = outcome->trace->summary.status == RunStatus::Cancelled;
  trace_ = std::make_shared<Trace>(std::move(*outcome->trace));
  edited_ = false;
  step_ = 0;
  iteration_ = -1;
  const auto& s = trace_->summary;
  message_ = (cancelled ? "cancelled after " : to_string(s.status) + " after ") + std::to_string(s.steps) +
             " steps, closed-loop cost " + format_number(std::round(s.closed_loop_cost * 100) / 100);
  dirty_ = true;
}

int GuiApp::iterations() const {
  if (steps() == 0) return 0;
  return static_cast<int>(trace_->steps[static_cast<std::size_t>(step_)].solve.iterations.size());
}

void GuiApp::set_step(int k) {
  step_ = std::clamp(k, 0, std::max(0, steps() - 1));
  iteration_ = -1;
  dirty_ = true;
}

void GuiApp::set_iteration(int i) {
  iteration_ = std::clamp(i, -1, iterations() - 1);
  dirty_ = true;
}

void GuiApp::scene_changed() {
  edited_ = true;
  dirty_ = true;
}

void GuiApp::press(const std::string& key) {
  if (key == "space") playing_ = !playing_;
  else if (key == "right") set_step(step_ + 1);
  else if (key == "left") set_step(step_ - 1);
  else if (key == "home") set_step(0);
  else if (key == "end") set_step(steps() - 1);
  else if (key == "ctrl+s") save_scene((fs::path(out_) / "scene.json").string());
  else if (key == "ctrl+e") export_frame((fs::path(out_) / "frame.png").string());
  else message_ = "unknown key \"" + key + "\"";
}

void GuiApp::set_field(const std::string& field, const Json& v) {
  try {
    const bool scene = edit_field(field).scene;
    set_edit_field(edit_, view_, field, v);
    if (scene) scene_changed();
    else dirty_ = true;
  } catch (const std::exception& e) {
    message_ = "not applied: " + std::string(e.what());
  }
}

void GuiApp::click_map(double x, double y) {
  try {
    set_edit_field(edit_, view_, "goal", Json{x, y});
    message_ = "goal moved to [" + format_number(std::round(x * 100) / 100) + ", " + format_number(std::round(y * 100) / 100) + "]; press Run";
    scene_changed();
  } catch (const InputError& e) {
    message_ = std::string("goal not moved: ") + e.what();
  }
}

bool GuiApp::try_zone(std::size_t i, const Zone& z) {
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

void GuiApp::set_zone(int i, const Json& definition) {
  if (i < 0 || i >= static_cast<int>(edit_.zones.size())) return void(message_ = "no zone " + std::to_string(i));
  try {
    try_zone(static_cast<std::size_t>(i), zone_from_json(definition, "zone"));
  } catch (const InputError& e) {
    message_ = std::string("not applied: ") + e.what();
  }
}

void GuiApp::add_zone(const Json& definition) {
  try {
    Scene s = edit_;
    s.zones.push_back(zone_from_json(definition, "zone"));
    s.validate();
    edit_ = s;
    if (edit_.cost.zone < 100) edit_.cost.zone = 1e4;  // eq. 17's weight of 1 changes nothing
    scene_changed();
  } catch (const InputError& e) {
    message_ = std::string("zone not added: ") + e.what();
  }
}

void GuiApp::delete_zone(int i) {
  if (i < 0 || i >= static_cast<int>(edit_.zones.size())) return void(message_ = "no zone " + std::to_string(i));
  edit_.zones.erase(edit_.zones.begin() + i);
  scene_changed();
}

void GuiApp::drag_zone(int i, const Eigen::Vector2d& to) {
  if (i < 0 || i >= static_cast<int>(edit_.zones.size())) return void(message_ = "no zone " + std::to_string(i));
  Zone z = edit_.zones[static_cast<std::size_t>(i)];
  const Eigen::Vector2d c = z.shape == Zone::Shape::Box ? Eigen::Vector2d(0.5 * (z.lo + z.hi)) : z.center;
  const Eigen::Vector2d d = to - c;
  z.lo += d, z.hi += d, z.center += d;
  for (auto& v : z.vertices) v += d;
  try_zone(static_cast<std::size_t>(i), z);
}

void GuiApp::drag_vertex(int i, int k, const Eigen::Vector2d& to) {
  if (i < 0 || i >= static_cast<int>(edit_.zones.size())) return void(message_ = "no zone " + std::to_string(i));
  Zone z = edit_.zones[static_cast<std::size_t>(i)];
  if (z.shape != Zone::Shape::Polygon || k < 0 || k >= static_cast<int>(z.vertices.size()))
    return void(message_ = "zone " + std::to_string(i) + " has no vertex " + std::to_string(k));
  z.vertices[static_cast<std::size_t>(k)] = to;
  try_zone(static_cast<std::size_t>(i), z);
}

bool GuiApp::ensure_out() {
  try {
    prepare_output_folder(out_, "--out");
    return true;
  } catch (const InputError& e) {
    message_ = e.what();
  } catch (const SystemError& e) {  // a full disk, say: the window and its edits stay
    message_ = std::string("failed: ") + e.what();
  }
  return false;
}

void GuiApp::export_frame(const std::string& file) {
  if (!ensure_out()) return;
  refresh_view();
  try {
    write_png(frame_, file);
    message_ = "wrote " + file;
  } catch (const InputError& e) {
    message_ = e.what();
  } catch (const SystemError& e) {  // a full disk, say: the window and its edits stay
    message_ = std::string("failed: ") + e.what();
  }
}

void GuiApp::save_scene(const std::string& file) {
  if (!ensure_out()) return;
  try {
    write_file_atomically(file, to_json(edit_).dump(2) + "\n");
    message_ = "wrote " + file;
  } catch (const InputError& e) {
    message_ = e.what();
  } catch (const SystemError& e) {  // a full disk, say: the window and its edits stay
    message_ = std::string("failed: ") + e.what();
  }
}

void GuiApp::save_trace_to(const std::string& file) {
  if (!trace_) return void(message_ = "nothing to save: no run yet");
  if (!ensure_out()) return;
  try {
    save_trace(*trace_, file);
    message_ = "wrote " + file;
  } catch (const InputError& e) {
    message_ = e.what();
  } catch (const SystemError& e) {  // a full disk, say: the window and its edits stay
    message_ = std::string("failed: ") + e.what();
  }
}

void GuiApp::export_video(const std::string& file) {
  if (steps() == 0) return void(message_ = "nothing to export: run the scene first");
  if (export_) return void(message_ = "an export is in progress: " + export_->file());
  if (!ensure_out()) return;
  try {
    export_ = std::make_unique<VideoExport>(file, trace_, current_layout(), frame_spec(0, -1), view_w_, view_h_);
    message_ = export_->status();
  } catch (const InputError& e) {
    message_ = e.what();
  } catch (const SystemError& e) {  // a full disk, say: the window and its edits stay
    message_ = std::string("failed: ") + e.what();
  }
}

void GuiApp::advance_export() {
  if (!export_) return;
  try {
    const bool complete = export_->advance(*renderer_);
    message_ = export_->status();
    if (!complete) return;
  } catch (const InputError& e) {
    message_ = e.what();
  } catch (const SystemError& e) {  // a full disk, say: the window and its edits stay
    message_ = std::string("failed: ") + e.what();
  }
  export_.reset();
}

void GuiApp::cancel_export() {
  if (!export_) return;
  message_ = "export cancelled: " + export_->file() + " not written";
  export_.reset();  // removes the partial video
}

void GuiApp::locate(double x, double y, bool on_slice) {
  const auto print = [&](const char* what, const ImVec2& q) {
    std::printf("locate %s%g %g: window pixel %d %d\n", what, x, y, static_cast<int>(std::lround(view_origin_.x + q.x * view_scale_)),
                static_cast<int>(std::lround(view_origin_.y + q.y * view_scale_)));
    std::fflush(stdout);
  };
  if (on_slice) {  // (x, y): coordinates of u_h on the first 2-D slice panel
    for (const SliceRegion& s : hits_.slices)
      if (s.dim_y >= 0) return print("slice ", s.axes.px(x, y));
    return void(message_ = "the layout has no 2-D slice");
  }
  if (!hits_.map) return void(message_ = "the layout has no map");
  print("", hits_.map->px(x, y));
}

Layout GuiApp::current_layout() const {
  Layout L = layout_by_name_or_file(view_.layout);
  if (view_.layout != "dashboard") return L;
  std::vector<Panel> right;
  for (int k = 0; k < 4; ++k)
    if (view_.show_layer[k]) {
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

FrameSpec GuiApp::frame_spec(int step, int iteration) const {
  FrameSpec f = view_.frame;
  f.step = step;
  f.iteration = iteration;
  return f;
}

void GuiApp::refresh_view() {
  const Trace& shown = shown_trace();
  try {
    const int d = shown.scene.decision_dim();
    FrameSpec& f = view_.frame;
    if (d > 1 && (f.dim_x >= d || f.dim_y >= d || f.dim_x == f.dim_y)) f.dim_x = 0, f.dim_y = 1;
    frame_ = render_frame(*renderer_, current_layout(), shown, frame_spec(step_, iteration_), view_w_, view_h_, nullptr, &hits_);
    plans_ = hits_.map ? plan_paths(shown, hits_.step) : std::vector<PlanPath>{};  // the hover's plans on the map
  } catch (const std::exception& e) {
    message_ = std::string("cannot draw: ") + e.what();
  }
  ImGui::SetCurrentContext(imgui_);
  upload_texture(view_tex_, frame_);
  dirty_ = false;
}

void GuiApp::draw_ui() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float side = 330.0f, bottom = 92.0f;
  ImGui::SetNextWindowPos(vp->Pos);
  ImGui::SetNextWindowSize({side, vp->Size.y});
  ImGui::Begin("egompc", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  scene_editor();
  ImGui::End();

  ImGui::SetNextWindowPos({vp->Pos.x + side, vp->Pos.y});
  ImGui::SetNextWindowSize({vp->Size.x - side, vp->Size.y - bottom});
  // No padding and no background of its own (the window is cleared to the same colour): the
  // view is shown pixel for pixel wherever it fits, and llvmpipe fills no second layer under it.
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {0.0f, 0.0f});
  ImGui::Begin("view", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBackground);
  ImGui::PopStyleVar();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float scale = std::min(1.0f, std::min(avail.x / view_w_, avail.y / view_h_));
  const ImVec2 size{view_w_ * scale, view_h_ * scale};
  ImVec2 origin = ImGui::GetCursorScreenPos();  // centred, on whole pixels
  origin.x += std::floor(std::max(0.0f, avail.x - size.x) / 2);
  origin.y += std::floor(std::max(0.0f, avail.y - size.y) / 2);
  ImGui::SetCursorScreenPos(origin);
  view_origin_ = origin;
  view_scale_ = scale;
  // One texel a pixel: nearest (the same values, and cheaper for llvmpipe); scaled down: linear.
  // Set here, for every frame, as the scale is known only here.
  glBindTexture(GL_TEXTURE_2D, view_tex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, scale == 1.0f ? GL_NEAREST : GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, scale == 1.0f ? GL_NEAREST : GL_LINEAR);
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

void GuiApp::hover(float fx, float fy) {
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

std::optional<Eigen::Vector2d> GuiApp::frame_to_world(float fx, float fy, double* px_per_m) {
  const auto& m = hits_.map;  // the map (or plans) panel as the frame on screen drew it
  if (!m || !m->contains(fx, fy)) return std::nullopt;
  if (px_per_m) *px_per_m = m->area.w / (m->x1 - m->x0);
  return m->data(fx, fy);
}

const Trace& GuiApp::shown_trace() {
  if (trace_ && !edited_) return *trace_;
  preview_ = preview_of(edit_);
  return preview_;
}

void GuiApp::press_map(float fx, float fy) {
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

void GuiApp::drag_map(float fx, float fy) {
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
  // An invalid shape (over the start, say) is refused when applied.
  emit(action("set_zone", {{"zone", drag_.zone}, {"definition", to_json(z)}}));
}

void GuiApp::release_map(float fx, float fy) {
  const auto w = frame_to_world(fx, fy);
  if (drag_.kind == Drag::Goal && w) emit(action("click_map", {{"x", w->x()}, {"y", w->y()}}));
  drag_ = Drag{};
}

bool GuiApp::script_step() {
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
    if (job_->running() || job_->pending()) return false;
    ++script_pos_;
    return false;
  }
  ++script_pos_;
  emit(a);
  return false;
}

void GuiApp::write_screenshot(const std::string& file) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(ctx_.window(), &w, &h);
  glReadBuffer(GL_BACK);
  Image img = read_back(w, h);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  try {
    write_png(img, file);
  } catch (const InputError& e) {
    message_ = e.what();
  } catch (const SystemError& e) {
    message_ = std::string("failed: ") + e.what();
  }
}

int GuiApp::run(const Json& script, const std::string& screenshot_at_end) {
  script_ = script.is_array() ? script : Json::array();
  dirty_ = true;
  auto last = std::chrono::steady_clock::now();
  double play_acc = 0.0;
  int frames_after_script = 0;
  bool ended_with_screenshot = false;
  std::string echoed_message;
  while (!glfwWindowShouldClose(ctx_.window())) {
    glfwPollEvents();
    poll_run();
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    if (playing_ && steps() > 0) {
      play_acc += dt * view_.play_speed;
      while (play_acc >= 1.0) {
        play_acc -= 1.0;
        set_step(step_ + 1 >= steps() ? 0 : step_ + 1);
      }
    }
    const bool script_done = measure_frames_ > 0 ? false : script_step();
    apply_pending();  // the script's action, and what the widgets emitted last frame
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
    // A scripted session says what the window's message line says (a refused run, a file
    // written, an error), so that a script's user sees it too.
    if (!script_.empty() && message_ != echoed_message) {
      echoed_message = message_;
      if (!message_.empty()) std::fprintf(stderr, "gui: %s\n", message_.c_str());
    }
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
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];  // the view window has no background of its own
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!screenshot_file_.empty()) {
      write_screenshot(screenshot_file_);
      screenshot_file_.clear();
    }
    // A scripted session ends when its script does, or at its "quit": either way this frame,
    // drawn whole, is the --screenshot (the frame before the back buffer is swapped away).
    if (quit_ || (script_done && !script_.empty() && pending_.empty() && ++frames_after_script > 2)) {
      if (!screenshot_at_end.empty()) write_screenshot(screenshot_at_end);
      ended_with_screenshot = true;
      break;
    }
    glfwSwapBuffers(ctx_.window());
    if (script_.empty() && !job_->running() && !playing_ && !export_ && pending_.empty())
      glfwWaitEventsTimeout(0.05);  // idle: do not spin
  }
  if (!ended_with_screenshot && !screenshot_at_end.empty()) write_screenshot(screenshot_at_end);
  return 0;
}

}  // namespace window

using namespace egompc::engine;
using namespace egompc::render;
using window::GuiApp;

namespace {

// The fields a script's "set" takes, from the one list, for --help.
std::string script_fields_text() {
  std::string s = "A script's {\"action\": \"set\", \"field\": F, \"value\": V} takes F among:\n";
  std::string line = " ";
  for (const EditField& f : edit_fields()) {
    if (f.name.rfind("solver.", 0) == 0 && f.name != "solver.warm_start") continue;
    if (line.size() + f.name.size() > 88) s += line + "\n", line = " ";
    line += " " + f.name;
  }
  return s + line + "\n  and every solver option as solver.NAME.KEY (see 'egompc options'), e.g. solver.ego.trust_region.";
}

}  // namespace

int gui_command(int argc, char** argv, int first) {
  Args args("egompc gui [SCENE.json | TRACE] [flags]",
            "The views of egompc render in a window, with a scene editor (start, goal - also by a\n"
            "click on the map -, control bounds, h, delta, solver, zones, seed), runs in the\n"
            "background with progress and Cancel, a timeline with step and EGO-iteration\n"
            "scrubbers, and export of the frame, the run, the scene and the trace.\n"
            "Keys: space play/pause, left/right one step, Home/End, Ctrl+S save the scene,\n"
            "Ctrl+E export the frame.\n\n" + script_fields_text(),
            {{"--out", "DIR", "folder for exports (default out/gui)"},
             {"--size", "WxH", "window size (default 1600x900)"},
             {"--script", "FILE", "play a JSON list of UI actions, then exit (for tests and demos; --actions lists them)"},
             {"--actions", "", "print the actions a script may hold, with their keys, as a Markdown table, and exit"},
             {"--screenshot", "FILE", "write the window's pixels to FILE.png when the session ends"}},
            0, 1);
  if (!args.parse(argc, argv, first)) return 0;
  int w = 1600, h = 900;
  if (args.has("--size")) std::tie(w, h) = parse_size(args.value("--size"), "--size");
  Json script = Json::array();
  if (args.has("--actions")) {
    std::fputs(script_actions_markdown().c_str(), stdout);
    return 0;
  }
  if (args.has("--script")) {
    script = read_json_file(args.value("--script"));
    validate_script(script, args.value("--script"));
  }
  Scene scene = default_scene();
  std::optional<Trace> trace;
  if (!args.positional().empty()) {
    const std::string file = args.positional()[0];
    if (is_trace_file(file)) trace = load_trace(file);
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
