// The window's panels: the scene editor, the solver's options (a row for each field of its
// options' field list), the zones, the view, export and the timeline. Each widget emits an
// action (app/gui_app.hpp); none changes the scene itself.
#define GLFW_INCLUDE_NONE  // the keys' names only; GL comes from render/gl_api.hpp
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <filesystem>

#include "app/gui_app.hpp"
#include "render/layout.hpp"
#include "render/slices.hpp"

namespace egompc::app::window {

using namespace egompc::engine;
using namespace egompc::render;

namespace fs = std::filesystem;

void GuiApp::user_problem_panel() {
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

void GuiApp::combo(const char* label, const std::string& field, const std::vector<std::string>& names,
                   const std::string& current, const std::vector<std::string>& shown) {
  int k = static_cast<int>(std::find(names.begin(), names.end(), current) - names.begin());
  const auto& labels = shown.empty() ? names : shown;
  if (ImGui::BeginCombo(label, k < static_cast<int>(labels.size()) ? labels[static_cast<std::size_t>(k)].c_str() : current.c_str())) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (ImGui::Selectable(labels[i].c_str(), static_cast<int>(i) == k)) emit_set(field, names[i]);
    ImGui::EndCombo();
  }
}

void GuiApp::option_rows(const std::string& prefix, const Json& scene_json) {
  const Json::json_pointer where = scene_json_pointer(prefix);
  if (!scene_json.contains(where)) return;  // a solver of the user's own: no options here
  const Json* at = &scene_json.at(where);
  std::vector<std::string> nested;
  for (const EditField& f : edit_fields()) {
    if (f.name.rfind(prefix + ".", 0) != 0) continue;
    const std::string key = f.name.substr(prefix.size() + 1);
    if (key.find('.') != std::string::npos) {
      const std::string sub = key.substr(0, key.find('.'));
      if (std::find(nested.begin(), nested.end(), sub) == nested.end()) nested.push_back(sub);
      continue;
    }
    const Json& v = at->at(key);
    ImGui::PushID(f.name.c_str());
    if (!f.choices.empty()) {
      combo(key.c_str(), f.name, f.choices, v.get<std::string>());
    } else if (v.is_boolean()) {
      bool b = v.get<bool>();
      if (ImGui::Checkbox(key.c_str(), &b)) emit_set(f.name, b);
    } else if (v.is_number_integer()) {
      int k = v.get<int>();
      if (ImGui::InputInt(key.c_str(), &k, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue)) emit_set(f.name, k);
    } else if (v.is_number()) {
      double x = v.get<double>();
      if (ImGui::InputDouble(key.c_str(), &x, 0.0, 0.0, "%g", ImGuiInputTextFlags_EnterReturnsTrue)) emit_set(f.name, x);
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.help.c_str());
    ImGui::PopID();
  }
  for (const std::string& sub : nested)
    if (ImGui::TreeNode(sub.c_str())) {
      option_rows(prefix + "." + sub, scene_json);
      ImGui::TreePop();
    }
}

void GuiApp::scene_editor() {
  ImGui::PushItemWidth(-118.0f);  // room for the labels
  ImGui::TextWrapped("%s", edit_.name.empty() ? "(unnamed scene)" : edit_.name.c_str());
  if (!edit_.builtin_model()) {
    user_problem_panel();
  } else {
    vehicle_and_goal();
    horizon_and_solver();
    zones();
    ImGui::Separator();
    if (!job_->running()) {
      if (ImGui::Button(trace_ ? "Re-run" : "Run", {140, 0})) emit(action("run"));
    } else {
      const float frac = static_cast<float>(job_->progress()) / std::max(1, edit_.stop.max_steps);
      ImGui::ProgressBar(frac, {140, 0}, (std::to_string(job_->progress()) + " steps").c_str());
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) emit(action("cancel"));
    }
  }
  view_section();
  export_section();
  ImGui::Separator();
  ImGui::TextWrapped("%s", message_.c_str());
  ImGui::PopItemWidth();
}

void GuiApp::vehicle_and_goal() {
  if (!ImGui::CollapsingHeader("Vehicle and goal", ImGuiTreeNodeFlags_DefaultOpen)) return;
  double st[3] = {edit_.start[0], edit_.start[1], edit_.start[2]};
  if (ImGui::InputScalarN("start x,y,\u03B8", ImGuiDataType_Double, st, 3, nullptr, nullptr, "%.3f"))
    emit_set("start", Json{st[0], st[1], st[2]});
  double g[2] = {edit_.goal.x(), edit_.goal.y()};
  if (ImGui::InputScalarN("goal (or click)", ImGuiDataType_Double, g, 2, nullptr, nullptr, "%.2f")) emit_set("goal", Json{g[0], g[1]});
  Json lo = vector_to_json(edit_.controls.lo), hi = vector_to_json(edit_.controls.hi);
  double l0 = edit_.controls.lo[0], h0 = edit_.controls.hi[0];
  if (ImGui::InputDouble("\u03C9 lower", &l0, 0.1, 0.5, "%.3f")) lo[0] = l0, emit_set("lower", lo);
  if (ImGui::InputDouble("\u03C9 upper", &h0, 0.1, 0.5, "%.3f")) hi[0] = h0, emit_set("upper", hi);
}

void GuiApp::horizon_and_solver() {
  if (!ImGui::CollapsingHeader("Horizon and solver", ImGuiTreeNodeFlags_DefaultOpen)) return;
  int h = edit_.horizon.h;
  if (ImGui::InputInt("h (steps)", &h)) emit_set("h", h);
  double delta = edit_.horizon.delta;
  if (ImGui::InputDouble("delta (s)", &delta, 0.05, 0.25, "%.3f")) emit_set("delta", delta);
  combo("solver", "solver", edit_field("solver").choices, edit_.solver.type);  // the scene reader's list
  combo("EGO mode", "mode", edit_field("mode").choices, edit_.solver.mode);
  int iters = edit_.solver.ego.iterations;
  if (ImGui::InputInt("EI iterations", &iters)) emit_set("iterations", iters);
  int seed = static_cast<int>(edit_.seed);
  if (ImGui::InputInt("seed", &seed) && seed >= 0) emit_set("seed", seed);
  bool warm = edit_.solver.warm_start;
  if (ImGui::Checkbox("warm start", &warm)) emit_set("solver.warm_start", warm);
  const std::string prefix = options_prefix(edit_.solver);
  ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::TreeNode("options", "%s options", prefix.c_str())) {  // from the options' field lists
    option_rows(prefix, to_json(edit_));
    ImGui::TreePop();
  }
}

void GuiApp::zones() {
  if (!ImGui::CollapsingHeader("Zones", ImGuiTreeNodeFlags_DefaultOpen)) return;
  for (std::size_t i = 0; i < edit_.zones.size(); ++i) {
    const Zone& z = edit_.zones[i];
    const int zi = static_cast<int>(i);
    ImGui::PushID(zi);
    if (ImGui::SmallButton("delete")) emit(action("delete_zone", {{"zone", zi}}));
    ImGui::SameLine();
    if (z.shape == Zone::Shape::Box) {
      double lo[2] = {z.lo.x(), z.lo.y()}, hi[2] = {z.hi.x(), z.hi.y()};
      ImGui::TextUnformatted("box");
      const bool a = ImGui::InputScalarN("min x,y", ImGuiDataType_Double, lo, 2, nullptr, nullptr, "%.2f");
      const bool b = ImGui::InputScalarN("max x,y", ImGuiDataType_Double, hi, 2, nullptr, nullptr, "%.2f");
      if (a || b) {
        Zone nz = z;
        nz.lo = {lo[0], lo[1]};
        nz.hi = {hi[0], hi[1]};
        emit(action("set_zone", {{"zone", zi}, {"definition", to_json(nz)}}));
      }
    } else if (z.shape == Zone::Shape::Disk) {
      double c[3] = {z.center.x(), z.center.y(), z.radius};
      ImGui::TextUnformatted("disk");
      if (ImGui::InputScalarN("x, y, r", ImGuiDataType_Double, c, 3, nullptr, nullptr, "%.2f")) {
        Zone nz = z;
        nz.center = {c[0], c[1]};
        nz.radius = c[2];
        emit(action("set_zone", {{"zone", zi}, {"definition", to_json(nz)}}));
      }
    } else {
      ImGui::Text("polygon, %zu vertices", z.vertices.size());
    }
    ImGui::PopID();
  }
  if (ImGui::Button("add a box zone")) {
    Zone z;
    z.lo = {edit_.goal.x() - 6, edit_.goal.y() - 8};
    z.hi = {edit_.goal.x() - 3, edit_.goal.y() - 5};
    emit(action("add_zone", {{"definition", to_json(z)}}));
  }
  ImGui::SameLine();
  if (ImGui::Button("add a disk")) {
    Zone z;
    z.shape = Zone::Shape::Disk;
    z.center = 0.5 * (edit_.goal + Eigen::Vector2d(edit_.start[0], edit_.start[1]));
    z.radius = 2.0;
    emit(action("add_zone", {{"definition", to_json(z)}}));
  }
}

void GuiApp::view_section() {
  if (!ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const int d = edit_.decision_dim();
  int dx = view_.frame.dim_x, dy = view_.frame.dim_y;
  const bool mx = ImGui::SliderInt("slice x (u_h)", &dx, 0, std::max(0, d - 1));
  const bool my = d > 1 && ImGui::SliderInt("slice y (u_h)", &dy, 0, d - 1);
  if ((mx || my) && dx != dy) emit_set("dims", Json{dx, dy});
  combo("layout", "layout", layout_names(), view_.layout);  // the one list of render/layout.hpp
  if (view_.layout == "dashboard") {
    ImGui::TextUnformatted("slices:");
    const char* labels[4] = {"mean", "std", "true cost", "EI"};
    for (int k = 0; k < 4; ++k) {
      ImGui::SameLine();
      bool show[4];
      std::copy(std::begin(view_.show_layer), std::end(view_.show_layer), show);
      if (ImGui::Checkbox(labels[k], &show[k])) {
        Json layers = Json::array();
        for (int j = 0; j < 4; ++j)
          if (show[j]) layers.push_back(to_string(kSliceLayers[j]));
        emit_set("layers", layers);
      }
    }
  }
  std::vector<std::string> colormap_labels = edit_field("colormap").choices;
  colormap_labels.front() = "default";  // "": each layer's own
  combo("colormap", "colormap", edit_field("colormap").choices, view_.frame.colormap, colormap_labels);
  combo("EI scale", "ei_scale", edit_field("ei_scale").choices, view_.frame.ei_scale);
  // Partial dependence: the slices averaged over samples of the other coordinates (0: exact slices).
  bool pd = view_.frame.partial_samples > 0;
  if (ImGui::Checkbox("partial dependence", &pd)) emit_set("partial_samples", pd ? 64 : 0);
  if (pd) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    int n = view_.frame.partial_samples;
    if (ImGui::InputInt("samples", &n, 16, 64, ImGuiInputTextFlags_EnterReturnsTrue))
      emit_set("partial_samples", std::clamp(n, 1, kMaxPartialSamples));
  }
  // Zoom: the slices over the step's samples rather than the whole box.
  bool zoom = view_.frame.zoom;
  if (ImGui::Checkbox("zoom to the samples", &zoom)) emit_set("zoom", zoom);
}

void GuiApp::export_section() {
  if (!ImGui::CollapsingHeader("Export", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const auto file = [&](const char* name) { return Json{{"file", (fs::path(out_) / name).string()}}; };
  ImGui::TextDisabled("into %s/", out_.c_str());
  if (ImGui::Button("frame PNG (Ctrl+E)")) emit(action("key", {{"key", "ctrl+e"}}));
  if (export_) {  // on a line of its own: the bar and its button
    ImGui::ProgressBar(static_cast<float>(export_->done()) / static_cast<float>(std::max(1, export_->total())), {120, 0});
    ImGui::SameLine();
    if (ImGui::Button("cancel export")) emit(action("cancel_export"));
  } else {
    ImGui::SameLine();
    if (ImGui::Button("run MP4")) emit(action("export_video", file("run.mp4")));
    ImGui::SameLine();
    if (ImGui::Button("GIF")) emit(action("export_video", file("run.gif")));
  }
  if (ImGui::Button("scene JSON (Ctrl+S)")) emit(action("key", {{"key", "ctrl+s"}}));
  ImGui::SameLine();
  if (ImGui::Button("trace JSON")) emit(action("save_trace", file("trace.jsonl")));
}

void GuiApp::timeline() {
  if (ImGui::Button(playing_ ? "Pause" : "Play")) emit(action("key", {{"key", "space"}}));
  ImGui::SameLine();
  ImGui::SetNextItemWidth(140);
  float speed = static_cast<float>(view_.play_speed);
  if (ImGui::SliderFloat("steps/s", &speed, 0.5f, 20.0f, "%.1f")) emit_set("play_speed", speed);
  ImGui::SameLine();
  ImGui::TextDisabled("space: play   left/right: step   Home/End   Ctrl+S   Ctrl+E");
  int k = step_;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##step", &k, 0, std::max(0, steps() - 1), steps() ? "step %d" : "no run yet"))
    emit(action("step", {{"value", k}}));
  // Counted from 1, as in the frame's header.
  int it = (iteration_ < 0 ? iterations() - 1 : iteration_) + 1;
  ImGui::SetNextItemWidth(-1);
  const std::string fmt = iterations() ? "EGO iteration %d of " + std::to_string(iterations()) : std::string("no EGO iterations");
  if (ImGui::SliderInt("##iteration", &it, 1, std::max(1, iterations()), fmt.c_str())) emit(action("iteration", {{"value", it - 1}}));
}

void GuiApp::handle_keys() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  const auto key = [&](const char* k) { emit(action("key", {{"key", k}})); };
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE)) key("space");
  if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) key("right");
  if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) key("left");
  if (ImGui::IsKeyPressed(GLFW_KEY_HOME)) key("home");
  if (ImGui::IsKeyPressed(GLFW_KEY_END)) key("end");
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S)) key("ctrl+s");
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_E)) key("ctrl+e");
}

}  // namespace egompc::app::window
