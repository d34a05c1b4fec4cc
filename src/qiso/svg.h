// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Self-contained SVG figures written by qiso: the parameter domain, the modulus histogram
// with the per-edge modulus drawn on the mesh, the shaded S-isothermic panels with their
// incircles, and the convergence curve. The figures take plain data (arrays of points),
// so they do not depend on the mesh types of the pipeline.
//
// Big meshes are thinned rather than drawn element by element: faint triangles are left
// out when they would be denser than the pixels, and per-edge beads are pooled per screen
// cell (the largest value of the cell is drawn), so that a figure stays a few megabytes
// at most and readable.

#ifndef QISO_SVG_H
#define QISO_SVG_H

#include <CGAL/Quasiisothermic_layout/internal/constants.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace qiso {
namespace svg {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

constexpr double pi = CGAL::Quasiisothermic_layout::internal::pi;

struct Color
{
  double r = 0, g = 0, b = 0;
  std::string hex() const
  {
    char s[8];
    auto c = [](double x) { return int(std::lround(255 * std::clamp(x, 0.0, 1.0))); };
    std::snprintf(s, sizeof s, "#%02x%02x%02x", c(r), c(g), c(b));
    return s;
  }
  Color scaled(double f) const { return {r * f, g * f, b * f}; }
};

/// A perceptually ordered colour map from dark purple (0) through green to yellow (1).
inline Color viridis(double t)
{
  static const double table[9][3] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
                                     {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                                     {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318}, {0.993, 0.906, 0.144}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8;
  const int i = std::min(7, int(t));
  const double w = t - i;
  return {table[i][0] * (1 - w) + table[i + 1][0] * w, table[i][1] * (1 - w) + table[i + 1][1] * w,
          table[i][2] * (1 - w) + table[i + 1][2] * w};
}

inline std::string escape(const std::string& s)
{
  std::string out;
  for(char c : s)
  {
    switch(c)
    {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    default: out += c;
    }
  }
  return out;
}

/// A number with two decimals (attributes of single elements).
inline std::string number(double x)
{
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", std::isfinite(x) ? x : 0.0);
  return s;
}

/// Appends a pixel coordinate with one decimal, without trailing ".0": path data of many
/// elements, where a tenth of a pixel is below what a screen shows.
inline void append_coordinate(std::string& out, double x)
{
  if(!std::isfinite(x)) x = 0;
  long long t = std::llround(x * 10);
  if(t < 0)
  {
    out += '-';
    t = -t;
  }
  out += std::to_string(t / 10);
  if(t % 10) out += '.', out += char('0' + t % 10);
}

/// "M x y" / "L x y" path commands.
inline void append_point(std::string& out, char command, const Vec2& p)
{
  out += command;
  append_coordinate(out, p.x());
  out += ' ';
  append_coordinate(out, p.y());
}

/// Formats an axis tick value compactly.
inline std::string tick_label(double x)
{
  char s[32];
  if(x == 0) return "0";
  const double a = std::abs(x);
  if(a >= 1e5 || a < 1e-4)
    std::snprintf(s, sizeof s, "%.0e", x);
  else
    std::snprintf(s, sizeof s, "%.4g", x);
  return s;
}

/// A measured value with three significant digits, for tables and captions.
inline std::string value_label(double x)
{
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", x);
  return s;
}

/// An SVG document in pixel coordinates, y pointing down.
class Document
{
public:
  Document(double width, double height) : width_(width), height_(height) {}

  /// A CSS rule in the document's style sheet, e.g. style(".grid", "stroke:#444").
  void style(const std::string& selector, const std::string& rules) { style_ << selector << '{' << rules << "}\n"; }

  void rect(double x, double y, double w, double h, const std::string& fill, const std::string& stroke = "none",
            double stroke_width = 1)
  {
    body_ << "<rect x=\"" << number(x) << "\" y=\"" << number(y) << "\" width=\"" << number(w) << "\" height=\""
          << number(h) << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\""
          << number(stroke_width) << "\"/>\n";
  }
  void line(Vec2 a, Vec2 b, const std::string& stroke, double width = 1, const std::string& extra = "")
  {
    body_ << "<line x1=\"" << number(a.x()) << "\" y1=\"" << number(a.y()) << "\" x2=\"" << number(b.x())
          << "\" y2=\"" << number(b.y()) << "\" stroke=\"" << stroke << "\" stroke-width=\"" << number(width) << "\" "
          << extra << "/>\n";
  }
  void polyline(const std::vector<Vec2>& p, const std::string& stroke, double width = 1, bool closed = false,
                const std::string& fill = "none", const std::string& extra = "")
  {
    if(p.empty()) return;
    body_ << (closed ? "<polygon" : "<polyline") << " points=\"";
    for(const Vec2& q : p) body_ << number(q.x()) << ',' << number(q.y()) << ' ';
    body_ << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << number(width)
          << "\" stroke-linejoin=\"round\" " << extra << "/>\n";
  }
  /// A path element with the given data and attributes.
  void path(const std::string& d, const std::string& attributes)
  {
    if(d.empty()) return;
    body_ << "<path " << attributes << " d=\"" << d << "\"/>\n";
  }
  void circle(Vec2 c, double r, const std::string& fill, const std::string& stroke = "none", double width = 1)
  {
    body_ << "<circle cx=\"" << number(c.x()) << "\" cy=\"" << number(c.y()) << "\" r=\"" << number(r)
          << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << number(width) << "\"/>\n";
  }
  void text(Vec2 p, const std::string& s, double size = 12, const std::string& anchor = "start",
            const std::string& extra = "")
  {
    body_ << "<text x=\"" << number(p.x()) << "\" y=\"" << number(p.y()) << "\" font-size=\"" << number(size)
          << "\" text-anchor=\"" << anchor << "\" font-family=\"sans-serif\" " << extra << ">" << escape(s)
          << "</text>\n";
  }
  /// Text whose content is already SVG markup (for example with a superscript tspan).
  void markup_text(Vec2 p, const std::string& markup, double size = 12, const std::string& anchor = "start")
  {
    body_ << "<text x=\"" << number(p.x()) << "\" y=\"" << number(p.y()) << "\" font-size=\"" << number(size)
          << "\" text-anchor=\"" << anchor << "\" font-family=\"sans-serif\">" << markup << "</text>\n";
  }
  void raw(const std::string& s) { body_ << s; }

  void write(std::ostream& os) const
  {
    os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << number(width_) << "\" height=\""
       << number(height_) << "\" viewBox=\"0 0 " << number(width_) << ' ' << number(height_) << "\">\n";
    const std::string css = style_.str();
    if(!css.empty()) os << "<style>\n" << css << "</style>\n";
    os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" << body_.str() << "</svg>\n";
  }

private:
  double width_, height_;
  std::ostringstream style_;
  std::ostringstream body_;
};

/// Nice tick positions covering [lo, hi]; whole numbers only when `integers`.
inline std::vector<double> ticks(double lo, double hi, int target = 6, bool integers = false)
{
  std::vector<double> t;
  if(!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for(double m : {1.0, 2.0, 5.0, 10.0})
    if(raw <= m * mag)
    {
      step = m * mag;
      break;
    }
  if(integers) step = std::max(1.0, std::round(step));
  for(double x = std::ceil(lo / step) * step; x <= hi + 1e-9 * step; x += step)
    t.push_back(std::abs(x) < 1e-12 * step ? 0 : x);
  return t;
}

/// "10" with the exponent as a superscript, as SVG text markup.
inline std::string power_of_ten_markup(int e)
{
  return "10<tspan dy=\"-5\" font-size=\"8\">" + std::string(e < 0 ? "\u2212" : "") + std::to_string(std::abs(e)) +
         "</tspan>";
}

/// A rectangular plot area mapping data coordinates to pixels, with axes and labels.
class Plot
{
public:
  Plot(Document& doc, double x, double y, double w, double h, Vec2 lo, Vec2 hi, bool log_y = false,
       bool equal_aspect = false)
    : doc_(doc), x_(x), y_(y), w_(w), h_(h), lo_(lo), hi_(hi), log_y_(log_y)
  {
    if(log_y_)
    {
      lo_.y() = std::log10(std::max(lo.y(), std::numeric_limits<double>::min()));
      hi_.y() = std::log10(std::max(hi.y(), std::numeric_limits<double>::min()));
    }
    if(!(hi_.x() > lo_.x())) hi_.x() = lo_.x() + 1;
    if(!(hi_.y() > lo_.y())) hi_.y() = lo_.y() + 1;
    if(equal_aspect)
    {
      // Same scale on both axes; centre the data in the area.
      const double s = std::min(w_ / (hi_.x() - lo_.x()), h_ / (hi_.y() - lo_.y()));
      const Vec2 mid = 0.5 * (lo_ + hi_), half(0.5 * w_ / s, 0.5 * h_ / s);
      lo_ = mid - half;
      hi_ = mid + half;
    }
  }
  Vec2 map(Vec2 p) const
  {
    const double yv = log_y_ ? std::log10(std::max(p.y(), std::numeric_limits<double>::min())) : p.y();
    return Vec2(x_ + (p.x() - lo_.x()) / (hi_.x() - lo_.x()) * w_, y_ + h_ - (yv - lo_.y()) / (hi_.y() - lo_.y()) * h_);
  }
  double scale_x() const { return w_ / (hi_.x() - lo_.x()); }
  Vec2 lo() const { return lo_; }
  Vec2 hi() const { return hi_; }

  /// The frame, ticks with labels and light grid lines, and the axis titles.
  void axes(const std::string& xlabel, const std::string& ylabel, bool integer_x = false, bool grid_lines = true)
  {
    for(double t : ticks(lo_.x(), hi_.x(), 6, integer_x))
    {
      const double px = x_ + (t - lo_.x()) / (hi_.x() - lo_.x()) * w_;
      if(grid_lines) doc_.line(Vec2(px, y_), Vec2(px, y_ + h_), "#e6e6e6", 0.7);
      doc_.line(Vec2(px, y_ + h_), Vec2(px, y_ + h_ + 5), "#333");
      doc_.text(Vec2(px, y_ + h_ + 18), tick_label(t), 11, "middle");
    }
    if(log_y_)
    {
      const int first = int(std::ceil(lo_.y() - 1e-9)), last = int(std::floor(hi_.y() + 1e-9));
      const int every = std::max(1, (last - first) / 10 + 1); // at most about ten labels
      for(int e = first; e <= last; ++e)
      {
        const double py = y_ + h_ - (e - lo_.y()) / (hi_.y() - lo_.y()) * h_;
        if(grid_lines) doc_.line(Vec2(x_, py), Vec2(x_ + w_, py), "#e6e6e6", 0.7);
        doc_.line(Vec2(x_ - (e % every == 0 ? 5 : 3), py), Vec2(x_, py), "#333");
        if(e % every == 0) doc_.markup_text(Vec2(x_ - 8, py + 4), power_of_ten_markup(e), 11, "end");
      }
    }
    else
      for(double t : ticks(lo_.y(), hi_.y()))
      {
        const double py = y_ + h_ - (t - lo_.y()) / (hi_.y() - lo_.y()) * h_;
        if(grid_lines) doc_.line(Vec2(x_, py), Vec2(x_ + w_, py), "#e6e6e6", 0.7);
        doc_.line(Vec2(x_ - 5, py), Vec2(x_, py), "#333");
        doc_.text(Vec2(x_ - 8, py + 4), tick_label(t), 11, "end");
      }
    doc_.rect(x_, y_, w_, h_, "none", "#333", 1);
    doc_.text(Vec2(x_ + w_ / 2, y_ + h_ + 38), xlabel, 13, "middle");
    doc_.text(Vec2(x_ - 54, y_ + h_ / 2), ylabel, 13, "middle",
              "transform=\"rotate(-90 " + number(x_ - 54) + " " + number(y_ + h_ / 2) + ")\"");
  }
  /// Starts a group clipped to the plot area.
  void clip_begin(const std::string& id)
  {
    doc_.raw("<clipPath id=\"" + id + "\"><rect x=\"" + number(x_) + "\" y=\"" + number(y_) + "\" width=\"" +
             number(w_) + "\" height=\"" + number(h_) + "\"/></clipPath>\n<g clip-path=\"url(#" + id + ")\">\n");
  }
  void clip_end() { doc_.raw("</g>\n"); }

private:
  Document& doc_;
  double x_, y_, w_, h_;
  Vec2 lo_, hi_;
  bool log_y_;
};

/// A vertical colour bar for values in [lo, hi]; `top_open`: values above hi are drawn as hi.
inline void colour_bar(Document& doc, double x, double y, double h, double lo, double hi, const std::string& label,
                       bool top_open = false)
{
  const int n = 64;
  for(int i = 0; i < n; ++i)
    doc.rect(x, y + h - (i + 1) * h / n, 16, h / n + 0.5, viridis((i + 0.5) / n).hex());
  doc.rect(x, y, 16, h, "none", "#333");
  for(double t : ticks(lo, hi, 5))
  {
    const double py = y + h - (t - lo) / (hi - lo) * h;
    doc.line(Vec2(x + 16, py), Vec2(x + 21, py), "#333");
    doc.text(Vec2(x + 24, py + 4), tick_label(t), 11);
  }
  if(top_open) doc.text(Vec2(x + 24, y + 4), "\u2265 " + tick_label(hi), 11);
  doc.text(Vec2(x + 8, y - 12), label, 12, "middle");
}

// ---------------------------------------------------------------------------------------
// Orthographic views of 3D surfaces.
// ---------------------------------------------------------------------------------------

/// A view direction (from the viewer into the scene) and the direction that is up on screen.
struct View
{
  Vec3 forward = -Vec3::UnitZ();
  Vec3 up = Vec3::UnitY();
};

/// The default view of a roof-like disk: from the side its interior bulges to (a dome or a
/// roof from above, its supports at the boundary), tilted by 35 degrees about the axis of
/// its longest extent, so that the relief shows and the surface fills the width.
///
/// `faces` are the polygons of the surface (for the mean normal), `points` its vertices and
/// `boundary` the vertices of its boundary.
inline View default_view(const std::vector<std::vector<Vec3>>& faces, const std::vector<Vec3>& points,
                         const std::vector<Vec3>& boundary)
{
  Vec3 n = Vec3::Zero();
  for(const auto& f : faces)
    for(std::size_t i = 1; i + 1 < f.size(); ++i) n += (f[i] - f[0]).cross(f[i + 1] - f[0]);
  if(!(n.norm() > 0)) n = Vec3::UnitZ();
  n.normalize();
  Vec3 mean = Vec3::Zero();
  for(const Vec3& p : points) mean += p;
  mean /= double(std::max<std::size_t>(1, points.size()));
  if(!boundary.empty())
  {
    Vec3 rim = Vec3::Zero();
    for(const Vec3& p : boundary) rim += p;
    rim /= double(boundary.size());
    if((mean - rim).dot(n) < 0) n = -n; // look at the side the interior bulges to
  }
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for(const Vec3& p : points)
  {
    Vec3 q = p - mean;
    q -= q.dot(n) * n;
    C += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  Vec3 axis = eig.eigenvectors().col(2);
  if(!(axis.norm() > 0) || std::abs(axis.dot(n)) > 0.9) axis = n.unitOrthogonal();
  axis = (axis - axis.dot(n) * n).normalized();
  const Eigen::AngleAxisd rotation(35.0 * pi / 180, axis);
  View v;
  v.forward = (rotation * (-n)).normalized();
  v.up = (rotation * n).normalized();
  return v;
}

/// Maps 3D points to the pixels of a rectangle, orthographically along a `View`.
struct Camera
{
  Vec3 right, up, forward; // forward points into the scene
  double scale = 1;
  Vec2 offset = Vec2::Zero();

  /// Fits `points` into the rectangle (x, y, width, height) with a margin.
  static Camera fitting(const std::vector<Vec3>& points, const View& view, double x, double y, double width,
                        double height, double margin)
  {
    Camera c;
    c.forward = view.forward.normalized();
    c.right = c.forward.cross(view.up);
    if(c.right.norm() < 1e-9) c.right = c.forward.unitOrthogonal();
    c.right.normalize();
    c.up = c.right.cross(c.forward).normalized();
    Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
    for(const Vec3& p : points)
    {
      const Vec2 q(p.dot(c.right), p.dot(c.up));
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    if(points.empty()) lo = hi = Vec2::Zero();
    const Vec2 ext = (hi - lo).cwiseMax(Vec2(1e-300, 1e-300));
    c.scale = std::min((width - 2 * margin) / ext.x(), (height - 2 * margin) / ext.y());
    const Vec2 mid = 0.5 * (lo + hi);
    c.offset = Vec2(x + width / 2 - c.scale * mid.x(), y + height / 2 + c.scale * mid.y());
    return c;
  }
  Vec2 project(const Vec3& p) const { return Vec2(offset.x() + scale * p.dot(right), offset.y() - scale * p.dot(up)); }
  double depth(const Vec3& p) const { return p.dot(forward); }
};

namespace internal {

inline Vec3 polygon_normal(const std::vector<Vec3>& f)
{
  Vec3 n = Vec3::Zero();
  for(std::size_t k = 1; k + 1 < f.size(); ++k) n += (f[k] - f[0]).cross(f[k + 1] - f[0]);
  return n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
}

inline double mean_depth(const Camera& cam, const std::vector<Vec3>& f)
{
  double d = 0;
  for(const Vec3& p : f) d += cam.depth(p);
  return d / double(std::max<std::size_t>(1, f.size()));
}

/// The order in which to paint faces: farthest first (painter's algorithm).
inline std::vector<std::size_t> painter_order(const Camera& cam, const std::vector<std::vector<Vec3>>& faces)
{
  std::vector<double> depth(faces.size());
  for(std::size_t i = 0; i < faces.size(); ++i) depth[i] = mean_depth(cam, faces[i]);
  std::vector<std::size_t> order(faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });
  return order;
}

/// Levels of a Lambert shading of `base`, as CSS classes prefix0..prefix(levels-1). With
/// `same_stroke` the class also strokes in the fill colour, which closes the hairline gaps
/// between neighbouring faces; without it the elements keep their own stroke (panel edges).
inline void shading_classes(Document& doc, const std::string& prefix, const Color& base, int levels,
                            bool same_stroke = true)
{
  for(int i = 0; i < levels; ++i)
  {
    const std::string c = base.scaled(0.55 + 0.45 * (i + 0.5) / levels).hex();
    doc.style("." + prefix + std::to_string(i), "fill:" + c + (same_stroke ? ";stroke:" + c : std::string()));
  }
}

inline int shade_level(const Vec3& normal, const Vec3& light, int levels)
{
  return std::clamp(int(std::abs(normal.dot(light)) * levels), 0, levels - 1);
}

} // namespace internal

// ---------------------------------------------------------------------------------------
// The parameter domain (layout.svg).
// ---------------------------------------------------------------------------------------

/// The parameter domain of layout.obj, in grid units.
struct Layout_figure
{
  std::vector<std::array<Vec2, 3>> triangles; ///< per-corner uv of every face
  std::vector<char> flipped;                  ///< per face: negative or zero area in the layout
  std::vector<std::vector<Vec2>> domain;      ///< closed loops around the cut disk
  std::vector<std::array<Vec2, 2>> boundary;  ///< boundary edges
  std::vector<std::array<Vec2, 2>> seams;     ///< cut edges of the cones and boundary loops, both sides
  std::vector<std::array<Vec2, 2>> handle_seams; ///< cut edges of the handle loops, both sides
  std::vector<std::pair<Vec2, int>> cones;    ///< uv of every cone copy and its curvature / pi
  std::string title, subtitle;
};

inline void write_layout_svg(std::ostream& os, const Layout_figure& fig)
{
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for(const auto& t : fig.triangles)
    for(const Vec2& p : t) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if(fig.triangles.empty()) lo = Vec2(0, 0), hi = Vec2(1, 1);
  const Vec2 pad = 0.02 * (hi - lo).cwiseMax(Vec2(1e-9, 1e-9));
  lo -= pad;
  hi += pad;
  const double W = 900, H = 960, left = 90, top = 78, size = 760;
  Document doc(W, H);
  Plot plot(doc, left, top, size, size, lo, hi, false, true);
  doc.text(Vec2(W / 2, 28), fig.title.empty() ? "Parameter domain" : fig.title, 17, "middle", "font-weight=\"bold\"");
  doc.text(Vec2(W / 2, 50), fig.subtitle, 12, "middle");

  // The domain, filled; the grid is clipped to it.
  std::string domain;
  for(const auto& loop : fig.domain)
  {
    for(std::size_t i = 0; i < loop.size(); ++i) append_point(domain, i ? 'L' : 'M', plot.map(loop[i]));
    domain += 'Z';
  }
  plot.clip_begin("frame");
  doc.path(domain, "fill=\"#eaf0f7\" stroke=\"none\"");

  // Triangles faintly, when they are not denser than the pixels.
  double uv_length = 0;
  for(const auto& t : fig.triangles) uv_length += (t[1] - t[0]).norm() + (t[2] - t[1]).norm() + (t[0] - t[2]).norm();
  const double pixel_length = fig.triangles.empty() ? 0 : plot.scale_x() * uv_length / (3.0 * fig.triangles.size());
  const bool draw_triangles = pixel_length >= 2.5 && fig.triangles.size() <= 60000;
  if(draw_triangles)
  {
    std::string d;
    d.reserve(fig.triangles.size() * 36);
    for(const auto& t : fig.triangles)
    {
      append_point(d, 'M', plot.map(t[0]));
      append_point(d, 'L', plot.map(t[1]));
      append_point(d, 'L', plot.map(t[2]));
      d += 'Z';
    }
    doc.path(d, "fill=\"none\" stroke=\"#b4c0cc\" stroke-width=\"" + number(pixel_length < 6 ? 0.2 : 0.3) + "\"");
  }
  std::string flipped;
  std::size_t flipped_count = 0;
  for(std::size_t i = 0; i < fig.triangles.size() && i < fig.flipped.size(); ++i)
    if(fig.flipped[i])
    {
      ++flipped_count;
      append_point(flipped, 'M', plot.map(fig.triangles[i][0]));
      append_point(flipped, 'L', plot.map(fig.triangles[i][1]));
      append_point(flipped, 'L', plot.map(fig.triangles[i][2]));
      flipped += 'Z';
    }
  doc.path(flipped, "fill=\"#ff7f0e\" stroke=\"#ff7f0e\" stroke-width=\"1\"");

  // The integer grid, inside the domain; every k-th line when there are too many.
  const Vec2 plo = plot.lo(), phi = plot.hi();
  int every = 1000; // grid lines at least 3 pixels apart
  for(int k : {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000})
    if(plot.scale_x() * k >= 3)
    {
      every = k;
      break;
    }
  if(!domain.empty()) doc.raw("<clipPath id=\"domain\"><path d=\"" + domain + "\"/></clipPath>\n");
  {
    std::string d;
    for(double u = std::ceil(plo.x() / every) * every; u <= phi.x(); u += every)
    {
      append_point(d, 'M', plot.map(Vec2(u, plo.y())));
      append_point(d, 'L', plot.map(Vec2(u, phi.y())));
    }
    for(double v = std::ceil(plo.y() / every) * every; v <= phi.y(); v += every)
    {
      append_point(d, 'M', plot.map(Vec2(plo.x(), v)));
      append_point(d, 'L', plot.map(Vec2(phi.x(), v)));
    }
    const double width = std::clamp(0.08 * plot.scale_x() * every, 0.35, 1.0);
    doc.path(d, std::string(domain.empty() ? "" : "clip-path=\"url(#domain)\" ") +
                  "fill=\"none\" stroke=\"#3d6ea5\" stroke-width=\"" + number(width) + "\"");
  }
  {
    std::string d;
    for(const auto& s : fig.seams) append_point(d, 'M', plot.map(s[0])), append_point(d, 'L', plot.map(s[1]));
    doc.path(d, "class=\"cuts\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.6\" stroke-dasharray=\"5,3\"");
  }
  if(!fig.handle_seams.empty())
  {
    std::string d;
    for(const auto& s : fig.handle_seams) append_point(d, 'M', plot.map(s[0])), append_point(d, 'L', plot.map(s[1]));
    doc.path(d, "class=\"handle-cuts\" fill=\"none\" stroke=\"#9467bd\" stroke-width=\"1.8\" stroke-dasharray=\"9,3\"");
  }
  {
    std::string d;
    for(const auto& b : fig.boundary) append_point(d, 'M', plot.map(b[0])), append_point(d, 'L', plot.map(b[1]));
    doc.path(d, "fill=\"none\" stroke=\"#111\" stroke-width=\"1.8\" stroke-linecap=\"round\"");
  }
  for(const auto& c : fig.cones)
  {
    const Vec2 p = plot.map(c.first);
    const bool positive = c.second > 0;
    doc.raw("<circle class=\"cone " + std::string(positive ? "positive" : "negative") + "\" cx=\"" + number(p.x()) +
            "\" cy=\"" + number(p.y()) + "\" r=\"8\" fill=\"" + (positive ? "#d62728" : "#1f77b4") +
            "\" stroke=\"white\" stroke-width=\"1.5\"/>\n");
    doc.text(p + Vec2(0, 4.5), positive ? "+" : "\u2212", 13, "middle", "fill=\"white\" font-weight=\"bold\"");
  }
  plot.clip_end();
  plot.axes("u (grid units)", "v (grid units)", false, false);

  // Legend.
  double lx = left, ly = top + size + 58;
  auto advance = [&](double w) { lx += w; };
  doc.line(Vec2(lx, ly), Vec2(lx + 28, ly), "#3d6ea5", 1);
  doc.text(Vec2(lx + 34, ly + 4), every == 1 ? "integer grid (quad edges)" : "every " + std::to_string(every) + "th grid line", 12);
  advance(205);
  doc.line(Vec2(lx, ly), Vec2(lx + 28, ly), "#111", 2);
  doc.text(Vec2(lx + 34, ly + 4), "boundary", 12);
  advance(100);
  doc.line(Vec2(lx, ly), Vec2(lx + 28, ly), "#d62728", 1.6, "stroke-dasharray=\"5,3\"");
  doc.text(Vec2(lx + 34, ly + 4), fig.handle_seams.empty() ? "cuts" : "cone cuts", 12);
  advance(fig.handle_seams.empty() ? 75 : 105);
  if(!fig.handle_seams.empty())
  {
    doc.line(Vec2(lx, ly), Vec2(lx + 28, ly), "#9467bd", 1.8, "stroke-dasharray=\"9,3\"");
    doc.text(Vec2(lx + 34, ly + 4), "handle cuts", 12);
    advance(115);
  }
  doc.circle(Vec2(lx + 7, ly), 7, "#d62728");
  doc.text(Vec2(lx + 7, ly + 4), "+", 11, "middle", "fill=\"white\" font-weight=\"bold\"");
  doc.text(Vec2(lx + 19, ly + 4), "cone +\u03c0 (angle \u03c0)", 12);
  advance(145);
  doc.circle(Vec2(lx + 7, ly), 7, "#1f77b4");
  doc.text(Vec2(lx + 7, ly + 4), "\u2212", 11, "middle", "fill=\"white\" font-weight=\"bold\"");
  doc.text(Vec2(lx + 19, ly + 4), "cone \u2212\u03c0 (angle 3\u03c0)", 12);
  ly += 22;
  lx = left;
  doc.rect(lx, ly - 7, 28, 12, "#eaf0f7", "#b4c0cc", 0.5);
  doc.text(Vec2(lx + 34, ly + 4),
           draw_triangles ? "input triangles, laid out"
                          : "laid-out domain (" + std::to_string(fig.triangles.size()) +
                              " triangles, too small to draw one by one)",
           12);
  if(flipped_count > 0)
  {
    doc.rect(lx + 330, ly - 7, 28, 12, "#ff7f0e");
    doc.text(Vec2(lx + 364, ly + 4), std::to_string(flipped_count) + " flipped triangles", 12);
  }
  doc.write(os);
}

// ---------------------------------------------------------------------------------------
// The modulus (modulus.svg).
// ---------------------------------------------------------------------------------------

/// The modulus Q per edge: a histogram, and the mesh with a bead per edge whose size and
/// colour show Q (the paper's Fig. 6).
struct Modulus_figure
{
  std::vector<double> modulus;            ///< Q per edge, radians
  std::vector<std::array<Vec3, 2>> edges; ///< the 3D edges, same order
  std::vector<char> boundary_edge;        ///< per edge
  std::vector<std::array<long, 2>> edge_faces; ///< per edge, the indices of its faces (-1: none)
  std::vector<std::vector<Vec3>> faces;   ///< the surface, shaded beneath the beads
  std::vector<std::vector<Vec3>> boundary_loops; ///< drawn filled instead of the faces for big meshes
  View view;
  double mean = 0, max = 0, stddev = 0;
  std::string title, subtitle;
};

inline void write_modulus_svg(std::ostream& os, const Modulus_figure& fig)
{
  const double W = 1320, H = 660;
  Document doc(W, H);
  doc.text(Vec2(W / 2, 28), fig.title.empty() ? "Quasiisothermic modulus Q per edge" : fig.title, 17, "middle",
           "font-weight=\"bold\"");
  doc.text(Vec2(W / 2, 50), fig.subtitle, 12, "middle");

  // Colour range: up to the 98th percentile, so that a few outliers do not wash it out.
  std::vector<double> sorted = fig.modulus;
  std::sort(sorted.begin(), sorted.end());
  const double top = sorted.empty() ? 1 : std::max(1e-9, sorted[std::size_t(0.98 * double(sorted.size() - 1))]);
  const bool clipped = !sorted.empty() && sorted.back() > top;

  // Histogram, bars coloured as the beads.
  const int bins = 40;
  std::vector<double> count(bins, 0);
  for(double q : fig.modulus) count[std::size_t(std::clamp(int(q / top * bins), 0, bins - 1))] += 1;
  const double highest = std::max(1.0, *std::max_element(count.begin(), count.end()));
  const double hx = 96, hy = 90, hw = 470, hh = 430;
  Plot hist(doc, hx, hy, hw, hh, Vec2(0, 0), Vec2(top, highest * 1.08));
  for(int i = 0; i < bins; ++i)
  {
    if(count[i] == 0) continue;
    const Vec2 a = hist.map(Vec2(top * i / bins, 0)), b = hist.map(Vec2(top * (i + 1) / bins, count[i]));
    doc.rect(a.x(), b.y(), b.x() - a.x(), a.y() - b.y(), viridis((i + 0.5) / bins).hex(), "white", 0.5);
  }
  if(fig.mean > 0 && fig.mean <= top)
  {
    const Vec2 m = hist.map(Vec2(fig.mean, 0));
    doc.line(m, Vec2(m.x(), hy), "#c0392b", 1.4, "stroke-dasharray=\"5,3\"");
    doc.text(Vec2(m.x() + 4, hy + 14), "mean", 11, "start", "fill=\"#c0392b\"");
  }
  hist.axes(clipped ? "Q (radians); the last bar counts Q \u2265 " + tick_label(top) : "Q (radians)", "edges");

  // Table 1 of the paper.
  std::size_t boundary_edges = 0;
  for(char b : fig.boundary_edge) boundary_edges += b ? 1 : 0;
  {
    const double tx = hx + hw - 190, ty = hy + 30;
    doc.rect(tx - 10, ty - 16, 196, 100, "white", "#999", 0.8);
    const std::string rows[5][2] = {{"#E", std::to_string(fig.modulus.size())},
                                    {"#\u2202E", std::to_string(boundary_edges)},
                                    {"Q mean", value_label(fig.mean) + " rad"},
                                    {"Q max", value_label(fig.max) + " rad"},
                                    {"Q \u03c3", value_label(fig.stddev) + " rad"}};
    for(int r = 0; r < 5; ++r)
    {
      doc.text(Vec2(tx, ty + 18 * r), rows[r][0], 12);
      doc.text(Vec2(tx + 176, ty + 18 * r), rows[r][1], 12, "end");
    }
  }

  // The mesh with beads, in the default view.
  std::vector<Vec3> points;
  for(const auto& f : fig.faces) points.insert(points.end(), f.begin(), f.end());
  for(const auto& e : fig.edges) points.push_back(e[0]), points.push_back(e[1]);
  const double px = 630, py = 66, pw = 580, ph = 540;
  const Camera cam = Camera::fitting(points, fig.view, px, py, pw, ph, 12);
  const Vec3 light = (-0.8 * cam.forward + 0.5 * cam.up - 0.35 * cam.right).normalized();
  const int levels = 12;
  internal::shading_classes(doc, "s", Color{0.93, 0.94, 0.96}, levels);
  internal::shading_classes(doc, "b", Color{0.93, 0.88, 0.80}, levels);
  const int colours = 24;
  double mean_length = 0;
  for(const auto& e : fig.edges) mean_length += cam.scale * (e[1] - e[0]).norm();
  mean_length /= double(std::max<std::size_t>(1, fig.edges.size()));
  // Bead diameter grows with Q, from 0.15 to 0.7 of the mean edge length on screen.
  auto bead_width = [&](int c) { return std::max(0.8, mean_length * (0.15 + 0.55 * (c + 0.5) / colours)); };
  for(int c = 0; c < colours; ++c)
    doc.style(".q" + std::to_string(c), "fill:none;stroke-linecap:round;stroke:" + viridis((c + 0.5) / colours).hex() +
                                          ";stroke-width:" + number(bead_width(c)));
  auto colour_of = [&](double q) { return std::clamp(int(q / top * colours), 0, colours - 1); };

  // Pooling for big meshes: one bead per screen cell, the largest Q of the cell.
  std::vector<std::size_t> beads(fig.edges.size());
  std::iota(beads.begin(), beads.end(), 0);
  double cell = 0;
  if(fig.edges.size() > 12000)
  {
    cell = std::max(3.0, std::sqrt(pw * ph / 12000.0));
    std::map<std::pair<long, long>, std::size_t> best;
    for(std::size_t i : beads)
    {
      const Vec2 m = cam.project(0.5 * (fig.edges[i][0] + fig.edges[i][1]));
      const auto key = std::make_pair(long(std::floor(m.x() / cell)), long(std::floor(m.y() / cell)));
      const auto it = best.find(key);
      if(it == best.end() || fig.modulus[i] > fig.modulus[it->second]) best[key] = i;
    }
    beads.clear();
    for(const auto& kv : best) beads.push_back(kv.second);
    for(int c = 0; c < colours; ++c)
      doc.style(".q" + std::to_string(c), "fill:none;stroke-linecap:round;stroke:" +
                                            viridis((c + 0.5) / colours).hex() + ";stroke-width:" +
                                            number(cell * (0.3 + 0.6 * (c + 0.5) / colours)));
  }

  // When every face faces the viewer, the surface hides nothing: faces first, grouped by
  // shade, then the beads grouped by colour. Otherwise faces and beads are painted
  // together, farthest first, a bead just in front of its edge.
  std::vector<Vec3> normals(fig.faces.size());
  bool all_front = true;
  for(std::size_t i = 0; i < fig.faces.size(); ++i)
  {
    normals[i] = internal::polygon_normal(fig.faces[i]);
    all_front = all_front && normals[i].dot(cam.forward) <= 0;
  }
  const bool draw_faces = fig.faces.size() <= 40000;
  if(!draw_faces)
  {
    std::string d;
    for(const auto& loop : fig.boundary_loops)
    {
      for(std::size_t k = 0; k < loop.size(); ++k) append_point(d, k ? 'L' : 'M', cam.project(loop[k]));
      d += 'Z';
    }
    doc.path(d, "fill=\"#e4e7eb\" stroke=\"#777\" stroke-width=\"0.8\"");
  }
  std::vector<double> face_depth(fig.faces.size());
  for(std::size_t i = 0; i < fig.faces.size(); ++i) face_depth[i] = internal::mean_depth(cam, fig.faces[i]);
  struct Item
  {
    double depth;
    std::size_t index;
    bool bead;
  };
  std::vector<Item> items;
  if(draw_faces)
    for(std::size_t i = 0; i < fig.faces.size(); ++i)
      if(fig.faces[i].size() >= 3) items.push_back({face_depth[i], i, false});
  for(std::size_t i : beads)
  {
    // After both faces of the edge.
    double depth = 0.5 * cam.depth(fig.edges[i][0] + fig.edges[i][1]);
    if(i < fig.edge_faces.size())
      for(long f : fig.edge_faces[i])
        if(f >= 0 && std::size_t(f) < face_depth.size()) depth = std::min(depth, face_depth[std::size_t(f)]);
    items.push_back({all_front ? -1e300 : depth, i, true});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    if(a.bead != b.bead && a.depth == b.depth) return !a.bead;
    return a.depth > b.depth;
  });
  if(all_front) // group the beads by colour, keeping faces first
    std::stable_sort(items.begin(), items.end(), [&](const Item& a, const Item& b) {
      if(a.bead != b.bead) return !a.bead;
      return a.bead && colour_of(fig.modulus[a.index]) < colour_of(fig.modulus[b.index]);
    });
  {
    // Consecutive items of one class share a path element.
    std::string d, current;
    auto flush = [&]() {
      if(!d.empty()) doc.path(d, "class=\"" + current + "\"" + (current[0] == 'q' ? "" : " stroke-width=\"0.4\""));
      d.clear();
    };
    for(const Item& item : items)
    {
      std::string cls;
      if(item.bead)
        cls = "q" + std::to_string(colour_of(fig.modulus[item.index]));
      else
        cls = (normals[item.index].dot(cam.forward) <= 0 ? "s" : "b") +
              std::to_string(internal::shade_level(normals[item.index], light, levels));
      if(cls != current) flush(), current = cls;
      if(item.bead)
      {
        append_point(d, 'M', cam.project(0.5 * (fig.edges[item.index][0] + fig.edges[item.index][1])));
        d += "h0.01";
      }
      else
      {
        const auto& f = fig.faces[item.index];
        for(std::size_t k = 0; k < f.size(); ++k) append_point(d, k ? 'L' : 'M', cam.project(f[k]));
        d += 'Z';
      }
    }
    flush();
  }
  colour_bar(doc, px + pw + 28, 130, 380, 0, top, "Q (rad)", clipped);
  doc.text(Vec2(px + pw / 2, H - 34),
           cell > 0 ? "one bead per " + number(cell) + " px cell, showing the largest Q of its edges: larger and "
                                                       "lighter = farther from the curvature lines"
                    : "one bead per edge: larger and lighter = farther from the curvature lines",
           12, "middle");
  doc.text(Vec2(px + pw / 2, H - 16), "orthographic view; brown faces are seen from their back", 11, "middle",
           "fill=\"#666\"");
  doc.write(os);
}

// ---------------------------------------------------------------------------------------
// The S-isothermic panels (s_isothermic.svg).
// ---------------------------------------------------------------------------------------

/// The optimised panels and their incircles, shaded, in an orthographic view.
struct Panels_figure
{
  std::vector<std::vector<Vec3>> faces;
  struct Circle
  {
    std::size_t face;
    Vec3 centre, normal;
    double radius;
  };
  std::vector<Circle> circles;
  View view;
  std::string title, subtitle;
};

inline void write_panels_svg(std::ostream& os, const Panels_figure& fig)
{
  std::vector<Vec3> points;
  for(const auto& f : fig.faces) points.insert(points.end(), f.begin(), f.end());
  // The width is fixed; the height follows the surface's extent on screen, so that a wide
  // roof does not float in empty space.
  const double W = 1100, top = 62, bottom = 44, margin = 10;
  double H = 880;
  {
    const Camera trial = Camera::fitting(points, fig.view, 20, top, W - 40, H - top - bottom, margin);
    double lo = 1e300, hi = -1e300;
    for(const Vec3& p : points) lo = std::min(lo, trial.project(p).y()), hi = std::max(hi, trial.project(p).y());
    if(!points.empty()) H = std::clamp(hi - lo + 2 * margin + top + bottom + 20, 480.0, H);
  }
  Document doc(W, H);
  doc.text(Vec2(W / 2, 28), fig.title.empty() ? "S-isothermic panels and incircles" : fig.title, 17, "middle",
           "font-weight=\"bold\"");
  doc.text(Vec2(W / 2, 50), fig.subtitle, 12, "middle");
  const Camera cam = Camera::fitting(points, fig.view, 20, top, W - 40, H - top - bottom, margin);
  // Light from the upper left, grazing enough that the relief shows in the shading.
  const Vec3 light = (-0.8 * cam.forward + 0.5 * cam.up - 0.35 * cam.right).normalized();
  const int levels = 16;
  internal::shading_classes(doc, "f", Color{0.66, 0.80, 0.92}, levels, false);
  internal::shading_classes(doc, "k", Color{0.86, 0.76, 0.62}, levels, false);

  double length = 0;
  std::size_t edges = 0;
  for(const auto& f : fig.faces)
    for(std::size_t k = 0; k < f.size(); ++k, ++edges) length += cam.scale * (f[(k + 1) % f.size()] - f[k]).norm();
  length /= double(std::max<std::size_t>(1, edges));
  const double edge_width = std::clamp(0.05 * length, 0.2, 0.8), circle_width = std::clamp(0.07 * length, 0.25, 1.1);
  doc.style(".c", "fill:none;stroke:#c0392b;stroke-width:" + number(circle_width));

  std::vector<std::vector<const Panels_figure::Circle*>> circles_of(fig.faces.size());
  for(const auto& c : fig.circles)
    if(c.face < fig.faces.size()) circles_of[c.face].push_back(&c);
  for(std::size_t i : internal::painter_order(cam, fig.faces))
  {
    const auto& f = fig.faces[i];
    if(f.size() < 3) continue;
    const Vec3 n = internal::polygon_normal(f);
    const bool facing = n.dot(cam.forward) <= 0;
    std::string d;
    for(std::size_t k = 0; k < f.size(); ++k) append_point(d, k ? 'L' : 'M', cam.project(f[k]));
    d += 'Z';
    doc.path(d, "class=\"" + std::string(facing ? "f" : "k") + std::to_string(internal::shade_level(n, light, levels)) +
                  "\" stroke=\"#26323f\" stroke-width=\"" + number(edge_width) + "\" stroke-linejoin=\"round\"");
    for(const auto* c : circles_of[i])
    {
      // The orthographic image of a circle is an ellipse: its major axis is the direction
      // of the circle's plane that is orthogonal to the view, at full length.
      Vec3 a = cam.forward.cross(c->normal);
      if(a.norm() < 1e-9) a = c->normal.unitOrthogonal();
      a.normalize();
      const Vec3 b = c->normal.normalized().cross(a);
      const Vec2 o = cam.project(c->centre);
      const Vec2 pa = cam.project(c->centre + c->radius * a) - o, pb = cam.project(c->centre + c->radius * b) - o;
      if(pa.norm() < 0.6) continue; // smaller than a pixel
      const double angle = std::atan2(pa.y(), pa.x()) * 180 / pi;
      doc.raw("<ellipse class=\"c\" cx=\"" + number(o.x()) + "\" cy=\"" + number(o.y()) + "\" rx=\"" +
              number(pa.norm()) + "\" ry=\"" + number(std::max(0.05, pb.norm())) + "\" transform=\"rotate(" +
              number(angle) + " " + number(o.x()) + " " + number(o.y()) + ")\"/>\n");
    }
  }
  const double ly = H - 22;
  doc.rect(30, ly - 11, 14, 14, Color{0.66, 0.80, 0.92}.hex(), "#26323f", 0.6);
  doc.text(Vec2(50, ly), "front side", 12);
  doc.rect(130, ly - 11, 14, 14, Color{0.86, 0.76, 0.62}.hex(), "#26323f", 0.6);
  doc.text(Vec2(150, ly), "back side", 12);
  doc.raw("<ellipse cx=\"247\" cy=\"" + number(ly - 4) + "\" rx=\"8\" ry=\"6\" fill=\"none\" stroke=\"#c0392b\" "
          "stroke-width=\"1.2\"/>\n");
  doc.text(Vec2(260, ly), "incircle", 12);
  doc.text(Vec2(W - 30, ly), "orthographic, shaded; farther panels drawn first", 12, "end", "fill=\"#666\"");
  doc.write(os);
}

// ---------------------------------------------------------------------------------------
// The convergence curve (convergence.svg).
// ---------------------------------------------------------------------------------------

/// Energy per iteration on a log scale (the paper's Fig. 10), one curve per series.
struct Convergence_figure
{
  struct Series
  {
    std::string name;
    std::vector<double> values; ///< per iteration, the first at iteration 0
    bool bold = false;
    bool dashed = false;
    std::string group; ///< a heading in the legend before this series, if any
  };
  std::vector<Series> series;
  std::string title, subtitle, y_label = "energy (log scale)";
};

inline void write_convergence_svg(std::ostream& os, const Convergence_figure& fig)
{
  const double W = 960, H = 600;
  Document doc(W, H);
  doc.text(Vec2(W / 2, 28), fig.title.empty() ? "S-isothermic optimisation: energy per iteration" : fig.title, 17,
           "middle", "font-weight=\"bold\"");
  doc.text(Vec2(W / 2, 50), fig.subtitle, 12, "middle");
  double lo = 1e300, hi = 0;
  std::size_t length = 1;
  for(const auto& s : fig.series)
  {
    length = std::max(length, s.values.size());
    for(double v : s.values)
      if(v > 0 && std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if(!(hi > 0)) lo = 1e-12, hi = 1;
  lo = std::pow(10.0, std::floor(std::log10(lo)));
  hi = std::pow(10.0, std::ceil(std::log10(hi)));
  if(!(hi > lo)) hi = lo * 10;
  Plot plot(doc, 100, 72, 540, 440, Vec2(0, lo), Vec2(double(std::max<std::size_t>(1, length - 1)), hi), true);
  plot.axes("iteration", fig.y_label, true);
  const char* palette[] = {"#111111", "#7f7f7f", "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                           "#e377c2", "#17becf"};
  bool zeros = false;
  // The first series last, on top.
  for(std::size_t k = fig.series.size(); k-- > 0;)
  {
    const auto& s = fig.series[k];
    std::vector<Vec2> p;
    for(std::size_t i = 0; i < s.values.size(); ++i)
    {
      const double v = s.values[i];
      if(v > 0 && std::isfinite(v)) p.push_back(plot.map(Vec2(double(i), v)));
      else zeros = true;
    }
    const std::string colour = palette[k % 10];
    doc.polyline(p, colour, s.bold ? 2.4 : 1.4, false, "none", s.dashed ? "stroke-dasharray=\"6,3\"" : "");
    for(const Vec2& q : p) doc.circle(q, s.bold ? 2.8 : 2.0, colour);
  }
  double legend_y = 92;
  for(std::size_t k = 0; k < fig.series.size(); ++k)
  {
    const auto& s = fig.series[k];
    if(!s.group.empty())
    {
      legend_y += 6;
      doc.text(Vec2(660, legend_y + 4), s.group, 12, "start", "font-style=\"italic\"");
      legend_y += 20;
    }
    const std::string colour = palette[k % 10];
    doc.line(Vec2(660, legend_y), Vec2(692, legend_y), colour, s.bold ? 2.4 : 1.4,
             s.dashed ? "stroke-dasharray=\"6,3\"" : "");
    doc.text(Vec2(700, legend_y + 4), s.name, 12);
    legend_y += 22;
  }
  if(zeros) doc.text(Vec2(660, legend_y + 14), "(values of 0 have no place on a log scale)", 11, "start", "fill=\"#666\"");
  doc.write(os);
}

} // namespace svg
} // namespace qiso

#endif // QISO_SVG_H
