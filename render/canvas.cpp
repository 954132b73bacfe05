#include "render/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo.h>

#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "engine/io/error.hpp"
#include "engine/io/files.hpp"
#include "engine/io/json_io.hpp"
#include "engine/mpc/trace.hpp"
#include "render/renderer.hpp"

namespace egompc::render {

namespace {

constexpr double kPointsPerPixel = 0.75;  // 96 pixels per inch
// DejaVu Sans: ImGui sizes a font by ascent - descent, 2384 of its 2048 units per em.
constexpr double kEmPerPixelHeight = 2048.0 / 2384.0;

struct Rgba {
  double r, g, b, a;
};
Rgba unpack(ImU32 c) {
  return {((c >> IM_COL32_R_SHIFT) & 255) / 255.0, ((c >> IM_COL32_G_SHIFT) & 255) / 255.0,
          ((c >> IM_COL32_B_SHIFT) & 255) / 255.0, ((c >> IM_COL32_A_SHIFT) & 255) / 255.0};
}

}  // namespace

// A page of vector output; the Canvas forwards every call here.
class VectorPage {
public:
  virtual ~VectorPage() = default;
  virtual void stroke_path(const ImVec2* p, int n, bool closed, ImU32 col, float width) = 0;
  virtual void fill_path(const ImVec2* p, int n, ImU32 col) = 0;
  virtual void rect(const ImVec2& a, const ImVec2& b, float rounding, ImU32 col, bool fill, float width) = 0;
  virtual void circle(const ImVec2& c, float r, ImU32 col, bool fill, float width) = 0;
  virtual void text(float x, float baseline, float em, ImU32 col, const char* s) = 0;
  virtual void image(const Image& img, const ImVec2& a, const ImVec2& b, bool smooth) = 0;
  virtual void push_clip(const ImVec2& a, const ImVec2& b) = 0;
  virtual void pop_clip() = 0;
};

namespace {

// PDF through Cairo: text set in DejaVu Sans and embedded as a font subset, selectable.
class CairoPage : public VectorPage {
public:
  // Writes the PDF to `out` (an AtomicFile's stream: Cairo never opens a path of its own).
  CairoPage(std::FILE* out, int w, int h) {
    surface_ = cairo_pdf_surface_create_for_stream(&write_to, out, w * kPointsPerPixel, h * kPointsPerPixel);
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, engine::version_string().c_str());
    cr_ = cairo_create(surface_);
    cairo_scale(cr_, kPointsPerPixel, kPointsPerPixel);
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  }
  static cairo_status_t write_to(void* closure, const unsigned char* data, unsigned int length) {
    return std::fwrite(data, 1, length, static_cast<std::FILE*>(closure)) == length ? CAIRO_STATUS_SUCCESS
                                                                                  : CAIRO_STATUS_WRITE_ERROR;
  }
  ~CairoPage() override {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
  }
  // Ends the page and the file; false if Cairo failed (a full disk, say).
  bool finish() {
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_finish(surface_);
    return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS;
  }
  void stroke_path(const ImVec2* p, int n, bool closed, ImU32 col, float width) override {
    if (n < 2) return;
    path(p, n, closed);
    set(col);
    cairo_set_line_width(cr_, width);
    cairo_stroke(cr_);
  }
  void fill_path(const ImVec2* p, int n, ImU32 col) override {
    if (n < 3) return;
    path(p, n, true);
    set(col);
    cairo_fill(cr_);
  }
  void rect(const ImVec2& a, const ImVec2& b, float rounding, ImU32 col, bool fill, float width) override {
    const double r = std::min<double>(rounding, 0.5 * std::min(std::abs(b.x - a.x), std::abs(b.y - a.y)));
    cairo_new_path(cr_);
    if (r <= 0) {
      cairo_rectangle(cr_, a.x, a.y, b.x - a.x, b.y - a.y);
    } else {
      cairo_arc(cr_, b.x - r, a.y + r, r, -M_PI / 2, 0);
      cairo_arc(cr_, b.x - r, b.y - r, r, 0, M_PI / 2);
      cairo_arc(cr_, a.x + r, b.y - r, r, M_PI / 2, M_PI);
      cairo_arc(cr_, a.x + r, a.y + r, r, M_PI, 3 * M_PI / 2);
      cairo_close_path(cr_);
    }
    set(col);
    if (fill) cairo_fill(cr_);
    else cairo_set_line_width(cr_, width), cairo_stroke(cr_);
  }
  void circle(const ImVec2& c, float r, ImU32 col, bool fill, float width) override {
    cairo_new_path(cr_);
    cairo_arc(cr_, c.x, c.y, r, 0, 2 * M_PI);
    set(col);
    if (fill) cairo_fill(cr_);
    else cairo_set_line_width(cr_, width), cairo_stroke(cr_);
  }
  void text(float x, float baseline, float em, ImU32 col, const char* s) override {
    cairo_set_font_size(cr_, em);
    set(col);
    cairo_move_to(cr_, x, baseline);
    cairo_show_text(cr_, s);
    cairo_new_path(cr_);
  }
  void image(const Image& img, const ImVec2& a, const ImVec2& b, bool smooth) override {
    if (img.width <= 0 || img.height <= 0) return;
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, img.width, img.height);
    cairo_surface_flush(s);
    unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = img.pixel(x, y);
        const std::uint32_t al = p[3];
        const std::uint32_t px = (al << 24) | ((p[0] * al / 255) << 16) | ((p[1] * al / 255) << 8) | (p[2] * al / 255);
        std::memcpy(data + y * stride + x * 4, &px, 4);  // premultiplied, native byte order
      }
    cairo_surface_mark_dirty(s);
    cairo_save(cr_);
    cairo_translate(cr_, a.x, a.y);
    cairo_scale(cr_, (b.x - a.x) / img.width, (b.y - a.y) / img.height);
    cairo_set_source_surface(cr_, s, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr_), smooth ? CAIRO_FILTER_BILINEAR : CAIRO_FILTER_NEAREST);
    cairo_paint(cr_);
    cairo_restore(cr_);
    cairo_surface_destroy(s);
  }
  void push_clip(const ImVec2& a, const ImVec2& b) override {
    cairo_save(cr_);
    cairo_new_path(cr_);
    cairo_rectangle(cr_, a.x, a.y, b.x - a.x, b.y - a.y);
    cairo_clip(cr_);
  }
  void pop_clip() override { cairo_restore(cr_); }

private:
  void set(ImU32 col) {
    const Rgba c = unpack(col);
    cairo_set_source_rgba(cr_, c.r, c.g, c.b, c.a);
  }
  void path(const ImVec2* p, int n, bool closed) {
    cairo_new_path(cr_);
    cairo_move_to(cr_, p[0].x, p[0].y);
    for (int i = 1; i < n; ++i) cairo_line_to(cr_, p[i].x, p[i].y);
    if (closed) cairo_close_path(cr_);
  }
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t v = (in[i] << 16) | ((i + 1 < in.size() ? in[i + 1] : 0) << 8) | (i + 2 < in.size() ? in[i + 2] : 0);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? t[v & 63] : '=';
  }
  return out;
}

// SVG written directly: text as <text> elements, which an editor keeps as text; heatmaps as
// embedded PNG.
class SvgPage : public VectorPage {
public:
  SvgPage(int w, int h) {
    o_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" << w * kPointsPerPixel
       << "pt\" height=\"" << h * kPointsPerPixel << "pt\" viewBox=\"0 0 " << w << " " << h << "\">\n"
       << "<!-- " << escape(engine::version_string()) << " -->\n";
  }
  std::string finish() {
    while (open_groups_-- > 0) o_ << "</g>\n";
    o_ << "</svg>\n";
    return o_.str();
  }
  void stroke_path(const ImVec2* p, int n, bool closed, ImU32 col, float width) override {
    if (n < 2) return;
    o_ << (closed ? "<polygon" : "<polyline") << " points=\"" << points(p, n) << "\" fill=\"none\"" << stroke(col, width) << "/>\n";
  }
  void fill_path(const ImVec2* p, int n, ImU32 col) override {
    if (n < 3) return;
    o_ << "<polygon points=\"" << points(p, n) << "\"" << fill(col) << "/>\n";
  }
  void rect(const ImVec2& a, const ImVec2& b, float rounding, ImU32 col, bool filled, float width) override {
    o_ << "<rect x=\"" << num(std::min(a.x, b.x)) << "\" y=\"" << num(std::min(a.y, b.y)) << "\" width=\"" << num(std::abs(b.x - a.x))
       << "\" height=\"" << num(std::abs(b.y - a.y)) << "\"";
    if (rounding > 0) o_ << " rx=\"" << num(rounding) << "\"";
    o_ << (filled ? fill(col) : " fill=\"none\"" + stroke(col, width)) << "/>\n";
  }
  void circle(const ImVec2& c, float r, ImU32 col, bool filled, float width) override {
    o_ << "<circle cx=\"" << num(c.x) << "\" cy=\"" << num(c.y) << "\" r=\"" << num(r) << "\""
       << (filled ? fill(col) : " fill=\"none\"" + stroke(col, width)) << "/>\n";
  }
  void text(float x, float baseline, float em, ImU32 col, const char* s) override {
    o_ << "<text x=\"" << num(x) << "\" y=\"" << num(baseline) << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"" << num(em)
       << "\"" << fill(col) << " xml:space=\"preserve\">" << escape(s) << "</text>\n";
  }
  void image(const Image& img, const ImVec2& a, const ImVec2& b, bool smooth) override {
    o_ << "<image x=\"" << num(a.x) << "\" y=\"" << num(a.y) << "\" width=\"" << num(b.x - a.x) << "\" height=\"" << num(b.y - a.y)
       << "\" preserveAspectRatio=\"none\"" << (smooth ? "" : " style=\"image-rendering:pixelated\"")
       << " xlink:href=\"data:image/png;base64," << base64(encode_png(img)) << "\"/>\n";
  }
  void push_clip(const ImVec2& a, const ImVec2& b) override {
    const int id = clips_++;
    o_ << "<clipPath id=\"c" << id << "\"><rect x=\"" << num(a.x) << "\" y=\"" << num(a.y) << "\" width=\"" << num(b.x - a.x)
       << "\" height=\"" << num(b.y - a.y) << "\"/></clipPath>\n<g clip-path=\"url(#c" << id << ")\">\n";
    ++open_groups_;
  }
  void pop_clip() override {
    if (open_groups_ > 0) o_ << "</g>\n", --open_groups_;
  }

private:
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    std::string s = b;
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s == "-0" ? "0" : s;
  }
  static std::string colour(ImU32 col) {
    char b[8];
    const Rgba c = unpack(col);
    std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
                  static_cast<int>(std::lround(c.b * 255)));
    return b;
  }
  static std::string fill(ImU32 col) {
    const double a = unpack(col).a;
    return " fill=\"" + colour(col) + "\"" + (a < 1 ? " fill-opacity=\"" + num(a) + "\"" : "");
  }
  static std::string stroke(ImU32 col, float width) {
    const double a = unpack(col).a;
    return " stroke=\"" + colour(col) + "\" stroke-width=\"" + num(width) + "\" stroke-linejoin=\"round\"" +
           (a < 1 ? " stroke-opacity=\"" + num(a) + "\"" : "");
  }
  static std::string points(const ImVec2* p, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) {  // appended piece by piece: GCC 12's false -Wrestrict on "" + string
      if (i) s += ' ';
      s += num(p[i].x);
      s += ',';
      s += num(p[i].y);
    }
    return s;
  }
  static std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '&') out += "&amp;";
      else if (c == '<') out += "&lt;";
      else if (c == '>') out += "&gt;";
      else if (c == '"') out += "&quot;";
      else if (c == '-' && !out.empty() && out.back() == '-') out += "&#45;";  // never "--" inside the comment
      else out += c;
    }
    return out;
  }
  std::ostringstream o_;
  int clips_ = 0, open_groups_ = 0;
};

}  // namespace

void Canvas::AddLine(const ImVec2& a, const ImVec2& b, ImU32 col, float thickness) {
  if (dl_) return dl_->AddLine(a, b, col, thickness);
  const ImVec2 p[2] = {a, b};
  page_->stroke_path(p, 2, false, col, thickness);
}
void Canvas::AddRect(const ImVec2& a, const ImVec2& b, ImU32 col, float rounding, ImDrawFlags flags, float thickness) {
  if (dl_) return dl_->AddRect(a, b, col, rounding, flags, thickness);
  page_->rect(a, b, rounding, col, false, thickness);
}
void Canvas::AddRectFilled(const ImVec2& a, const ImVec2& b, ImU32 col, float rounding) {
  if (dl_) return dl_->AddRectFilled(a, b, col, rounding);
  page_->rect(a, b, rounding, col, true, 0);
}
void Canvas::AddQuad(const ImVec2& a, const ImVec2& b, const ImVec2& c, const ImVec2& d, ImU32 col, float thickness) {
  if (dl_) return dl_->AddQuad(a, b, c, d, col, thickness);
  const ImVec2 p[4] = {a, b, c, d};
  page_->stroke_path(p, 4, true, col, thickness);
}
void Canvas::AddQuadFilled(const ImVec2& a, const ImVec2& b, const ImVec2& c, const ImVec2& d, ImU32 col) {
  if (dl_) return dl_->AddQuadFilled(a, b, c, d, col);
  const ImVec2 p[4] = {a, b, c, d};
  page_->fill_path(p, 4, col);
}
void Canvas::AddTriangle(const ImVec2& a, const ImVec2& b, const ImVec2& c, ImU32 col, float thickness) {
  if (dl_) return dl_->AddTriangle(a, b, c, col, thickness);
  const ImVec2 p[3] = {a, b, c};
  page_->stroke_path(p, 3, true, col, thickness);
}
void Canvas::AddTriangleFilled(const ImVec2& a, const ImVec2& b, const ImVec2& c, ImU32 col) {
  if (dl_) return dl_->AddTriangleFilled(a, b, c, col);
  const ImVec2 p[3] = {a, b, c};
  page_->fill_path(p, 3, col);
}
void Canvas::AddCircle(const ImVec2& c, float r, ImU32 col, int segments, float thickness) {
  if (dl_) return dl_->AddCircle(c, r, col, segments, thickness);
  page_->circle(c, r, col, false, thickness);
}
void Canvas::AddCircleFilled(const ImVec2& c, float r, ImU32 col, int segments) {
  if (dl_) return dl_->AddCircleFilled(c, r, col, segments);
  page_->circle(c, r, col, true, 0);
}
void Canvas::AddPolyline(const ImVec2* points, int n, ImU32 col, ImDrawFlags flags, float thickness) {
  if (dl_) return dl_->AddPolyline(points, n, col, flags, thickness);
  page_->stroke_path(points, n, (flags & ImDrawFlags_Closed) != 0, col, thickness);
}
void Canvas::AddConvexPolyFilled(const ImVec2* points, int n, ImU32 col) {
  if (dl_) return dl_->AddConvexPolyFilled(points, n, col);
  page_->fill_path(points, n, col);
}
void Canvas::AddBandFilled(const std::vector<ImVec2>& lower, const std::vector<ImVec2>& upper, ImU32 col) {
  const std::size_t n = std::min(lower.size(), upper.size());
  if (n < 2) return;
  if (dl_) {
    const ImDrawListFlags flags = dl_->Flags;
    dl_->Flags &= ~ImDrawListFlags_AntiAliasedFill;
    for (std::size_t i = 1; i < n; ++i) dl_->AddQuadFilled(lower[i - 1], lower[i], upper[i], upper[i - 1], col);
    dl_->Flags = flags;
    return;
  }
  std::vector<ImVec2> poly(lower.begin(), lower.begin() + static_cast<std::ptrdiff_t>(n));
  for (std::size_t i = n; i-- > 0;) poly.push_back(upper[i]);
  page_->fill_path(poly.data(), static_cast<int>(poly.size()), col);
}

void Canvas::AddText(ImFont* font, float size, const ImVec2& pos, ImU32 col, const char* text) {
  if (dl_) return dl_->AddText(font, size, pos, col, text);
  page_->text(pos.x, pos.y + font->Ascent * size / font->FontSize, static_cast<float>(size * kEmPerPixelHeight), col, text);
}
void Canvas::AddImage(Renderer& r, const Image& img, const ImVec2& a, const ImVec2& b, bool smooth) {
  if (dl_) return dl_->AddImage(r.texture(img, smooth), a, b);
  page_->image(img, a, b, smooth);
}
void Canvas::PushClipRect(const ImVec2& a, const ImVec2& b, bool intersect_with_current) {
  if (dl_) return dl_->PushClipRect(a, b, intersect_with_current);
  page_->push_clip(a, b);
}
void Canvas::PopClipRect() {
  if (dl_) return dl_->PopClipRect();
  page_->pop_clip();
}

bool is_vector_file(const std::string& filename) {
  const std::string ext = std::filesystem::path(filename).extension().string();
  return ext == ".pdf" || ext == ".svg";
}

void write_figure(Renderer& renderer, const std::string& filename, int width, int height,
                  const std::function<void(Canvas)>& draw) {
  if (std::filesystem::path(filename).extension() == ".png")
    write_png(renderer.render(width, height, [&](ImDrawList& dl) { draw(dl); }), filename);
  else
    write_vector(filename, width, height, draw);
}

void write_vector(const std::string& filename, int width, int height, const std::function<void(Canvas)>& draw) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(filename).extension().string();
  if (ext == ".svg") {
    SvgPage page(width, height);
    draw(Canvas(page));
    engine::write_file_atomically(filename, page.finish());
    return;
  }
  if (ext != ".pdf") throw engine::InputError(filename, "expected a file name ending .pdf or .svg, got \"" + ext + "\"");
  engine::AtomicFile file(filename);
  {
    CairoPage page(file.stream(), width, height);
    draw(Canvas(page));
    if (!page.finish()) throw engine::SystemError("cannot write " + filename + " (Cairo failed: full disk?)");
  }
  file.commit();
}

}  // namespace egompc::render
