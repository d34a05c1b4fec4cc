// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Analytic reference surfaces for tests and benchmarks: smooth charts X(s,t) sampled on
// irregular (Poisson-disk, constrained Delaunay) triangulations of planar domains, with
// the exact principal curvatures and directions at every vertex, the exact umbilics and
// their indices, and, for isothermic charts, the exact isothermic coordinates (s,t). Closed
// surfaces too: an ellipsoid, a torus of revolution and a genus-2 implicit surface.
//
// Sign conventions follow the package: the normal is Xs x Xt (counterclockwise triangles
// in the (s,t) plane; on closed surfaces, the outward normal), and a curvature is positive
// where the surface bends towards it (the convention of CGAL::Monge_via_jet_fitting).

#ifndef QISO_TEST_REFERENCE_SURFACES_H
#define QISO_TEST_REFERENCE_SURFACES_H

#include <CGAL/Quasiisothermic_layout/internal/constants.h>

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/make_surface_mesh.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace Reference_surfaces {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
constexpr double pi = CGAL::Quasiisothermic_layout::internal::pi;

// ---------------------------------------------------------------------------------------
// Second-order forward-mode jets in two variables, so that every chart is written once
// and its first and second derivatives are exact to round-off.
// ---------------------------------------------------------------------------------------
struct Jet
{
  double v = 0;           // value
  double d[2] = {0, 0};   // d/ds, d/dt
  double h[3] = {0, 0, 0};// d2/ds2, d2/dsdt, d2/dt2

  Jet() = default;
  Jet(double value) : v(value) {}
  static Jet variable(double value, int i)
  {
    Jet j(value);
    j.d[i] = 1;
    return j;
  }
};

inline Jet chain(const Jet& a, double f, double df, double ddf)
{
  Jet r;
  r.v = f;
  r.d[0] = df * a.d[0];
  r.d[1] = df * a.d[1];
  r.h[0] = df * a.h[0] + ddf * a.d[0] * a.d[0];
  r.h[1] = df * a.h[1] + ddf * a.d[0] * a.d[1];
  r.h[2] = df * a.h[2] + ddf * a.d[1] * a.d[1];
  return r;
}
inline Jet operator+(const Jet& a, const Jet& b)
{
  Jet r;
  r.v = a.v + b.v;
  for(int i = 0; i < 2; ++i) r.d[i] = a.d[i] + b.d[i];
  for(int i = 0; i < 3; ++i) r.h[i] = a.h[i] + b.h[i];
  return r;
}
inline Jet operator-(const Jet& a) { return chain(a, -a.v, -1, 0); }
inline Jet operator-(const Jet& a, const Jet& b) { return a + (-b); }
inline Jet operator*(const Jet& a, const Jet& b)
{
  Jet r;
  r.v = a.v * b.v;
  for(int i = 0; i < 2; ++i) r.d[i] = a.v * b.d[i] + b.v * a.d[i];
  r.h[0] = a.v * b.h[0] + b.v * a.h[0] + 2 * a.d[0] * b.d[0];
  r.h[1] = a.v * b.h[1] + b.v * a.h[1] + a.d[0] * b.d[1] + a.d[1] * b.d[0];
  r.h[2] = a.v * b.h[2] + b.v * a.h[2] + 2 * a.d[1] * b.d[1];
  return r;
}
inline Jet inverse(const Jet& a) { return chain(a, 1 / a.v, -1 / (a.v * a.v), 2 / (a.v * a.v * a.v)); }
inline Jet operator/(const Jet& a, const Jet& b) { return a * inverse(b); }
inline Jet sin(const Jet& a) { return chain(a, std::sin(a.v), std::cos(a.v), -std::sin(a.v)); }
inline Jet cos(const Jet& a) { return chain(a, std::cos(a.v), -std::sin(a.v), -std::cos(a.v)); }
inline Jet exp(const Jet& a)
{
  double e = std::exp(a.v);
  return chain(a, e, e, e);
}
inline Jet log(const Jet& a) { return chain(a, std::log(a.v), 1 / a.v, -1 / (a.v * a.v)); }
inline Jet sinh(const Jet& a) { return chain(a, std::sinh(a.v), std::cosh(a.v), std::sinh(a.v)); }
inline Jet cosh(const Jet& a) { return chain(a, std::cosh(a.v), std::sinh(a.v), std::cosh(a.v)); }
inline Jet sqrt(const Jet& a)
{
  double s = std::sqrt(a.v);
  return chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}
inline Jet square(const Jet& a) { return a * a; }

using Jet3 = std::array<Jet, 3>;

// ---------------------------------------------------------------------------------------
// Exact differential geometry of a chart at one point.
// ---------------------------------------------------------------------------------------

/// Exact principal data at a point; `dmax` and `dmin` are unit tangent vectors with
/// (dmin, dmax, normal) positively oriented, as the layout maps them to the (u, v) axes.
struct Principal_frame
{
  double kmax = 0, kmin = 0;
  Vec3 dmax = Vec3::Zero(), dmin = Vec3::Zero(), normal = Vec3::Zero();
  /// Parameter-plane direction of `dmax`: the (ds, dt) vector with X_s ds + X_t dt = dmax.
  Vec2 dmax_st = Vec2::Zero();
};

struct Chart_point
{
  Vec3 X, Xs, Xt, Xss, Xst, Xtt;
};

inline Chart_point chart_point_from_jets(const Jet3& p)
{
  Chart_point c;
  for(int k = 0; k < 3; ++k)
  {
    c.X[k] = p[k].v;
    c.Xs[k] = p[k].d[0];
    c.Xt[k] = p[k].d[1];
    c.Xss[k] = p[k].h[0];
    c.Xst[k] = p[k].h[1];
    c.Xtt[k] = p[k].h[2];
  }
  return c;
}

/// Second fundamental form in the orthonormal tangent frame (e1 = Xs/|Xs|, e2 = n x e1),
/// i.e. the matrix of the shape operator in that frame.
inline Eigen::Matrix2d shape_operator_in_frame(const Chart_point& c, Vec3* e1_out = nullptr,
                                               Vec3* e2_out = nullptr, Vec3* n_out = nullptr)
{
  const Vec3 n = c.Xs.cross(c.Xt).normalized();
  const Vec3 e1 = c.Xs.normalized();
  const Vec3 e2 = n.cross(e1);
  // Express e1, e2 in the chart basis: e = a Xs + b Xt.
  Eigen::Matrix2d Ic;
  Ic << c.Xs.dot(c.Xs), c.Xs.dot(c.Xt), c.Xs.dot(c.Xt), c.Xt.dot(c.Xt);
  Eigen::Matrix2d IIc;
  IIc << c.Xss.dot(n), c.Xst.dot(n), c.Xst.dot(n), c.Xtt.dot(n);
  Eigen::Matrix<double, 2, 2> A; // columns: coordinates of e1, e2 in (Xs, Xt)
  for(int k = 0; k < 2; ++k)
  {
    const Vec3& e = k == 0 ? e1 : e2;
    Vec2 rhs(c.Xs.dot(e), c.Xt.dot(e));
    A.col(k) = Ic.ldlt().solve(rhs);
  }
  if(e1_out) *e1_out = e1;
  if(e2_out) *e2_out = e2;
  if(n_out) *n_out = n;
  return A.transpose() * IIc * A;
}

/// The principal curvatures and directions of the shape operator `B`, given as its matrix in
/// the positively oriented orthonormal frame (e1, e2, n); `dmax_st` is left zero.
inline Principal_frame principal_frame_of_form(const Eigen::Matrix2d& B, const Vec3& e1, const Vec3& e2,
                                               const Vec3& n)
{
  const double mean = 0.5 * (B(0, 0) + B(1, 1));
  const double a = 0.5 * (B(0, 0) - B(1, 1)), b = B(0, 1);
  const double rad = std::hypot(a, b);
  Principal_frame f;
  f.kmax = mean + rad;
  f.kmin = mean - rad;
  const double phi = 0.5 * std::atan2(b, a); // angle of dmax from e1
  f.dmax = std::cos(phi) * e1 + std::sin(phi) * e2;
  f.normal = n;
  f.dmin = f.dmax.cross(n); // (dmin, dmax, n) positively oriented
  return f;
}

/// The parameter-plane vector (ds, dt) with X_s ds + X_t dt = d, for a tangent vector d.
inline Vec2 chart_direction(const Chart_point& c, const Vec3& d)
{
  Eigen::Matrix<double, 3, 2> J;
  J.col(0) = c.Xs;
  J.col(1) = c.Xt;
  return (J.transpose() * J).ldlt().solve(J.transpose() * d);
}

inline Principal_frame principal_frame(const Chart_point& c)
{
  Vec3 e1, e2, n;
  const Eigen::Matrix2d B = shape_operator_in_frame(c, &e1, &e2, &n);
  Principal_frame f = principal_frame_of_form(B, e1, e2, n);
  f.dmax_st = chart_direction(c, f.dmax);
  return f;
}

/// The same principal frame seen from the other side of the surface: opposite normal and
/// curvatures, so dmax and dmin exchange (and (dmin, dmax, normal) stays positive).
inline Principal_frame opposite_side(const Principal_frame& f, const Chart_point& c)
{
  Principal_frame g;
  g.kmax = -f.kmin;
  g.kmin = -f.kmax;
  g.normal = -f.normal;
  g.dmax = f.dmin;
  g.dmin = f.dmax;
  g.dmax_st = chart_direction(c, g.dmax);
  return g;
}

/// The shape operator of an implicit surface F = 0 at one of its points, from the gradient and
/// the Hessian H of F there: -P H P / |grad F|, P the projection onto the tangent plane, for the
/// normal along the gradient.
inline Eigen::Matrix3d implicit_shape_operator(const Vec3& gradient, const Eigen::Matrix3d& hessian)
{
  const Vec3 n = gradient.normalized();
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  return -P * hessian * P / gradient.norm();
}

/// The exact principal frame of an implicit surface F = 0 at one of its points, from the
/// gradient and the Hessian of F there; `dmax_st` is left zero.
inline Principal_frame implicit_frame(const Vec3& gradient, const Eigen::Matrix3d& hessian)
{
  const Vec3 n = gradient.normalized();
  const Eigen::Matrix3d B = implicit_shape_operator(gradient, hessian);
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  Eigen::Matrix2d B2;
  B2 << e1.dot(B * e1), e1.dot(B * e2), e2.dot(B * e1), e2.dot(B * e2);
  return principal_frame_of_form(B2, e1, e2, n);
}

// ---------------------------------------------------------------------------------------
// Domains and surfaces.
// ---------------------------------------------------------------------------------------

/// A closed, counterclockwise boundary curve of a planar parameter domain, with holes inside
/// it (smooth closed curves, either orientation). A polygon keeps its corners as mesh
/// vertices; a smooth curve is given densely and resampled freely.
struct Domain
{
  std::vector<Vec2> boundary;
  bool polygon = false;
  std::vector<std::vector<Vec2>> holes;

  static std::vector<Vec2> ellipse(Vec2 c, double rs, double rt)
  {
    std::vector<Vec2> curve;
    const int n = 2048;
    for(int i = 0; i < n; ++i)
    {
      const double a = 2 * pi * i / n;
      curve.push_back(c + Vec2(rs * std::cos(a), rt * std::sin(a)));
    }
    return curve;
  }

  static Domain disk(Vec2 c, double rs, double rt = -1)
  {
    Domain d;
    d.boundary = ellipse(c, rs, rt < 0 ? rs : rt);
    return d;
  }
  static Domain from_polygon(std::vector<Vec2> corners)
  {
    Domain d;
    d.boundary = std::move(corners);
    d.polygon = true;
    return d;
  }
  static Domain star_curve(Vec2 c, const std::function<double(double)>& radius,
                           double stretch_s = 1, double stretch_t = 1)
  {
    Domain d;
    const int n = 4096;
    for(int i = 0; i < n; ++i)
    {
      double a = 2 * pi * i / n, r = radius(a);
      d.boundary.push_back(c + Vec2(stretch_s * r * std::cos(a), stretch_t * r * std::sin(a)));
    }
    return d;
  }
  static bool inside(const std::vector<Vec2>& curve, const Vec2& p)
  {
    bool in = false;
    for(std::size_t i = 0, j = curve.size() - 1; i < curve.size(); j = i++)
    {
      const Vec2 &a = curve[i], &b = curve[j];
      if((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        in = !in;
    }
    return in;
  }
  bool contains(const Vec2& p) const
  {
    return inside(boundary, p) && std::none_of(holes.begin(), holes.end(), [&](const auto& h) { return inside(h, p); });
  }
};

/// One analytic surface patch: a chart over a domain.
struct Surface
{
  std::string name;
  /// True when (s,t) are isothermic coordinates: conformal and curvature-line.
  bool isothermic = false;
  Domain domain;
  std::function<Jet3(const Jet&, const Jet&)> chart;
  /// Where every direction is principal (a spherical part): the principal directions are
  /// not defined there. Null when the surface has no such region.
  std::function<bool(const Vec2&)> umbilic_region;
  /// In the umbilic region, the line field that continues the principal directions of its
  /// surroundings (the parallels of a capsule's cap), as the reference of the layout there;
  /// null when nothing continues (a whole sphere cap).
  std::function<Vec3(const Vec2&)> continued_dmax;

  bool is_umbilic(const Vec2& p) const { return umbilic_region && umbilic_region(p); }

  Chart_point evaluate(double s, double t) const
  {
    return chart_point_from_jets(chart(Jet::variable(s, 0), Jet::variable(t, 1)));
  }
  Vec3 position(double s, double t) const { return evaluate(s, t).X; }
  Principal_frame frame(double s, double t) const { return principal_frame(evaluate(s, t)); }
};

inline Jet3 enneper_chart(const Jet& s, const Jet& t)
{
  return {s - s * s * s * (1.0 / 3) + s * t * t, -t + t * t * t * (1.0 / 3) - s * s * t, s * s - t * t};
}

inline Jet3 catenoid_chart(const Jet& s, const Jet& t)
{
  return {cosh(s) * cos(t), cosh(s) * sin(t), s};
}

/// Torus of radii R > r in isothermic coordinates (sigma, theta): the meridian angle phi
/// satisfies tan(phi/2) = k tan(x), x = sigma sqrt(R^2 - r^2) / (2r), k = sqrt((R+r)/(R-r)).
inline Jet3 torus_chart(const Jet& sigma, const Jet& theta, double R, double r)
{
  const double k = std::sqrt((R + r) / (R - r));
  const Jet x = sigma * (std::sqrt(R * R - r * r) / (2 * r));
  const Jet c = cos(x), s = sin(x);
  const Jet den = c * c + k * k * s * s;
  const Jet cphi = (c * c - k * k * s * s) / den;
  const Jet sphi = (2 * k) * s * c / den;
  const Jet rho = R + r * cphi;
  return {rho * cos(theta), rho * sin(theta), r * sphi};
}

inline Jet3 graph_chart(const Jet& x, const Jet& y, const std::function<Jet(const Jet&, const Jet&)>& f)
{
  return {x, y, f(x, y)};
}

/// A roof-like height field: a dome whose apex region holds two lemons (index +1/2, on the
/// y axis) and two localised monkey-saddle terms Re((z - z_k)^3) on its long flanks, whose
/// traceless Hessian winds like conj(z): two stars (index -1/2, on the x axis).
inline Jet roof_height(const Jet& x, const Jet& y)
{
  Jet height = 0.55 * exp(-(0.5 * x * x + 0.3 * y * y));
  const double centre[2] = {-1.2, 1.2}, sign[2] = {-1, 1};
  for(int k = 0; k < 2; ++k)
  {
    const Jet u = x - centre[k], v = y;
    height = height + (0.2 * sign[k]) * exp(-(u * u + v * v)) * (u * u * u - 3.0 * u * v * v);
  }
  return height;
}

/// The unit sphere through its inverse stereographic projection from the south pole: a
/// conformal chart, and every direction is principal.
inline Jet3 sphere_chart(const Jet& s, const Jet& t)
{
  const Jet q = 1.0 + s * s + t * t;
  return {2.0 * s / q, 2.0 * t / q, (2.0 - q) / q};
}

/// A capsule of radius 1: the upper unit hemisphere (the stereographic chart for rho = |(s,t)|
/// <= 1) on a vertical cylinder wall (rho in [1, 1 + height], at depth rho - 1 below the
/// equator). The two charts join with their first derivatives at rho = 1.
inline Jet3 capsule_chart(const Jet& s, const Jet& t)
{
  if(std::hypot(s.v, t.v) <= 1) return sphere_chart(s, t);
  const Jet rho = sqrt(s * s + t * t);
  return {s / rho, t / rho, 1.0 - rho};
}

/// The named reference surfaces. Isothermic charts: enneper, enneper-polygon, catenoid,
/// catenoid-polygon, torus, torus-polygon. Two umbilics: paraboloid, ellipsoid. Roof-like
/// field with lemons and stars over a non-convex footprint: roof. Nearly umbilic: the
/// near-sphere, an ellipsoid cap of semi-axes 1.06, 1, 0.95. Umbilic everywhere: the
/// sphere-cap, z >= 0.35 of the unit sphere. Umbilic in part: the capsule, a hemisphere on a
/// cylinder wall of height 1.5. With holes: catenoid-band (an annulus between two parallels),
/// enneper-holes (two holes), roof-openings (the roof with two skylights).
inline Surface make_surface(const std::string& name)
{
  Surface S;
  S.name = name;
  if(name == "enneper" || name == "enneper-polygon")
  {
    S.isothermic = true;
    S.chart = enneper_chart;
    S.domain = name == "enneper" ? Domain::disk(Vec2(0, 0), 1.2)
                                 : Domain::from_polygon({Vec2(-1.1, -0.9), Vec2(0.9, -1.0), Vec2(1.15, 0.3),
                                                         Vec2(0.1, 1.1), Vec2(-1.0, 0.6)});
  }
  else if(name == "catenoid" || name == "catenoid-polygon")
  {
    S.isothermic = true;
    S.chart = catenoid_chart;
    S.domain = name == "catenoid" ? Domain::disk(Vec2(0, 0), 1.0, 1.3)
                                  : Domain::from_polygon({Vec2(-1.0, -1.2), Vec2(1.0, -1.2), Vec2(0.9, 1.2),
                                                          Vec2(-0.1, 1.4), Vec2(-1.0, 1.0)});
  }
  else if(name == "torus" || name == "torus-polygon")
  {
    // sigma in about [-0.35, 2.35] covers phi from about -0.3 pi (outside, K > 0) to
    // 1.2 pi (inside, K < 0).
    S.isothermic = true;
    S.chart = [](const Jet& s, const Jet& t) { return torus_chart(s, t, 2.0, 1.0); };
    S.domain = name == "torus" ? Domain::disk(Vec2(1.0, 0), 1.3, 0.65)
                               : Domain::from_polygon({Vec2(-0.3, -0.6), Vec2(2.3, -0.55), Vec2(2.3, 0.5),
                                                       Vec2(0.9, 0.7), Vec2(-0.3, 0.55)});
  }
  else if(name == "paraboloid")
  {
    S.chart = [](const Jet& x, const Jet& y) {
      return graph_chart(x, y, [](const Jet& a, const Jet& b) { return 2.0 * a * a + b * b; });
    };
    S.domain = Domain::from_polygon({Vec2(-0.5, -0.5), Vec2(0.5, -0.5), Vec2(0.5, 0.5), Vec2(-0.5, 0.5)});
  }
  else if(name == "ellipsoid")
  {
    // Semi-axes a > b > c; umbilics at x = +-a sqrt((a^2-b^2)/(a^2-c^2)) on y = 0.
    const double a = 1.5, b = 1.35, c = 0.75;
    S.chart = [a, b, c](const Jet& x, const Jet& y) {
      return graph_chart(x, y, [a, b, c](const Jet& u, const Jet& v) {
        return c * sqrt(1.0 - u * u * (1 / (a * a)) - v * v * (1 / (b * b)));
      });
    };
    S.domain = Domain::disk(Vec2(0, 0), 0.8 * a, 0.8 * b);
  }
  else if(name == "near-sphere")
  {
    const double a = 1.06, b = 1.0, c = 0.95;
    S.chart = [a, b, c](const Jet& x, const Jet& y) {
      return graph_chart(x, y, [a, b, c](const Jet& u, const Jet& v) {
        return c * sqrt(1.0 - u * u * (1 / (a * a)) - v * v * (1 / (b * b)));
      });
    };
    S.domain = Domain::disk(Vec2(0, 0), 0.75 * a, 0.75 * b);
  }
  else if(name == "sphere-cap")
  {
    // z = (2 - q)/q >= 0.35 for q = 1 + rho^2 <= 2/1.35.
    S.chart = sphere_chart;
    S.domain = Domain::disk(Vec2(0, 0), std::sqrt(2 / 1.35 - 1));
    S.umbilic_region = [](const Vec2&) { return true; };
  }
  else if(name == "capsule")
  {
    S.chart = capsule_chart;
    S.domain = Domain::disk(Vec2(0, 0), 2.5);
    S.umbilic_region = [](const Vec2& p) { return p.norm() < 1; };
    S.continued_dmax = [](const Vec2& p) { return Vec3(-p.y(), p.x(), 0).normalized(); };
  }
  else if(name == "catenoid-band")
  {
    // The catenoid between the parallels s = -0.7 and s = 0.7, charted by w = exp(s + it):
    // conformal, and the boundary circles are curvature lines (the chart is not curvature-line).
    S.chart = [](const Jet& x, const Jet& y) {
      const Jet q = x * x + y * y, stretch = 0.5 * (1.0 + inverse(q));
      return Jet3{stretch * x, stretch * y, 0.5 * log(q)};
    };
    S.domain = Domain::disk(Vec2(0, 0), std::exp(0.7));
    S.domain.holes.push_back(Domain::ellipse(Vec2(0, 0), std::exp(-0.7), std::exp(-0.7)));
  }
  else if(name == "enneper-holes")
  {
    S.isothermic = true;
    S.chart = enneper_chart;
    S.domain = Domain::disk(Vec2(0, 0), 1.2);
    S.domain.holes.push_back(Domain::ellipse(Vec2(-0.45, 0.35), 0.22, 0.16));
    S.domain.holes.push_back(Domain::ellipse(Vec2(0.5, -0.3), 0.18, 0.25));
  }
  else if(name == "roof" || name == "roof-openings")
  {
    S.chart = [](const Jet& x, const Jet& y) { return graph_chart(x, y, roof_height); };
    // A bean-shaped footprint whose long sides are pulled in at the waist (non-convex).
    const int n = 4096;
    for(int i = 0; i < n; ++i)
    {
      const double a = 2 * pi * i / n, x = 1.85 * std::cos(a);
      const double y = 1.05 * std::sin(a) * (1.0 - 0.3 * std::exp(-2.0 * x * x));
      S.domain.boundary.push_back(Vec2(x, y));
    }
    if(name == "roof-openings")
    {
      // Two skylights between the lemons (on the y axis) and the stars (x = -1.2, 1.2).
      S.domain.holes.push_back(Domain::ellipse(Vec2(-0.62, 0.3), 0.16, 0.12));
      S.domain.holes.push_back(Domain::ellipse(Vec2(0.62, -0.3), 0.16, 0.12));
    }
  }
  else
    throw std::invalid_argument("unknown reference surface '" + name + "'");
  return S;
}

inline std::vector<std::string> isothermic_surface_names()
{
  return {"enneper", "enneper-polygon", "catenoid", "catenoid-polygon", "torus", "torus-polygon"};
}
inline std::vector<std::string> all_surface_names()
{
  auto v = isothermic_surface_names();
  v.insert(v.end(), {"paraboloid", "ellipsoid", "roof"});
  return v;
}

// ---------------------------------------------------------------------------------------
// Umbilics: zeros of the traceless shape operator, with the index of the line field.
// ---------------------------------------------------------------------------------------

struct Umbilic
{
  Vec2 st;
  Vec3 position;
  int twice_index; // +1: lemon or monstar (index +1/2), -1: star (index -1/2)
};

/// The traceless part of the shape operator as a complex number a + ib in the smooth frame
/// (Xs/|Xs|, n x Xs/|Xs|). It vanishes exactly at umbilics; dmax makes the angle arg/2.
inline Vec2 traceless_shape(const Surface& S, const Vec2& p)
{
  Eigen::Matrix2d B = shape_operator_in_frame(S.evaluate(p.x(), p.y()));
  return Vec2(0.5 * (B(0, 0) - B(1, 1)), B(0, 1));
}

/// The winding number of the plane vector field w(a), a in [0, 2 pi], about the origin.
template <class Field>
int winding_number(const Field& w)
{
  const int n = 256;
  double total = 0;
  Vec2 w0 = w(0.0);
  double prev = std::atan2(w0.y(), w0.x());
  for(int i = 1; i <= n; ++i)
  {
    Vec2 wi = w(2 * pi * i / n);
    double cur = std::atan2(wi.y(), wi.x());
    double d = cur - prev;
    while(d > pi) d -= 2 * pi;
    while(d < -pi) d += 2 * pi;
    total += d;
    prev = cur;
  }
  return static_cast<int>(std::lround(total / (2 * pi)));
}

/// Winding number of the traceless shape operator around a small circle, i.e. twice the
/// index of the curvature line field at `p`.
inline int twice_index_at(const Surface& S, const Vec2& p, double radius)
{
  return winding_number([&](double a) { return traceless_shape(S, p + radius * Vec2(std::cos(a), std::sin(a))); });
}

/// All umbilics inside the domain, found by a dense seed grid and Newton refinement to
/// round-off on the traceless shape operator.
inline std::vector<Umbilic> find_umbilics(const Surface& S)
{
  Vec2 lo = S.domain.boundary[0], hi = lo;
  for(const Vec2& p : S.domain.boundary)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int n = 120;
  const Vec2 step = (hi - lo) / n;
  const double fd = 1e-6 * step.norm();
  std::vector<Umbilic> found;
  for(int i = 0; i <= n; ++i)
    for(int j = 0; j <= n; ++j)
    {
      Vec2 p = lo + Vec2(i * step.x(), j * step.y());
      if(!S.domain.contains(p)) continue;
      // Newton with a finite-difference Jacobian; seeds far from a zero are discarded.
      bool ok = false;
      for(int it = 0; it < 40; ++it)
      {
        Vec2 w = traceless_shape(S, p);
        Eigen::Matrix2d J;
        J.col(0) = (traceless_shape(S, p + Vec2(fd, 0)) - traceless_shape(S, p - Vec2(fd, 0))) / (2 * fd);
        J.col(1) = (traceless_shape(S, p + Vec2(0, fd)) - traceless_shape(S, p - Vec2(0, fd))) / (2 * fd);
        if(std::abs(J.determinant()) < 1e-300) break;
        Vec2 dp = -J.fullPivLu().solve(w);
        if(dp.norm() > 2 * step.norm()) dp *= 2 * step.norm() / dp.norm();
        p += dp;
        if(!S.domain.contains(p)) break;
        if(dp.norm() < 1e-13 * (1 + p.norm())) { ok = true; break; }
      }
      if(!ok || traceless_shape(S, p).norm() > 1e-9) continue;
      bool duplicate = false;
      for(const Umbilic& u : found)
        if((u.st - p).norm() < 1e-6) duplicate = true;
      if(duplicate) continue;
      found.push_back({p, S.position(p.x(), p.y()), twice_index_at(S, p, 0.02 * step.norm())});
    }
  std::sort(found.begin(), found.end(), [](const Umbilic& a, const Umbilic& b) {
    return a.st.x() != b.st.x() ? a.st.x() < b.st.x() : a.st.y() < b.st.y();
  });
  return found;
}

// ---------------------------------------------------------------------------------------
// Irregular triangulations of the domain.
// ---------------------------------------------------------------------------------------

/// A triangulated reference patch with exact ground truth per vertex.
struct Reference_mesh
{
  std::string name;
  bool isothermic = false;
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles; // counterclockwise in (s,t); outwards when closed
  std::vector<Vec2> parameters;              // (s,t) of every vertex
  std::vector<Principal_frame> frames;       // exact principal frame of every vertex
  std::vector<Umbilic> umbilics;             // exact isolated umbilics inside the domain
  /// Per vertex: it lies in an umbilic region, where `frames` holds the continued field (or
  /// any tangent frame) with kmax = kmin.
  std::vector<char> umbilic;

  double mean_edge_length() const
  {
    double sum = 0;
    std::size_t n = 0;
    for(const auto& t : triangles)
      for(int k = 0; k < 3; ++k)
      {
        sum += (points[t[k]] - points[t[(k + 1) % 3]]).norm();
        ++n;
      }
    return n ? sum / n : 0;
  }
  double bbox_diagonal() const
  {
    Vec3 lo = points[0], hi = points[0];
    for(const Vec3& p : points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return (hi - lo).norm();
  }
};

namespace internal {

// Local area scale of the chart: sqrt(det I).
inline double area_scale(const Surface& S, const Vec2& p)
{
  Chart_point c = S.evaluate(p.x(), p.y());
  return c.Xs.cross(c.Xt).norm();
}

// Boundary samples at roughly constant surface spacing h, one closed chain per boundary
// curve (the outer one first, then the holes); polygon corners are kept.
inline std::vector<std::vector<Vec2>> sample_boundary(const Surface& S, double h)
{
  const auto& B = S.domain.boundary;
  std::vector<Vec2> out;
  auto resample = [&](const std::vector<Vec2>& poly, bool closed) {
    // Arc length on the surface along the polyline.
    std::vector<double> len(1, 0.0);
    const std::size_t m = poly.size() + (closed ? 1 : 0) - 1;
    for(std::size_t i = 0; i < m; ++i)
    {
      const Vec2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
      double segment = 0;
      const int sub = 8;
      for(int k = 0; k < sub; ++k)
      {
        Vec2 p = a + (b - a) * (k / double(sub)), q = a + (b - a) * ((k + 1) / double(sub));
        segment += (S.position(q.x(), q.y()) - S.position(p.x(), p.y())).norm();
      }
      len.push_back(len.back() + segment);
    }
    const int count = std::max(closed ? 3 : 1, int(std::lround(len.back() / h)));
    std::size_t seg = 0;
    for(int k = 0; k < count; ++k)
    {
      double target = len.back() * k / count;
      while(seg + 1 < len.size() - 1 && len[seg + 1] < target) ++seg;
      double w = (target - len[seg]) / std::max(1e-300, len[seg + 1] - len[seg]);
      const Vec2 &a = poly[seg], &b = poly[(seg + 1) % poly.size()];
      out.push_back(a + w * (b - a));
    }
  };
  if(S.domain.polygon)
  {
    // Each side separately, starting at its corner.
    for(std::size_t i = 0; i < B.size(); ++i)
    {
      std::vector<Vec2> side;
      const Vec2 &a = B[i], &b = B[(i + 1) % B.size()];
      const int dense = 256;
      for(int k = 0; k <= dense; ++k) side.push_back(a + (b - a) * (k / double(dense)));
      resample(side, false);
    }
  }
  else
    resample(B, true);
  std::vector<std::vector<Vec2>> loops{out};
  for(const auto& hole : S.domain.holes)
  {
    out.clear();
    resample(hole, true);
    loops.push_back(out);
  }
  return loops;
}

} // namespace internal

/// Samples `surface` on an irregular triangulation with about `target_vertices` vertices:
/// Poisson-disk points at roughly uniform surface spacing, a constrained Delaunay
/// triangulation of the domain, then the chart. Deterministic for a given `seed`.
inline Reference_mesh make_reference_mesh(const Surface& S, int target_vertices, unsigned seed = 1)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Fb = CGAL::Constrained_triangulation_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<int, K>>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

  // Surface area, for the spacing that gives the requested vertex count.
  Vec2 lo = S.domain.boundary[0], hi = lo;
  for(const Vec2& p : S.domain.boundary)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int quad = 200;
  double area = 0, max_scale = 0, min_scale = std::numeric_limits<double>::max();
  const Vec2 cell = (hi - lo) / quad;
  for(int i = 0; i < quad; ++i)
    for(int j = 0; j < quad; ++j)
    {
      Vec2 p = lo + Vec2((i + 0.5) * cell.x(), (j + 0.5) * cell.y());
      if(!S.domain.contains(p)) continue;
      double a = internal::area_scale(S, p);
      area += a * cell.x() * cell.y();
      max_scale = std::max(max_scale, a);
      min_scale = std::min(min_scale, a);
    }

  Reference_mesh mesh;
  double h = std::sqrt(area / (0.70 * target_vertices)); // Poisson-disk packing density
  for(int attempt = 0; attempt < 3; ++attempt)
  {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(0, 1);
    // Metric disk radius in the parameter plane: r(p) = h / sqrt(area scale).
    auto radius = [&](const Vec2& p) { return h / std::sqrt(internal::area_scale(S, p)); };
    const double rmin = h / std::sqrt(max_scale), rmax = h / std::sqrt(min_scale);
    const Vec2 ext = hi - lo;
    const int gx = std::max(1, int(ext.x() / rmin) + 1), gy = std::max(1, int(ext.y() / rmin) + 1);
    std::vector<std::vector<int>> grid(std::size_t(gx) * gy);
    std::vector<Vec2> pts;
    std::vector<double> rad;
    auto cell_of = [&](const Vec2& p) {
      int i = std::clamp(int((p.x() - lo.x()) / rmin), 0, gx - 1);
      int j = std::clamp(int((p.y() - lo.y()) / rmin), 0, gy - 1);
      return std::make_pair(i, j);
    };
    auto far_enough = [&](const Vec2& p, double r, double factor) {
      auto [ci, cj] = cell_of(p);
      const int reach = int(std::ceil(std::max(r, rmax) * factor / rmin));
      for(int i = std::max(0, ci - reach); i <= std::min(gx - 1, ci + reach); ++i)
        for(int j = std::max(0, cj - reach); j <= std::min(gy - 1, cj + reach); ++j)
          for(int q : grid[std::size_t(i) * gy + j])
            if((pts[q] - p).norm() < factor * 0.5 * (r + rad[q])) return false;
      return true;
    };
    auto add = [&](const Vec2& p, double r) {
      auto [i, j] = cell_of(p);
      grid[std::size_t(i) * gy + j].push_back(int(pts.size()));
      pts.push_back(p);
      rad.push_back(r);
    };
    const std::vector<std::vector<Vec2>> loops = internal::sample_boundary(S, h);
    for(const auto& loop : loops)
      for(const Vec2& p : loop) add(p, radius(p));
    const std::size_t nb = pts.size();
    const std::size_t candidates = std::size_t(40) * target_vertices;
    for(std::size_t c = 0; c < candidates; ++c)
    {
      Vec2 p(lo.x() + ext.x() * uni(rng), lo.y() + ext.y() * uni(rng));
      if(!S.domain.contains(p)) continue;
      double r = radius(p);
      if(far_enough(p, r, 1.0)) add(p, r);
    }

    CDT cdt;
    std::vector<CDT::Vertex_handle> bv;
    for(std::size_t i = 0; i < nb; ++i)
    {
      auto v = cdt.insert(K::Point_2(pts[i].x(), pts[i].y()));
      v->info() = int(i);
      bv.push_back(v);
    }
    std::size_t first = 0;
    for(const auto& loop : loops)
    {
      for(std::size_t k = 0; k < loop.size(); ++k)
        cdt.insert_constraint(bv[first + k], bv[first + (k + 1) % loop.size()]);
      first += loop.size();
    }
    for(std::size_t i = nb; i < pts.size(); ++i)
      cdt.insert(K::Point_2(pts[i].x(), pts[i].y()))->info() = int(i);

    // Faces inside the domain: flood fill from the infinite face, toggling at constraints.
    for(auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
    std::vector<CDT::Face_handle> stack{cdt.infinite_face()};
    cdt.infinite_face()->info() = 0;
    std::vector<CDT::Face_handle> next;
    int level = 0;
    while(!stack.empty())
    {
      while(!stack.empty())
      {
        CDT::Face_handle f = stack.back();
        stack.pop_back();
        for(int k = 0; k < 3; ++k)
        {
          CDT::Face_handle g = f->neighbor(k);
          if(g->info() != -1) continue;
          if(cdt.is_constrained(CDT::Edge(f, k)))
          {
            g->info() = level + 1;
            next.push_back(g);
          }
          else
          {
            g->info() = level;
            stack.push_back(g);
          }
        }
      }
      stack.swap(next);
      ++level;
    }

    mesh = Reference_mesh();
    mesh.name = S.name;
    mesh.isothermic = S.isothermic;
    std::vector<int> index(pts.size(), -1);
    for(auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    {
      if(f->info() % 2 != 1) continue;
      std::array<int, 3> tri;
      for(int k = 0; k < 3; ++k)
      {
        int i = f->vertex(k)->info();
        if(index[i] < 0)
        {
          index[i] = int(mesh.parameters.size());
          mesh.parameters.push_back(pts[i]);
        }
        tri[k] = index[i];
      }
      mesh.triangles.push_back(tri);
    }
    const double ratio = double(mesh.parameters.size()) / target_vertices;
    if(std::abs(ratio - 1) < 0.04) break;
    h *= std::sqrt(ratio);
  }

  for(const Vec2& p : mesh.parameters)
  {
    Chart_point c = S.evaluate(p.x(), p.y());
    mesh.points.push_back(c.X);
    Principal_frame f = principal_frame(c);
    mesh.umbilic.push_back(S.is_umbilic(p) ? 1 : 0);
    if(mesh.umbilic.back())
    {
      // Every direction is principal: the frame of the continued field, or of e1.
      const double k = 0.5 * (f.kmax + f.kmin);
      f.kmax = f.kmin = k;
      if(S.continued_dmax && p.norm() > 0) f.dmax = S.continued_dmax(p);
      f.dmax = (f.dmax - f.dmax.dot(f.normal) * f.normal).normalized();
      f.dmin = f.dmax.cross(f.normal);
      f.dmax_st = chart_direction(c, f.dmax);
    }
    mesh.frames.push_back(f);
  }
  if(!S.umbilic_region) mesh.umbilics = find_umbilics(S);
  return mesh;
}

/// Displaces every vertex along its exact normal by a uniform random amount in
/// [-fraction, fraction] times the mean edge length. The ground truth is left as it was:
/// the noisy mesh is to be judged against the smooth surface.
inline void add_normal_noise(Reference_mesh& mesh, double fraction, unsigned seed = 7)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1, 1);
  const double amplitude = fraction * mesh.mean_edge_length();
  for(std::size_t i = 0; i < mesh.points.size(); ++i) mesh.points[i] += amplitude * uni(rng) * mesh.frames[i].normal;
}

/// Convenience: the named surface, triangulated, optionally with normal noise.
inline Reference_mesh make_reference_mesh(const std::string& name, int target_vertices, double noise = 0,
                                          unsigned seed = 1)
{
  Reference_mesh m = make_reference_mesh(make_surface(name), target_vertices, seed);
  if(noise > 0) add_normal_noise(m, noise, seed + 1000);
  return m;
}

namespace internal {

/// Dart throwing in space: of `candidates` draws, keeps every point farther than `h` from all
/// the points kept before it. `draw(rng, point, payload)` makes one draw and returns false when
/// it rejects it; `kept` is set to the payloads of the kept points, in the order of the draws.
template <class Payload, class Draw>
void dart_throwing(double h, std::size_t candidates, std::mt19937_64& rng, Draw&& draw, std::vector<Payload>& kept)
{
  std::map<std::array<long long, 3>, std::vector<int>> grid; // cells of side h
  auto key = [h](const Vec3& p) {
    return std::array<long long, 3>{(long long)std::floor(p.x() / h), (long long)std::floor(p.y() / h),
                                    (long long)std::floor(p.z() / h)};
  };
  kept.clear();
  std::vector<Vec3> points;
  Vec3 p;
  Payload payload;
  for(std::size_t k = 0; k < candidates; ++k)
  {
    if(!draw(rng, p, payload)) continue;
    const auto cell = key(p);
    bool free = true;
    for(long long i = -1; i <= 1 && free; ++i)
      for(long long j = -1; j <= 1 && free; ++j)
        for(long long l = -1; l <= 1 && free; ++l)
        {
          const auto it = grid.find({cell[0] + i, cell[1] + j, cell[2] + l});
          if(it == grid.end()) continue;
          for(int q : it->second)
            if((points[std::size_t(q)] - p).norm() < h) free = false;
        }
    if(!free) continue;
    grid[cell].push_back(int(points.size()));
    points.push_back(p);
    kept.push_back(payload);
  }
}

/// A Poisson-disk sample of about `target` points of a surface of the given area, drawn by
/// `make_draw()` (a fresh draw functor for `dart_throwing` per try, all from `seed`): the
/// spacing is corrected from the count until it is within 4% of the target, in three tries.
template <class Payload, class Make_draw>
std::vector<Payload> poisson_disk_sample(double area, int target, unsigned seed, Make_draw&& make_draw)
{
  double h = std::sqrt(area / (0.70 * target)); // Poisson-disk packing density
  std::vector<Payload> sample;
  for(int attempt = 0; attempt < 3; ++attempt)
  {
    std::mt19937_64 rng(seed);
    dart_throwing(h, std::size_t(40) * target, rng, make_draw(), sample);
    const double ratio = double(sample.size()) / target;
    if(std::abs(ratio - 1) < 0.04) break;
    h *= std::sqrt(ratio);
  }
  return sample;
}

} // namespace internal

/// The exact principal frame of the ellipsoid with semi-axes `axes` at the point of it
/// nearest along the ray from the centre through `q`, outward normal.
inline Principal_frame ellipsoid_frame(const Vec3& axes, const Vec3& q)
{
  const Vec3 p = q / axes.cwiseInverse().cwiseProduct(q).norm();
  // F = sum x_i^2 / a_i^2 - 1.
  const Vec3 gradient = 2 * axes.cwiseInverse().cwiseAbs2().cwiseProduct(p);
  return implicit_frame(gradient, Eigen::Matrix3d(2 * axes.cwiseInverse().cwiseAbs2().asDiagonal()));
}

/// A closed triaxial ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (a > b > c, or a sphere when
/// they are equal), irregularly triangulated with about `target_vertices` vertices: Poisson-disk
/// points at roughly uniform surface spacing, connected as the convex hull of their images on
/// the unit sphere (a Delaunay triangulation of the sphere), triangles oriented outwards. The
/// exact frames at every vertex, and its four umbilics (index +1/2) in the plane y = 0.
inline Reference_mesh make_closed_ellipsoid_mesh(double a, double b, double c, int target_vertices, unsigned seed = 1)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const Vec3 axes(a, b, c);
  auto stretch = [&](const Vec3& u) { return axes.cwiseProduct(u); };
  // The area of the ellipsoid over that of the sphere at u, up to a constant.
  auto area_ratio = [&](const Vec3& u) { return axes.cwiseInverse().cwiseProduct(u).norm(); };
  const double max_ratio = 1 / std::min({a, b, c});
  double area = 0;
  {
    std::mt19937_64 rng(seed + 17);
    std::normal_distribution<double> normal;
    const int samples = 200000;
    for(int k = 0; k < samples; ++k)
      area += area_ratio(Vec3(normal(rng), normal(rng), normal(rng)).normalized());
    area *= 4 * pi * a * b * c / samples;
  }
  // Points uniform on the ellipsoid: uniform on the sphere, kept with the area ratio.
  auto make_draw = [&]() {
    return [&, normal = std::normal_distribution<double>(),
            uni = std::uniform_real_distribution<double>(0, 1)](std::mt19937_64& rng, Vec3& p, Vec3& u) mutable {
      u = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
      if(uni(rng) * max_ratio > area_ratio(u)) return false;
      p = stretch(u);
      return true;
    };
  };
  const std::vector<Vec3> sphere = internal::poisson_disk_sample<Vec3>(area, target_vertices, seed, make_draw);
  Reference_mesh mesh;

  std::vector<K::Point_3> hull_points;
  for(const Vec3& u : sphere) hull_points.emplace_back(u.x(), u.y(), u.z());
  CGAL::Surface_mesh<K::Point_3> hull;
  CGAL::convex_hull_3(hull_points.begin(), hull_points.end(), hull);
  std::map<std::array<double, 3>, int> index;
  for(std::size_t i = 0; i < sphere.size(); ++i) index[{sphere[i].x(), sphere[i].y(), sphere[i].z()}] = int(i);
  mesh.name = "closed-ellipsoid";
  mesh.points.resize(sphere.size());
  for(auto f : hull.faces())
  {
    std::array<int, 3> t;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(hull.halfedge(f), hull))
    {
      const auto& q = hull.point(v);
      t[std::size_t(k++)] = index.at({q.x(), q.y(), q.z()});
    }
    mesh.triangles.push_back(t);
  }
  const bool sphere_only = a == b && b == c;
  for(std::size_t i = 0; i < sphere.size(); ++i)
  {
    const Vec3 p = stretch(sphere[i]);
    mesh.points[i] = p;
    Principal_frame f = ellipsoid_frame(axes, p);
    mesh.frames.push_back(f);
    mesh.umbilic.push_back(sphere_only ? 1 : 0);
  }
  if(!sphere_only)
    for(double sx : {-1.0, 1.0})
      for(double sz : {-1.0, 1.0})
      {
        const Vec3 p(sx * a * std::sqrt((a * a - b * b) / (a * a - c * c)), 0,
                     sz * c * std::sqrt((b * b - c * c) / (a * a - c * c)));
        mesh.umbilics.push_back({Vec2::Zero(), p, 1});
      }
  return mesh;
}

// ---------------------------------------------------------------------------------------
// Closed surfaces of positive genus: the torus of revolution, and a genus-2 implicit surface.
// ---------------------------------------------------------------------------------------

namespace internal {

/// The Euler characteristic V - E + F of a closed, consistently oriented triangulated surface
/// on the vertices 0 .. n - 1. Throws unless it is one: no degenerate or repeated triangle,
/// every directed edge in one triangle and its reverse in another, every vertex star a disk.
inline int closed_surface_euler_characteristic(const std::vector<std::array<int, 3>>& triangles, std::size_t n)
{
  std::map<std::pair<int, int>, int> apex; // directed edge -> third vertex of its triangle
  std::set<std::array<int, 3>> seen;
  std::vector<int> degree(n, 0);
  for(const auto& t : triangles)
  {
    std::array<int, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    if(sorted[0] < 0 || sorted[2] >= int(n) || sorted[0] == sorted[1] || sorted[1] == sorted[2] ||
       !seen.insert(sorted).second)
      throw std::runtime_error("degenerate or repeated triangle");
    for(int k = 0; k < 3; ++k)
    {
      if(!apex.emplace(std::make_pair(t[k], t[(k + 1) % 3]), t[(k + 2) % 3]).second)
        throw std::runtime_error("an edge has two triangles on the same side");
      ++degree[std::size_t(t[k])];
    }
  }
  std::vector<int> neighbour(n, -1);
  for(const auto& e : apex)
  {
    if(!apex.count({e.first.second, e.first.first})) throw std::runtime_error("a boundary edge");
    neighbour[std::size_t(e.first.first)] = e.first.second;
  }
  // Around v, the triangle (v, a, b) leads to the one of the directed edge (v, b): a single
  // cycle through all the triangles of v when its star is a disk.
  for(std::size_t v = 0; v < n; ++v)
  {
    if(neighbour[v] < 0) throw std::runtime_error("an isolated vertex");
    int a = neighbour[v], steps = 0;
    do
    {
      a = apex.at({int(v), a});
      ++steps;
    } while(a != neighbour[v] && steps <= degree[v]);
    if(steps != degree[v]) throw std::runtime_error("a vertex star is not a disk");
  }
  return int(n) - int(apex.size() / 2) + int(triangles.size());
}

/// The Delaunay triangulation of points of the periodic rectangle [0, period.x) x [0, period.y)
/// (a flat torus): of the plane Delaunay triangulation of the points and their eight
/// translates, every triangle whose vertex of smallest index lies in the original copy, so
/// that each triangle of the torus is taken once. Counterclockwise triangles of point indices.
inline std::vector<std::array<int, 3>> periodic_delaunay_triangles(const std::vector<Vec2>& points, const Vec2& period)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Info = std::pair<int, bool>; // point index, in the original copy
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<Info, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, CGAL::Triangulation_face_base_2<K>>;
  using DT = CGAL::Delaunay_triangulation_2<K, Tds>;
  std::vector<std::pair<K::Point_2, Info>> copies;
  for(int i = -1; i <= 1; ++i)
    for(int j = -1; j <= 1; ++j)
      for(std::size_t k = 0; k < points.size(); ++k)
        copies.emplace_back(K::Point_2(points[k].x() + i * period.x(), points[k].y() + j * period.y()),
                            Info(int(k), i == 0 && j == 0));
  DT dt;
  dt.insert(copies.begin(), copies.end());
  std::vector<std::array<int, 3>> triangles;
  for(auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
  {
    int lowest = 0;
    for(int k = 1; k < 3; ++k)
      if(f->vertex(k)->info().first < f->vertex(lowest)->info().first) lowest = k;
    if(f->vertex(lowest)->info().second)
      triangles.push_back({f->vertex(0)->info().first, f->vertex(1)->info().first, f->vertex(2)->info().first});
  }
  return triangles;
}

} // namespace internal

/// The closed torus of revolution of radii R > r about the z axis, irregularly triangulated
/// with about `target_vertices` vertices: Poisson-disk points at roughly uniform surface
/// spacing in the isothermic coordinates (sigma, theta) of `torus_chart()`, over the periods
/// [0, 2 pi r / sqrt(R^2 - r^2)) x [0, 2 pi), connected by the periodic Delaunay triangulation
/// of that rectangle, which the conformal chart keeps close to Delaunay on the surface. The
/// triangles face outwards, so they are clockwise in (sigma, theta) (Xs x Xt points into the
/// tube); the parameters lie in the periods' rectangle (a triangle across its sides has them a
/// period apart). The exact frames have dmax along the parallels and dmin along the meridians
/// (the meridian curvature -1/r is the smaller); no umbilic.
inline Reference_mesh make_closed_torus_mesh(double R, double r, int target_vertices, unsigned seed = 1)
{
  if(!(R > r && r > 0)) throw std::invalid_argument("the closed torus needs radii R > r > 0");
  Surface S;
  S.name = "closed-torus";
  S.isothermic = true;
  S.chart = [R, r](const Jet& s, const Jet& t) { return torus_chart(s, t, R, r); };
  const Vec2 period(2 * pi * r / std::sqrt(R * R - r * r), 2 * pi);

  // Uniform on the surface: uniform in the chart, kept with the area scale, which is the
  // largest on the outer equator sigma = 0.
  const double max_scale = internal::area_scale(S, Vec2(0, 0));
  auto make_draw = [&]() {
    return [&, uni = std::uniform_real_distribution<double>(0, 1)](std::mt19937_64& rng, Vec3& p, Vec2& st) mutable {
      const double s = period.x() * uni(rng), t = period.y() * uni(rng);
      const Chart_point c = S.evaluate(s, t);
      if(uni(rng) * max_scale > c.Xs.cross(c.Xt).norm()) return false;
      st = Vec2(s, t);
      p = c.X;
      return true;
    };
  };
  Reference_mesh mesh;
  mesh.name = S.name;
  mesh.isothermic = true;
  mesh.parameters = internal::poisson_disk_sample<Vec2>(4 * pi * pi * R * r, target_vertices, seed, make_draw);

  for(const auto& t : internal::periodic_delaunay_triangles(mesh.parameters, period))
    mesh.triangles.push_back({t[0], t[2], t[1]});
  if(internal::closed_surface_euler_characteristic(mesh.triangles, mesh.parameters.size()) != 0)
    throw std::runtime_error("closed-torus: the triangulation is not a torus");

  for(const Vec2& p : mesh.parameters)
  {
    const Chart_point c = S.evaluate(p.x(), p.y());
    mesh.points.push_back(c.X);
    mesh.frames.push_back(opposite_side(principal_frame(c), c));
    mesh.umbilic.push_back(0);
  }
  return mesh;
}

/// A closed surface of genus 2, F(x, y, z) = (x^2 (x^2 - 1) + y^2 + d)^2 + z^2 - c = 0 with
/// F < 0 inside: the points within sqrt(c - z^2) of the level d of the figure-eight function
/// x^2 (x^2 - 1) + y^2 (critical values 0 at its node and -1/4 at its two minima), which
/// makes a disk with two holes for |d| < sqrt c < 1/4 - d, doubled over the plane z = 0. With
/// d = 0 it is the classical (x (x-1)^2 (x-2) + y^2)^2 + z^2 = c moved by x -> x + 1, whose
/// node gives two planar points (umbilics of index -1); d < 0 breaks each of them into two
/// stars (index -1/2) on the plane x = 0, its only umbilics for c = 0.025 (from c = 0.033 on,
/// a lemon and a star are born on each quarter of the outer rim). About 2.2 x 1.4 x 0.3.
struct Genus_two_surface
{
  double c = 0.025, d = -0.05;
  /// A ball about the origin that contains the surface.
  double radius = 1.5;

  double level(const Vec3& p) const { return p.x() * p.x() * (p.x() * p.x() - 1) + p.y() * p.y() + d; }
  double value(const Vec3& p) const { return level(p) * level(p) + p.z() * p.z() - c; }
  Vec3 gradient(const Vec3& p) const
  {
    const double G = level(p);
    return Vec3(2 * G * (4 * p.x() * p.x() * p.x() - 2 * p.x()), 4 * G * p.y(), 2 * p.z());
  }
  Eigen::Matrix3d hessian(const Vec3& p) const
  {
    const double G = level(p);
    const Vec3 dG(4 * p.x() * p.x() * p.x() - 2 * p.x(), 2 * p.y(), 0);
    Eigen::Matrix3d H = 2 * dG * dG.transpose();
    H(0, 0) += 2 * G * (12 * p.x() * p.x() - 2);
    H(1, 1) += 4 * G;
    H(2, 2) += 2;
    return H;
  }
};

/// The point of the implicit surface F = 0 that Newton's steps along the gradient reach from p.
template <class Implicit>
Vec3 project_onto(const Implicit& F, Vec3 p)
{
  for(int it = 0; it < 60; ++it)
  {
    const Vec3 g = F.gradient(p);
    const Vec3 step = -F.value(p) / g.squaredNorm() * g;
    p += step;
    if(!(step.norm() > 1e-15 * (1 + p.norm()))) break;
  }
  return p;
}

namespace internal {

struct Triangle_soup
{
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
};

/// `count` points of the implicit surface, Newton's projections of random points of the
/// ball of radius `radius` about the origin.
template <class Implicit>
std::vector<Vec3> random_surface_points(const Implicit& F, double radius, int count, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-radius, radius);
  std::vector<Vec3> points;
  for(int tries = 0; int(points.size()) < count && tries < 1000 * count; ++tries)
  {
    const double x = uni(rng), y = uni(rng), z = uni(rng);
    const Vec3 p = project_onto(F, Vec3(x, y, z));
    if(p.allFinite() && p.norm() < radius && std::abs(F.value(p)) < 1e-12) points.push_back(p);
  }
  return points;
}

/// CGAL's Delaunay refinement surface mesh of the implicit surface inside the ball of radius
/// `radius` about the origin, started from the `initial` points on it: a closed manifold
/// whose facets have angles of at least 30 degrees, Delaunay balls of radius at most `size`
/// and centres within size / 4 of the facets. Oriented consistently.
template <class Implicit>
Triangle_soup delaunay_surface_mesh(const Implicit& F, double radius, double size, const std::vector<Vec3>& initial)
{
  using Tr = CGAL::Surface_mesh_default_triangulation_3;
  using GT = Tr::Geom_traits;
  using Point = GT::Point_3;
  using Function = std::function<GT::FT(Point)>;
  Tr tr;
  for(const Vec3& p : initial) tr.insert(Point(p.x(), p.y(), p.z()));
  CGAL::Complex_2_in_triangulation_3<Tr> c2t3(tr);
  const Function f = [&F](Point p) { return F.value(Vec3(p.x(), p.y(), p.z())); };
  const CGAL::Implicit_surface_3<GT, Function> surface(f, GT::Sphere_3(CGAL::ORIGIN, radius * radius), 1e-7);
  const CGAL::Surface_mesh_default_criteria_3<Tr> criteria(30, size, 0.25 * size);
  CGAL::make_surface_mesh(c2t3, surface, criteria, CGAL::Manifold_tag(), 0);

  CGAL::Surface_mesh<Point> sm;
  CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, sm);
  Triangle_soup soup;
  for(auto v : sm.vertices()) soup.points.emplace_back(sm.point(v).x(), sm.point(v).y(), sm.point(v).z());
  for(auto fc : sm.faces())
  {
    std::array<int, 3> t;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(sm.halfedge(fc), sm)) t[std::size_t(k++)] = int(v.idx());
    soup.triangles.push_back(t);
  }
  return soup;
}

/// `delaunay_surface_mesh` with about `target` vertices: the size bound is corrected from the
/// vertex count until it is within 3% of the target. The initial points come from `seed`, but
/// the mesher orders its queue by cell addresses: the mesh repeats from run to run of a
/// program, and may differ slightly between programs.
template <class Implicit>
Triangle_soup implicit_surface_mesh(const Implicit& F, double radius, int target, unsigned seed)
{
  const std::vector<Vec3> initial = random_surface_points(F, radius, 30, seed);
  double size = 1.3 * radius / std::sqrt(double(target)); // a first guess, close for the genus-2 surface
  Triangle_soup soup;
  for(int attempt = 0; attempt < 6; ++attempt)
  {
    soup = delaunay_surface_mesh(F, radius, size, initial);
    const double ratio = double(soup.points.size()) / target;
    if(std::abs(ratio - 1) < 0.03) break;
    size *= std::sqrt(ratio);
  }
  return soup;
}

/// Reverses all the triangles when most of them face against the gradient of F.
template <class Implicit>
void orient_along_gradient(const Implicit& F, const std::vector<Vec3>& points, std::vector<std::array<int, 3>>& triangles)
{
  long balance = 0;
  for(const auto& t : triangles)
  {
    const Vec3 &a = points[std::size_t(t[0])], &b = points[std::size_t(t[1])], &c = points[std::size_t(t[2])];
    balance += (b - a).cross(c - a).dot(F.gradient((a + b + c) / 3)) > 0 ? 1 : -1;
  }
  if(balance < 0)
    for(auto& t : triangles) std::swap(t[1], t[2]);
}

/// The traceless part of the shape operator of the implicit surface at its point p, as a + ib
/// in the tangent frame (e1, n x e1), e1 the normalized tangent part of `reference`: it
/// vanishes exactly at umbilics.
template <class Implicit>
Vec2 implicit_traceless_shape(const Implicit& F, const Vec3& p, const Vec3& reference)
{
  const Vec3 g = F.gradient(p), n = g.normalized();
  const Eigen::Matrix3d B = implicit_shape_operator(g, F.hessian(p));
  const Vec3 e1 = (reference - reference.dot(n) * n).normalized(), e2 = n.cross(e1);
  return Vec2(0.5 * (e1.dot(B * e1) - e2.dot(B * e2)), e1.dot(B * e2));
}

/// A chart of the implicit surface about its point p: (s, t) -> the projection of p + s e1 + t e2.
template <class Implicit>
Vec3 implicit_chart(const Implicit& F, const Vec3& p, const Vec3& e1, const Vec3& e2, double s, double t)
{
  return project_onto(F, p + s * e1 + t * e2);
}

/// Newton's method for a zero of the traceless shape operator from the point p of the
/// surface, in the chart about the current point at every step (a central-difference Jacobian,
/// steps of at most `max_step`). True, with the umbilic in p, when the steps vanish.
template <class Implicit>
bool newton_to_umbilic(const Implicit& F, Vec3& p, double max_step)
{
  Vec3 e1 = F.gradient(p).normalized().unitOrthogonal();
  const double fd = 1e-4 * max_step;
  for(int it = 0; it < 100; ++it)
  {
    const Vec3 n = F.gradient(p).normalized();
    e1 = (e1 - e1.dot(n) * n).normalized(); // carried along, so that the frame varies smoothly
    const Vec3 e2 = n.cross(e1);
    auto w = [&](double s, double t) { return implicit_traceless_shape(F, implicit_chart(F, p, e1, e2, s, t), e1); };
    Eigen::Matrix2d J;
    J.col(0) = (w(fd, 0) - w(-fd, 0)) / (2 * fd);
    J.col(1) = (w(0, fd) - w(0, -fd)) / (2 * fd);
    Vec2 step = -J.fullPivLu().solve(w(0, 0));
    if(!step.allFinite()) return false;
    if(step.norm() > max_step) step *= max_step / step.norm();
    p = implicit_chart(F, p, e1, e2, step.x(), step.y());
    if(step.norm() < 1e-13 * (1 + p.norm())) return true;
  }
  return false;
}

/// Twice the index of the curvature line field at the umbilic p of the implicit surface: the
/// winding number of the traceless shape operator around a small circle about p, turning
/// counterclockwise about the normal.
template <class Implicit>
int implicit_twice_index(const Implicit& F, const Vec3& p, double radius)
{
  const Vec3 n = F.gradient(p).normalized(), e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  return winding_number([&](double a) {
    return implicit_traceless_shape(F, implicit_chart(F, p, e1, e2, radius * std::cos(a), radius * std::sin(a)), e1);
  });
}

} // namespace internal

/// The umbilics of an implicit surface that `newton_to_umbilic` reaches from the seed points
/// (steps of at most `step`), each once, sorted by position, with twice their index.
template <class Implicit>
std::vector<Umbilic> find_implicit_umbilics(const Implicit& F, const std::vector<Vec3>& seeds, double step)
{
  std::vector<Umbilic> found;
  for(Vec3 p : seeds)
  {
    if(!internal::newton_to_umbilic(F, p, step)) continue;
    const Principal_frame f = implicit_frame(F.gradient(p), F.hessian(p));
    if(f.kmax - f.kmin > 1e-8 * (std::abs(f.kmax) + std::abs(f.kmin) + 1 / step)) continue;
    if(std::any_of(found.begin(), found.end(), [&](const Umbilic& u) { return (u.position - p).norm() < 1e-6; }))
      continue;
    found.push_back({Vec2::Zero(), p, internal::implicit_twice_index(F, p, 0.05 * step)});
  }
  std::sort(found.begin(), found.end(), [](const Umbilic& a, const Umbilic& b) {
    return std::lexicographical_compare(a.position.data(), a.position.data() + 3, b.position.data(),
                                        b.position.data() + 3);
  });
  return found;
}

/// The closed genus-2 surface of `Genus_two_surface`, irregularly triangulated with about
/// `target_vertices` vertices by CGAL's surface mesher, every vertex then projected onto the
/// surface to round-off, the triangles facing outwards (along the gradient). The exact frames
/// from the derivatives of F, and its four stars (index -1/2), found by Newton's method from
/// every vertex; they are given only when their indices add up to the Euler characteristic
/// -2 (Poincare-Hopf), so that none was missed. Below about 400 vertices, the mesher needs
/// more than the target to resolve the surface.
inline Reference_mesh make_genus_two_mesh(int target_vertices, unsigned seed = 1)
{
  const Genus_two_surface F;
  internal::Triangle_soup soup = internal::implicit_surface_mesh(F, F.radius, target_vertices, seed);
  Reference_mesh mesh;
  mesh.name = "genus-two";
  for(const Vec3& p : soup.points) mesh.points.push_back(project_onto(F, p));
  mesh.triangles = std::move(soup.triangles);
  internal::orient_along_gradient(F, mesh.points, mesh.triangles);
  if(internal::closed_surface_euler_characteristic(mesh.triangles, mesh.points.size()) != -2)
    throw std::runtime_error("genus-two: the mesh is not of genus 2");

  for(const Vec3& p : mesh.points)
  {
    const Principal_frame f = implicit_frame(F.gradient(p), F.hessian(p));
    mesh.umbilic.push_back(f.kmax - f.kmin <= 1e-6 * (std::abs(f.kmax) + std::abs(f.kmin)) ? 1 : 0);
    mesh.frames.push_back(f);
  }
  const std::vector<Umbilic> umbilics = find_implicit_umbilics(F, mesh.points, mesh.mean_edge_length());
  int twice_total = 0;
  for(const Umbilic& u : umbilics) twice_total += u.twice_index;
  if(twice_total == 2 * -2) mesh.umbilics = umbilics;
  return mesh;
}

/// Copies the mesh into any CGAL `MutableFaceGraph` with a vertex point map; the vertex
/// order of the graph is the order of `mesh.points`.
template <class PolygonMesh>
void copy_to_polygon_mesh(const Reference_mesh& mesh, PolygonMesh& pm)
{
  using Point = typename boost::property_traits<
    typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::type>::value_type;
  using vertex_descriptor = typename boost::graph_traits<PolygonMesh>::vertex_descriptor;
  auto vpm = get(CGAL::vertex_point, pm);
  std::vector<vertex_descriptor> vs;
  for(const Vec3& p : mesh.points)
  {
    vertex_descriptor v = add_vertex(pm);
    put(vpm, v, Point(p.x(), p.y(), p.z()));
    vs.push_back(v);
  }
  for(const auto& t : mesh.triangles)
    CGAL::Euler::add_face(std::vector<vertex_descriptor>{vs[t[0]], vs[t[1]], vs[t[2]]}, pm);
}

inline void write_off(const Reference_mesh& mesh, const std::string& path)
{
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << mesh.points.size() << ' ' << mesh.triangles.size() << " 0\n";
  for(const Vec3& p : mesh.points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for(const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if(!out) throw std::runtime_error("cannot write " + path);
}

} // namespace Reference_surfaces

#endif // QISO_TEST_REFERENCE_SURFACES_H
