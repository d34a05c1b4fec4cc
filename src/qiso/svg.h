// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Self-contained SVG figures written by qiso: the parameter domain, the modulus histogram
// with the per-edge modulus drawn on the mesh, the shaded S-isothermic panels with their
// incircles, and the convergence curve. The figures take plain data (arrays of points),
// so they do not depend on the mesh types of the pipeline.

#ifndef QISO_SVG_H
#define QISO_SVG_H

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace qiso {
namespace svg {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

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

inline std::string number(double x)
{
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", std::isfinite(x) ? x : 0.0);
  return s;
}

/// Formats an axis tick value compactly.
inline std::string tick_label(double x)
{
  char s[32];
  if(x == 0) return "0";
  const double a = std::abs(x);
  if(a >= 1e4 || a < 1e-3)
    std::snprintf(s, sizeof s, "%.0e", x);
  else
    std::snprintf(s, sizeof s, "%.4g", x);
  return s;
}

/// An SVG document in pixel coordinates, y pointing down.
class Document
{
public:
  Document(double width, double height) : width_(width), height_(height) {}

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
    body_ << (closed ? "<polygon" : "<polyline") << " points=\"";
    for(const Vec2& q : p) body_ << number(q.x()) << ',' << number(q.y()) << ' ';
    body_ << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << number(width)
          << "\" stroke-linejoin=\"round\" " << extra << "/>\n";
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
  void raw(const std::string& s) { body_ << s; }

  void write(std::ostream& os) const
  {
    os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << number(width_) << "\" height=\""
       << number(height_) << "\" viewBox=\"0 0 " << number(width_) << ' ' << number(height_) << "\">\n"
       << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
       << body_.str() << "</svg>\n";
  }

private:
  double width_, height_;
  std::ostringstream body_;
};

/// Nice tick positions covering [lo, hi].
inline std::vector<double> ticks(double lo, double hi, int target = 6)
{
  std::vector<double> t;
  if(!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for(double m : {1.0, 2.0, 5.0, 10.0})
    if(raw <= m * mag)
    {
      step = m * mag;
      break;
    }
  for(double x = std::ceil(lo / step) * step; x <= hi + 1e-9 * step; x += step) t.push_back(std::abs(x) < 1e-12 * step ? 0 : x);
  return t;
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

  void axes(const std::string& xlabel, const std::string& ylabel)
  {
    doc_.rect(x_, y_, w_, h_, "none", "#333", 1);
    for(double t : ticks(lo_.x(), hi_.x()))
    {
      const double px = x_ + (t - lo_.x()) / (hi_.x() - lo_.x()) * w_;
      doc_.line(Vec2(px, y_ + h_), Vec2(px, y_ + h_ + 5), "#333");
      doc_.text(Vec2(px, y_ + h_ + 18), tick_label(t), 11, "middle");
    }
    if(log_y_)
    {
      for(int e = int(std::ceil(lo_.y())); e <= int(std::floor(hi_.y())); ++e)
      {
        const double py = y_ + h_ - (e - lo_.y()) / (hi_.y() - lo_.y()) * h_;
        doc_.line(Vec2(x_ - 5, py), Vec2(x_, py), "#333");
        doc_.line(Vec2(x_, py), Vec2(x_ + w_, py), "#e4e4e4", 0.7);
        doc_.text(Vec2(x_ - 8, py + 4), "1e" + std::to_string(e), 11, "end");
      }
    }
    else
      for(double t : ticks(lo_.y(), hi_.y()))
      {
        const double py = y_ + h_ - (t - lo_.y()) / (hi_.y() - lo_.y()) * h_;
        doc_.line(Vec2(x_ - 5, py), Vec2(x_, py), "#333");
        doc_.text(Vec2(x_ - 8, py + 4), tick_label(t), 11, "end");
      }
    doc_.text(Vec2(x_ + w_ / 2, y_ + h_ + 38), xlabel, 13, "middle");
    doc_.text(Vec2(x_ - 52, y_ + h_ / 2), ylabel, 13, "middle",
              "transform=\"rotate(-90 " + number(x_ - 52) + " " + number(y_ + h_ / 2) + ")\"");
  }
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

/// A vertical colour bar for values in [lo, hi].
inline void colour_bar(Document& doc, double x, double y, double h, double lo, double hi, const std::string& label)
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
  doc.text(Vec2(x + 8, y - 10), label, 12, "middle");
}

// ---------------------------------------------------------------------------------------
// An orthographic camera for 3D drawings.
// ---------------------------------------------------------------------------------------

/// Looks at a point set along `view` (from the viewer into the scene), up = `up`.
struct Camera
{
  Vec3 right, up, forward; // forward points into the scene
  double scale = 1;
  Vec2 offset = Vec2::Zero();

  static Camera looking_at(const std::vector<Vec3>& points, Vec3 forward, Vec3 up_hint, double width, double height,
                           double margin)
  {
    Camera c;
    c.forward = forward.normalized();
    c.right = c.forward.cross(up_hint);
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
    const Vec2 ext = (hi - lo).cwiseMax(Vec2(1e-300, 1e-300));
    c.scale = std::min((width - 2 * margin) / ext.x(), (height - 2 * margin) / ext.y());
    const Vec2 mid = 0.5 * (lo + hi);
    c.offset = Vec2(width / 2 - c.scale * mid.x(), height / 2 + c.scale * mid.y());
    return c;
  }
  Vec2 project(const Vec3& p) const { return Vec2(offset.x() + scale * p.dot(right), offset.y() - scale * p.dot(up)); }
  double depth(const Vec3& p) const { return p.dot(forward); }
};

/// A default view of a roof-like surface: from above the mean normal, tilted by 35 degrees
/// about the horizontal axis of its longest extent, so that its relief shows.
inline Vec3 default_view_direction(const std::vector<std::vector<Vec3>>& faces, Vec3* up_out)
{
  Vec3 n = Vec3::Zero();
  for(const auto& f : faces)
    for(std::size_t i = 1; i + 1 < f.size(); ++i) n += (f[i] - f[0]).cross(f[i + 1] - f[0]);
  if(n.norm() == 0) n = Vec3::UnitZ();
  n.normalize();
  // Longest horizontal extent.
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  Vec3 mean = Vec3::Zero();
  std::size_t count = 0;
  for(const auto& f : faces)
    for(const Vec3& p : f) mean += p, ++count;
  mean /= double(std::max<std::size_t>(1, count));
  for(const auto& f : faces)
    for(const Vec3& p : f)
    {
      Vec3 q = p - mean;
      q -= q.dot(n) * n;
      C += q * q.transpose();
    }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  const Vec3 axis = eig.eigenvectors().col(2).normalized();
  const double tilt = 35.0 * 3.14159265358979323846 / 180;
  const Eigen::AngleAxisd rotation(tilt, axis);
  const Vec3 forward = rotation * (-n);
  if(up_out) *up_out = rotation * n.cross(axis);
  return forward;
}

// ---------------------------------------------------------------------------------------
// The figures.
// ---------------------------------------------------------------------------------------

/// The parameter domain of layout.obj.
struct Layout_figure
{
  std::vector<std::array<Vec2, 3>> triangles; // per-corner uv of every face
  std::vector<std::array<Vec2, 2>> boundary;  // boundary edges in uv
  std::vector<std::array<Vec2, 2>> seams;     // cut edges, both sides
  std::vector<std::pair<Vec2, int>> cones;    // uv of every cone copy and its curvature / pi
  std::string title;
};

inline void write_layout_svg(std::ostream& os, const Layout_figure& fig)
{
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for(const auto& t : fig.triangles)
    for(const Vec2& p : t) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if(fig.triangles.empty()) lo = Vec2(0, 0), hi = Vec2(1, 1);
  const double W = 900, H = 900, margin_left = 80, margin_top = 60, size = 760;
  Document doc(W, H);
  Plot plot(doc, margin_left, margin_top, size, size, lo, hi, false, true);
  doc.text(Vec2(W / 2, 30), fig.title.empty() ? "Parameter domain" : fig.title, 16, "middle", "font-weight=\"bold\"");
  plot.clip_begin("layout");
  // Triangles faintly, then the integer grid, the cuts, the boundary, the cones.
  for(const auto& t : fig.triangles)
    doc.polyline({plot.map(t[0]), plot.map(t[1]), plot.map(t[2])}, "#c9d3de", 0.3, true, "#f5f8fb");
  const Vec2 plo = plot.lo(), phi = plot.hi();
  const double lines = (phi.x() - plo.x()) + (phi.y() - plo.y());
  if(lines < 4000)
  {
    for(double u = std::ceil(plo.x()); u <= phi.x(); u += 1)
      doc.line(plot.map(Vec2(u, plo.y())), plot.map(Vec2(u, phi.y())), "#5b7fa6", 0.6);
    for(double v = std::ceil(plo.y()); v <= phi.y(); v += 1)
      doc.line(plot.map(Vec2(plo.x(), v)), plot.map(Vec2(phi.x(), v)), "#5b7fa6", 0.6);
  }
  for(const auto& s : fig.seams) doc.line(plot.map(s[0]), plot.map(s[1]), "#d62728", 1.6, "stroke-dasharray=\"4,3\"");
  for(const auto& b : fig.boundary) doc.line(plot.map(b[0]), plot.map(b[1]), "#111", 1.8);
  for(const auto& c : fig.cones)
  {
    const Vec2 p = plot.map(c.first);
    const bool positive = c.second > 0;
    doc.circle(p, 7, positive ? "#d62728" : "#1f77b4", "white", 1.5);
    doc.text(p + Vec2(0, 4), positive ? "+" : "\u2212", 11, "middle", "fill=\"white\" font-weight=\"bold\"");
  }
  plot.clip_end();
  plot.axes("u", "v");
  // Legend.
  const double ly = margin_top + size + 48;
  doc.line(Vec2(margin_left, ly), Vec2(margin_left + 30, ly), "#5b7fa6", 1);
  doc.text(Vec2(margin_left + 36, ly + 4), "integer grid (quad edges)", 12);
  doc.line(Vec2(margin_left + 230, ly), Vec2(margin_left + 260, ly), "#111", 2);
  doc.text(Vec2(margin_left + 266, ly + 4), "boundary", 12);
  doc.line(Vec2(margin_left + 350, ly), Vec2(margin_left + 380, ly), "#d62728", 1.6, "stroke-dasharray=\"4,3\"");
  doc.text(Vec2(margin_left + 386, ly + 4), "cuts", 12);
  doc.circle(Vec2(margin_left + 450, ly), 6, "#d62728");
  doc.text(Vec2(margin_left + 460, ly + 4), "cone +\u03c0", 12);
  doc.circle(Vec2(margin_left + 540, ly), 6, "#1f77b4");
  doc.text(Vec2(margin_left + 550, ly + 4), "cone \u2212\u03c0", 12);
  doc.write(os);
}

/// The modulus Q per edge: a histogram, and the mesh with a bead per edge whose size and
/// colour show Q (the paper's Fig. 6).
struct Modulus_figure
{
  std::vector<double> modulus;           // Q per edge, radians
  std::vector<std::array<Vec3, 2>> edges; // the 3D edges, same order
  std::vector<std::vector<Vec3>> faces;   // the surface, drawn faintly beneath and used for the view
  double mean = 0, max = 0, stddev = 0;
  std::string title;
};

inline void write_modulus_svg(std::ostream& os, const Modulus_figure& fig)
{
  const double W = 1300, H = 620;
  Document doc(W, H);
  doc.text(Vec2(W / 2, 30), fig.title.empty() ? "Quasiisothermic modulus Q per edge" : fig.title, 16, "middle",
           "font-weight=\"bold\"");
  char stats[160];
  std::snprintf(stats, sizeof stats, "mean %.4f rad   max %.4f rad   std %.4f rad   %zu edges", fig.mean, fig.max,
                fig.stddev, fig.modulus.size());
  doc.text(Vec2(W / 2, 52), stats, 12, "middle");

  // Colour range: up to the 98th percentile so that a few outliers do not wash it out.
  std::vector<double> sorted = fig.modulus;
  std::sort(sorted.begin(), sorted.end());
  const double top = sorted.empty() ? 1 : std::max(1e-6, sorted[std::size_t(0.98 * (sorted.size() - 1))]);
  const int bins = 40;
  std::vector<double> count(bins, 0);
  for(double q : fig.modulus) count[std::min(bins - 1, int(q / top * bins))] += 1;
  const double highest = std::max(1.0, *std::max_element(count.begin(), count.end()));
  Plot hist(doc, 90, 80, 480, 440, Vec2(0, 0), Vec2(top, highest * 1.05));
  for(int i = 0; i < bins; ++i)
  {
    const Vec2 a = hist.map(Vec2(top * i / bins, 0)), b = hist.map(Vec2(top * (i + 1) / bins, count[i]));
    doc.rect(a.x(), b.y(), b.x() - a.x(), a.y() - b.y(), viridis((i + 0.5) / bins).hex(), "white", 0.5);
  }
  hist.axes("Q (radians; last bin: Q \u2265 " + tick_label(top) + ")", "edges");

  // The mesh with beads, seen like the panels.
  std::vector<Vec3> points;
  for(const auto& e : fig.edges)
  {
    points.push_back(e[0]);
    points.push_back(e[1]);
  }
  Vec3 up;
  const Vec3 forward = default_view_direction(fig.faces, &up);
  const double panel_x = 640, panel_w = 560, panel_h = 520;
  Camera cam = Camera::looking_at(points, forward, up, panel_w, panel_h, 20);
  cam.offset += Vec2(panel_x, 70);
  {
    std::vector<std::size_t> faces_order(fig.faces.size());
    std::iota(faces_order.begin(), faces_order.end(), 0);
    auto face_depth = [&](std::size_t i) {
      double d = 0;
      for(const Vec3& p : fig.faces[i]) d += cam.depth(p);
      return d / double(std::max<std::size_t>(1, fig.faces[i].size()));
    };
    std::sort(faces_order.begin(), faces_order.end(),
              [&](std::size_t a, std::size_t b) { return face_depth(a) > face_depth(b); });
    for(std::size_t i : faces_order)
    {
      std::vector<Vec2> poly;
      for(const Vec3& p : fig.faces[i]) poly.push_back(cam.project(p));
      doc.polyline(poly, "none", 0, true, "#eef1f4");
    }
  }
  std::vector<std::size_t> order(fig.edges.size());
  std::iota(order.begin(), order.end(), 0);
  auto mid = [&](std::size_t i) { return 0.5 * (fig.edges[i][0] + fig.edges[i][1]); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cam.depth(mid(a)) > cam.depth(mid(b)); });
  double mean_length = 0;
  for(const auto& e : fig.edges) mean_length += cam.scale * (e[1] - e[0]).norm();
  mean_length /= double(std::max<std::size_t>(1, fig.edges.size()));
  for(std::size_t i : order) doc.line(cam.project(fig.edges[i][0]), cam.project(fig.edges[i][1]), "#b8b8b8", 0.4);
  for(std::size_t i : order)
  {
    const double t = std::min(1.0, fig.modulus[i] / top);
    doc.circle(cam.project(mid(i)), 0.08 * mean_length + 0.45 * mean_length * t, viridis(t).hex());
  }
  colour_bar(doc, panel_x + panel_w + 20, 120, 380, 0, top, "Q (rad)");
  doc.text(Vec2(panel_x + panel_w / 2, H - 30), "bead per edge: larger and lighter = larger deviation from the curvature lines",
           12, "middle");
  doc.write(os);
}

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
  std::string title;
};

inline void write_panels_svg(std::ostream& os, const Panels_figure& fig)
{
  const double W = 1100, H = 850;
  Document doc(W, H);
  doc.text(Vec2(W / 2, 30), fig.title.empty() ? "S-isothermic panels and incircles" : fig.title, 16, "middle",
           "font-weight=\"bold\"");
  std::vector<Vec3> points;
  for(const auto& f : fig.faces) points.insert(points.end(), f.begin(), f.end());
  if(points.empty()) points.push_back(Vec3::Zero());
  Vec3 up;
  const Vec3 forward = default_view_direction(fig.faces, &up);
  Camera cam = Camera::looking_at(points, forward, up, W, H - 60, 30);
  cam.offset += Vec2(0, 40);
  const Vec3 light = (-forward + 0.6 * up + 0.4 * cam.right).normalized();

  std::vector<std::vector<const Panels_figure::Circle*>> circles_of(fig.faces.size());
  for(const auto& c : fig.circles)
    if(c.face < fig.faces.size()) circles_of[c.face].push_back(&c);
  std::vector<std::size_t> order(fig.faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> depth(fig.faces.size(), 0);
  for(std::size_t i = 0; i < fig.faces.size(); ++i)
  {
    for(const Vec3& p : fig.faces[i]) depth[i] += cam.depth(p);
    depth[i] /= double(std::max<std::size_t>(1, fig.faces[i].size()));
  }
  // Painter's algorithm: farthest first.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });
  const Color panel{0.62, 0.78, 0.90}, back{0.80, 0.72, 0.60};
  for(std::size_t i : order)
  {
    const auto& f = fig.faces[i];
    if(f.size() < 3) continue;
    Vec3 n = Vec3::Zero();
    for(std::size_t k = 1; k + 1 < f.size(); ++k) n += (f[k] - f[0]).cross(f[k + 1] - f[0]);
    if(n.norm() > 0) n.normalize();
    const bool facing = n.dot(forward) < 0;
    const double lambert = 0.35 + 0.65 * std::abs(n.dot(light));
    std::vector<Vec2> poly;
    for(const Vec3& p : f) poly.push_back(cam.project(p));
    doc.polyline(poly, "#2b3a4a", 0.6, true, (facing ? panel : back).scaled(lambert).hex());
    for(const auto* c : circles_of[i])
    {
      // The circle as a polygon in its plane, projected.
      const Vec3 a = c->normal.unitOrthogonal(), b = c->normal.cross(a).normalized();
      std::vector<Vec2> ring;
      for(int k = 0; k < 48; ++k)
      {
        const double t = 2 * 3.14159265358979323846 * k / 48;
        ring.push_back(cam.project(c->centre + c->radius * (std::cos(t) * a + std::sin(t) * b)));
      }
      doc.polyline(ring, "#c0392b", 0.9, true, "none");
    }
  }
  doc.rect(30, H - 30, 14, 14, panel.hex(), "#2b3a4a", 0.6);
  doc.text(Vec2(50, H - 19), "front side", 12);
  doc.rect(130, H - 30, 14, 14, back.hex(), "#2b3a4a", 0.6);
  doc.text(Vec2(150, H - 19), "back side", 12);
  doc.text(Vec2(W - 30, H - 19),
           std::to_string(fig.faces.size()) + " panels, " + std::to_string(fig.circles.size()) +
             " incircles (red); orthographic, shaded, farthest panels drawn first",
           12, "end");
  doc.write(os);
}

/// Energy per iteration on a log scale (the paper's Fig. 10), one curve per term.
struct Convergence_figure
{
  std::vector<std::pair<std::string, std::vector<double>>> series; // name, value per iteration
  std::string title;
};

inline void write_convergence_svg(std::ostream& os, const Convergence_figure& fig)
{
  const double W = 900, H = 600;
  Document doc(W, H);
  doc.text(Vec2(W / 2, 30), fig.title.empty() ? "S-isothermic optimisation: energy per iteration" : fig.title, 16,
           "middle", "font-weight=\"bold\"");
  double lo = 1e300, hi = 0;
  std::size_t length = 1;
  for(const auto& s : fig.series)
  {
    length = std::max(length, s.second.size());
    for(double v : s.second)
      if(v > 0 && std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if(!(hi > 0)) lo = 1e-12, hi = 1;
  lo = std::pow(10.0, std::floor(std::log10(lo)));
  hi = std::pow(10.0, std::ceil(std::log10(hi)));
  if(!(hi > lo)) hi = lo * 10;
  Plot plot(doc, 100, 60, 560, 460, Vec2(0, lo), Vec2(double(std::max<std::size_t>(1, length - 1)), hi), true);
  const char* palette[] = {"#111111", "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
  for(std::size_t k = 0; k < fig.series.size(); ++k)
  {
    std::vector<Vec2> p;
    for(std::size_t i = 0; i < fig.series[k].second.size(); ++i)
    {
      const double v = fig.series[k].second[i];
      if(v > 0 && std::isfinite(v)) p.push_back(plot.map(Vec2(double(i), v)));
    }
    const std::string colour = palette[k % 7];
    doc.polyline(p, colour, k == 0 ? 2.2 : 1.4);
    for(const Vec2& q : p) doc.circle(q, k == 0 ? 2.5 : 1.8, colour);
    doc.line(Vec2(690, 90 + 22 * k), Vec2(720, 90 + 22 * k), colour, 2);
    doc.text(Vec2(728, 94 + 22 * k), fig.series[k].first, 12);
  }
  plot.axes("iteration", "energy");
  doc.write(os);
}

} // namespace svg
} // namespace qiso

#endif // QISO_SVG_H
