// Where views draw: an ImGui draw list (the raster frames, the window) or a vector page (PDF or
// SVG through Cairo, with real text and lines, heatmaps embedded as images). A Canvas is a small
// handle, passed by value; an ImDrawList converts to one, so raster code reads as before. Its
// calls are the subset of ImDrawList's that the views use, with the same arguments, so the two
// backends draw the same figure from the same code: the raster path is ImGui's, unchanged.
#pragma once

#include <imgui.h>

#include <functional>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace egompc::render {

class Renderer;
class VectorPage;

class Canvas {
public:
  Canvas(ImDrawList& dl) : dl_(&dl) {}  // NOLINT: implicit on purpose, raster code passes its draw list
  explicit Canvas(VectorPage& page) : page_(&page) {}
  bool is_vector() const { return page_ != nullptr; }

  void AddLine(const ImVec2& a, const ImVec2& b, ImU32 col, float thickness = 1.0f);
  void AddRect(const ImVec2& a, const ImVec2& b, ImU32 col, float rounding = 0.0f, ImDrawFlags flags = 0, float thickness = 1.0f);
  void AddRectFilled(const ImVec2& a, const ImVec2& b, ImU32 col, float rounding = 0.0f);
  void AddQuad(const ImVec2& a, const ImVec2& b, const ImVec2& c, const ImVec2& d, ImU32 col, float thickness = 1.0f);
  void AddQuadFilled(const ImVec2& a, const ImVec2& b, const ImVec2& c, const ImVec2& d, ImU32 col);
  void AddTriangle(const ImVec2& a, const ImVec2& b, const ImVec2& c, ImU32 col, float thickness = 1.0f);
  void AddTriangleFilled(const ImVec2& a, const ImVec2& b, const ImVec2& c, ImU32 col);
  void AddCircle(const ImVec2& c, float r, ImU32 col, int segments = 0, float thickness = 1.0f);
  void AddCircleFilled(const ImVec2& c, float r, ImU32 col, int segments = 0);
  void AddPolyline(const ImVec2* points, int n, ImU32 col, ImDrawFlags flags, float thickness);
  void AddConvexPolyFilled(const ImVec2* points, int n, ImU32 col);
  // The region between two polylines of equal length (a confidence band): quads without
  // anti-aliased edges here, so neighbours leave no seams; one polygon on a vector page.
  void AddBandFilled(const std::vector<ImVec2>& lower, const std::vector<ImVec2>& upper, ImU32 col);
  // Text with its top-left corner at pos, in `font` at `size` pixels (the vector page sets it in
  // the same face, DejaVu Sans, at the same size, so the layout measured with `font` holds).
  void AddText(ImFont* font, float size, const ImVec2& pos, ImU32 col, const char* text);
  // An image stretched over [a, b]: a texture of the renderer here, an embedded image there.
  void AddImage(Renderer&, const Image&, const ImVec2& a, const ImVec2& b, bool smooth);
  void PushClipRect(const ImVec2& a, const ImVec2& b, bool intersect_with_current = true);
  void PopClipRect();

private:
  ImDrawList* dl_ = nullptr;
  VectorPage* page_ = nullptr;
};

// Draws one page with `draw` into a PDF or SVG file (by its extension: .pdf or .svg) of
// width x height pixels, a pixel being 0.75 pt (96 per inch, as the PNG). Written through a
// temporary file and a rename. InputError for another extension or an unwritable file.
void write_vector(const std::string& filename, int width, int height, const std::function<void(Canvas)>& draw);
// One figure into a file by its extension: .png rasterized by `renderer` (ImGui's path, as the
// frames), .pdf or .svg through write_vector. InputError for another extension.
void write_figure(Renderer& renderer, const std::string& filename, int width, int height,
                  const std::function<void(Canvas)>& draw);
// Whether a file name asks for vector output.
bool is_vector_file(const std::string& filename);

}  // namespace egompc::render
