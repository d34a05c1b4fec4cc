// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Quad meshes with known S-isothermic structure, for tests and benchmarks:
// - curvature-line grids in exact isothermic coordinates: the isothermic reference charts
//   (Enneper, catenoid, torus) and the quadrics (paraboloid, ellipsoid) through confocal
//   coordinates, whose Liouville metric gives isothermic coordinates by one quadrature
//   per direction;
// - plain lattices of a height field (not curvature lines);
// - exact discrete S-isothermic meshes: surfaces of revolution made of tangential
//   isosceles trapezoids (the planar exponential net is a special case), and pairs of
//   tangential polygons whose incircles touch.

#ifndef QISO_TEST_QUAD_GRIDS_H
#define QISO_TEST_QUAD_GRIDS_H

#include "reference_surfaces.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace Quad_grids {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point_3>;
using Reference_surfaces::Vec2;
using Reference_surfaces::Vec3;
constexpr double pi = Reference_surfaces::pi;

/// The quads of the lattice X(s0 + i ds, t0 + j dt), 0 <= i < ni, 0 <= j < nj, whose four
/// corners satisfy `inside`, oriented counterclockwise in (s,t). Cells that would pinch a
/// vertex (two cells meeting at a corner only) are dropped, and the largest edge-connected
/// component is kept: the result is a disk.
inline Mesh lattice_mesh(const std::function<Vec3(double, double)>& X, const std::function<bool(double, double)>& inside,
                         double s0, double t0, double ds, double dt, int ni, int nj)
{
  auto corner_inside = [&](int i, int j) { return inside(s0 + i * ds, t0 + j * dt); };
  std::vector<char> keep(std::size_t(ni) * nj, 0);
  auto cell = [&](int i, int j) -> char& { return keep[std::size_t(i) * nj + j]; };
  auto kept = [&](int i, int j) { return i >= 0 && j >= 0 && i < ni && j < nj && cell(i, j); };
  for(int i = 0; i < ni; ++i)
    for(int j = 0; j < nj; ++j)
      cell(i, j) = corner_inside(i, j) && corner_inside(i + 1, j) && corner_inside(i + 1, j + 1) && corner_inside(i, j + 1);
  for(bool changed = true; changed;)
  {
    changed = false;
    for(int i = 0; i <= ni; ++i)
      for(int j = 0; j <= nj; ++j)
      {
        // Cells around lattice vertex (i,j): (i-1,j-1), (i,j-1), (i,j), (i-1,j).
        const bool a = kept(i - 1, j - 1), b = kept(i, j - 1), c = kept(i, j), d = kept(i - 1, j);
        if(a && c && !b && !d)
        {
          cell(i, j) = 0;
          changed = true;
        }
        if(b && d && !a && !c)
        {
          cell(i - 1, j) = 0;
          changed = true;
        }
      }
  }
  // Largest edge-connected component.
  std::vector<int> component(keep.size(), -1);
  int best = -1, best_size = 0, count = 0;
  for(int i = 0; i < ni; ++i)
    for(int j = 0; j < nj; ++j)
    {
      if(!cell(i, j) || component[std::size_t(i) * nj + j] >= 0) continue;
      std::vector<std::pair<int, int>> stack{{i, j}};
      component[std::size_t(i) * nj + j] = count;
      int size = 0;
      while(!stack.empty())
      {
        auto [a, b] = stack.back();
        stack.pop_back();
        ++size;
        const int da[4] = {1, -1, 0, 0}, db[4] = {0, 0, 1, -1};
        for(int k = 0; k < 4; ++k)
        {
          const int u = a + da[k], v = b + db[k];
          if(kept(u, v) && component[std::size_t(u) * nj + v] < 0)
          {
            component[std::size_t(u) * nj + v] = count;
            stack.push_back({u, v});
          }
        }
      }
      if(size > best_size) best = count, best_size = size;
      ++count;
    }
  Mesh mesh;
  std::map<std::pair<int, int>, Mesh::Vertex_index> vertex;
  auto get_vertex = [&](int i, int j) {
    auto it = vertex.find({i, j});
    if(it != vertex.end()) return it->second;
    const Vec3 p = X(s0 + i * ds, t0 + j * dt);
    const auto v = mesh.add_vertex(Point_3(p.x(), p.y(), p.z()));
    vertex[{i, j}] = v;
    return v;
  };
  for(int i = 0; i < ni; ++i)
    for(int j = 0; j < nj; ++j)
      if(cell(i, j) && component[std::size_t(i) * nj + j] == best)
        if(mesh.add_face(get_vertex(i, j), get_vertex(i + 1, j), get_vertex(i + 1, j + 1), get_vertex(i, j + 1)) ==
           Mesh::null_face())
          throw std::runtime_error("lattice_mesh: a cell could not be added");
  return mesh;
}

/// A curvature-line grid of an isothermic reference surface (enneper, catenoid, torus,
/// and their -polygon variants): a square lattice in the exact isothermic coordinates
/// (s,t), trimmed to the domain, with about `quads` quads.
inline Mesh isothermic_chart_grid(const std::string& name, int quads)
{
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface(name);
  if(!S.isothermic) throw std::invalid_argument("isothermic_chart_grid: '" + name + "' has no isothermic chart");
  Vec2 lo = S.domain.boundary[0], hi = lo;
  for(const Vec2& p : S.domain.boundary) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // Domain area by the shoelace formula.
  double area = 0;
  const auto& B = S.domain.boundary;
  for(std::size_t i = 0, j = B.size() - 1; i < B.size(); j = i++) area += B[j].x() * B[i].y() - B[i].x() * B[j].y();
  area = std::abs(area) / 2;
  double h = std::sqrt(area / quads);
  Mesh mesh;
  for(int attempt = 0; attempt < 8; ++attempt)
  {
    const int ni = int(std::ceil((hi.x() - lo.x()) / h)) + 1, nj = int(std::ceil((hi.y() - lo.y()) / h)) + 1;
    mesh = lattice_mesh([&](double s, double t) { return S.position(s, t); },
                        [&](double s, double t) { return S.domain.contains(Vec2(s, t)); }, lo.x() - 0.5 * h,
                        lo.y() - 0.5 * h, h, h, ni, nj);
    const double ratio = double(mesh.number_of_faces()) / quads;
    if(std::abs(ratio - 1) < 0.05) break;
    h *= std::sqrt(ratio);
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------
// Quadrics in confocal (curvature-line) coordinates.
// ---------------------------------------------------------------------------------------

/// Composite Gauss-Legendre quadrature of a smooth f over [0, x].
inline double integrate(const std::function<double(double)>& f, double x)
{
  const int panels = 64;
  const double nodes[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  const double weights[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  double sum = 0;
  const double h = x / panels;
  for(int k = 0; k < panels; ++k)
  {
    const double mid = (k + 0.5) * h;
    for(int q = 0; q < 4; ++q) sum += weights[q] * f(mid + 0.5 * h * nodes[q]) * 0.5 * h;
  }
  return sum;
}

/// The inverse of an increasing smooth function F with derivative dF, by Newton's method.
inline double invert(const std::function<double(double)>& F, const std::function<double(double)>& dF, double y)
{
  double x = y / dF(0);
  for(int it = 0; it < 60; ++it)
  {
    const double step = (F(x) - y) / dF(x);
    x -= step;
    if(std::abs(step) < 1e-15 * (1 + std::abs(x))) break;
  }
  return x;
}

/// A quadric patch in isothermic curvature-line coordinates (s,t): X(s,t) = Y(a(s), b(t))
/// where Y is a curvature-line chart with metric e^{2w}(A(a) da^2 + B(b) db^2); then
/// s = int sqrt(A), t = int sqrt(B).
struct Isothermic_quadric
{
  std::function<Vec3(double, double)> chart;   // Y(a, b)
  std::function<double(double)> sqrt_A, sqrt_B; // ds/da, dt/db
  double a0 = 0, b0 = 0;                       // s = 0 at a = a0, t = 0 at b = b0

  double s_of(double a) const { return integrate([&](double u) { return sqrt_A(a0 + u); }, a - a0); }
  double t_of(double b) const { return integrate([&](double u) { return sqrt_B(b0 + u); }, b - b0); }
  Vec3 position(double s, double t) const
  {
    const double a = a0 + invert([&](double u) { return s_of(a0 + u); }, [&](double u) { return sqrt_A(a0 + u); }, s);
    const double b = b0 + invert([&](double u) { return t_of(b0 + u); }, [&](double u) { return sqrt_B(b0 + u); }, t);
    return chart(a, b);
  }
};

/// The paraboloid z = 2x^2 + y^2 (x^2/p + y^2/q = 2z, p = 1/4, q = 1/2) in the coordinates
/// (theta, sigma) of its confocal family: u = p + (q-p) sin^2 theta, v = q + sigma^2, so that
/// ds = sqrt(p + (q-p) sin^2 theta) dtheta, dt = sqrt((q + sigma^2)/(q - p + sigma^2)) dsigma.
/// The umbilics (+-1/4, 0) are at theta = +-pi/2, sigma = 0.
inline Isothermic_quadric paraboloid_quadric()
{
  const double p = 0.25, q = 0.5;
  Isothermic_quadric Q;
  Q.chart = [p, q](double theta, double sigma) {
    const double x = std::sqrt(p) * std::sin(theta) * std::sqrt(q - p + sigma * sigma);
    const double y = std::sqrt(q) * std::cos(theta) * sigma;
    return Vec3(x, y, 2 * x * x + y * y);
  };
  Q.sqrt_A = [p, q](double theta) { return std::sqrt(p + (q - p) * std::sin(theta) * std::sin(theta)); };
  Q.sqrt_B = [p, q](double sigma) { return std::sqrt((q + sigma * sigma) / (q - p + sigma * sigma)); };
  return Q;
}

/// The triaxial ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 of the reference "ellipsoid"
/// (a = 1.5, b = 1.35, c = 0.75) in ellipsoidal coordinates u = c^2 + (b^2-c^2) sin^2 theta,
/// v = b^2 + (a^2-b^2) sin^2 phi: ds = sqrt(u/(a^2-u)) dtheta, dt = sqrt(v/(v-c^2)) dphi.
/// The top (0, 0, c) is at theta = phi = pi/2, the umbilics at theta = pi/2, phi = 0, pi.
inline Isothermic_quadric ellipsoid_quadric()
{
  const double a = 1.5, b = 1.35, c = 0.75, a2 = a * a, b2 = b * b, c2 = c * c;
  Isothermic_quadric Q;
  Q.chart = [=](double theta, double phi) {
    const double u = c2 + (b2 - c2) * std::sin(theta) * std::sin(theta);
    const double v = b2 + (a2 - b2) * std::sin(phi) * std::sin(phi);
    const double x = a * std::sqrt((a2 - u) / (a2 - c2)) * std::cos(phi);
    const double y = b * std::cos(theta) * std::sin(phi);
    const double z = c * std::sin(theta) * std::sqrt((v - c2) / (a2 - c2));
    return Vec3(x, y, z);
  };
  Q.sqrt_A = [=](double theta) {
    const double u = c2 + (b2 - c2) * std::sin(theta) * std::sin(theta);
    return std::sqrt(u / (a2 - u));
  };
  Q.sqrt_B = [=](double phi) {
    const double v = b2 + (a2 - b2) * std::sin(phi) * std::sin(phi);
    return std::sqrt(v / (v - c2));
  };
  Q.a0 = pi / 2;
  Q.b0 = pi / 2;
  return Q;
}

/// A curvature-line grid of a quadric reference surface ("paraboloid" or "ellipsoid") in
/// isothermic coordinates: the square lattice of spacing h in (s,t) over the rectangle
/// [-S, S] x [-T, T], trimmed to the reference domain (the graph chart's (x,y) domain).
/// The rectangle keeps a margin from the umbilics; about `quads` quads.
inline Mesh quadric_isothermic_grid(const std::string& name, int quads)
{
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface(name);
  Isothermic_quadric Q;
  double s_half, t_half;
  if(name == "paraboloid")
  {
    Q = paraboloid_quadric();
    s_half = 0.8 * Q.s_of(pi / 2);
    t_half = Q.t_of(0.7);
  }
  else if(name == "ellipsoid")
  {
    Q = ellipsoid_quadric();
    s_half = Q.s_of(pi / 2 + 0.95);
    t_half = 0.8 * Q.t_of(pi);
  }
  else
    throw std::invalid_argument("quadric_isothermic_grid: unknown quadric '" + name + "'");
  auto inside = [&](double s, double t) {
    const Vec3 p = Q.position(s, t);
    return S.domain.contains(Vec2(p.x(), p.y()));
  };
  double h = std::sqrt(4 * s_half * t_half / quads);
  Mesh mesh;
  for(int attempt = 0; attempt < 8; ++attempt)
  {
    const int ni = int(std::ceil(2 * s_half / h)), nj = int(std::ceil(2 * t_half / h));
    const double hs = 2 * s_half / ni, ht = hs;
    mesh = lattice_mesh([&](double s, double t) { return Q.position(s, t); }, inside, -s_half, -0.5 * nj * ht, hs, ht,
                        ni, nj);
    const double ratio = double(mesh.number_of_faces()) / quads;
    if(std::abs(ratio - 1) < 0.05) break;
    h *= std::sqrt(ratio);
  }
  return mesh;
}

/// The lattice of a graph reference surface (paraboloid, ellipsoid, roof) in a frame
/// rotated by `angle` in the (x,y) plane, trimmed to the domain: a quad grid that does
/// not follow curvature lines. About `quads` quads.
inline Mesh graph_lattice(const std::string& name, int quads, double angle)
{
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface(name);
  const double c = std::cos(angle), s = std::sin(angle);
  auto to_xy = [=](double u, double v) { return Vec2(c * u - s * v, s * u + c * v); };
  double r = 0;
  for(const Vec2& p : S.domain.boundary) r = std::max(r, p.norm());
  double area = 0;
  const auto& B = S.domain.boundary;
  for(std::size_t i = 0, j = B.size() - 1; i < B.size(); j = i++) area += B[j].x() * B[i].y() - B[i].x() * B[j].y();
  area = std::abs(area) / 2;
  double h = std::sqrt(area / quads);
  Mesh mesh;
  for(int attempt = 0; attempt < 8; ++attempt)
  {
    const int n = int(std::ceil(2 * r / h)) + 1;
    mesh = lattice_mesh([&](double u, double v) { const Vec2 p = to_xy(u, v); return S.position(p.x(), p.y()); },
                        [&](double u, double v) { return S.domain.contains(to_xy(u, v)); }, -r, -r, h, h, n, n);
    const double ratio = double(mesh.number_of_faces()) / quads;
    if(std::abs(ratio - 1) < 0.05) break;
    h *= std::sqrt(ratio);
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------
// Exact discrete S-isothermic meshes.
// ---------------------------------------------------------------------------------------

/// A discrete S-isothermic surface of revolution: `sectors` of the N-gon prism around the
/// z axis and rings of radii rho_m; ring m+1 sits at the height that makes the legs of the
/// isosceles trapezoids equal to sin(pi/N)(rho_m + rho_{m+1}) (Pitot). Every quad is a
/// planar tangential trapezoid; mirror symmetry across the legs and through the middle of
/// the bases makes neighbouring incircles touch. Constant height 0 and rho_{m+1} =
/// e^a rho_m with tanh(a/2) = sin(pi/N) gives the planar exponential net.
inline Mesh s_isothermic_revolution(const std::vector<double>& rho, int N, int sectors)
{
  const double sn = std::sin(pi / N);
  std::vector<double> z(rho.size(), 0.0);
  for(std::size_t m = 0; m + 1 < rho.size(); ++m)
  {
    const double leg = sn * (rho[m] + rho[m + 1]), dr = rho[m + 1] - rho[m];
    if(leg < std::abs(dr) * (1 - 1e-12)) throw std::invalid_argument("s_isothermic_revolution: radii change too fast");
    z[m + 1] = z[m] + std::sqrt(std::max(0.0, leg * leg - dr * dr));
  }
  Mesh mesh;
  std::vector<std::vector<Mesh::Vertex_index>> v(rho.size());
  for(std::size_t m = 0; m < rho.size(); ++m)
    for(int k = 0; k <= sectors; ++k)
    {
      const double angle = 2 * pi * k / N;
      v[m].push_back(mesh.add_vertex(Point_3(rho[m] * std::cos(angle), rho[m] * std::sin(angle), z[m])));
    }
  for(std::size_t m = 0; m + 1 < rho.size(); ++m)
    for(int k = 0; k < sectors; ++k)
      mesh.add_face(v[m][std::size_t(k)], v[m][std::size_t(k + 1)], v[m + 1][std::size_t(k + 1)], v[m + 1][std::size_t(k)]);
  return mesh;
}

/// The vertices of the tangential polygon whose incircle has centre `centre`, radius r,
/// lies in the plane spanned by the orthonormal (e1, e2), and touches the edges at the
/// angles `tangent_angles` (increasing, consecutive gaps below pi, counterclockwise).
inline std::vector<Vec3> tangential_polygon(const Vec3& centre, const Vec3& e1, const Vec3& e2, double r,
                                            const std::vector<double>& tangent_angles)
{
  std::vector<Vec3> vertices;
  const std::size_t n = tangent_angles.size();
  for(std::size_t k = 0; k < n; ++k)
  {
    const double a = tangent_angles[k], b = k + 1 < n ? tangent_angles[k + 1] : tangent_angles[0] + 2 * pi;
    const double mid = 0.5 * (a + b), distance = r / std::cos(0.5 * (b - a));
    vertices.push_back(centre + distance * (std::cos(mid) * e1 + std::sin(mid) * e2));
  }
  return vertices;
}

/// Two tangential polygons sharing the edge AB whose incircles touch AB at the same point
/// T: a quad with incircle radius 1 and, across AB, a quad (or a triangle when
/// `second_is_triangle`) with incircle radius r2, hinged about AB by `hinge` radians. Every
/// S-isothermic residual of this mesh is zero.
inline Mesh touching_pair(double r2, double hinge, bool second_is_triangle)
{
  const Vec3 u(1, 0, 0), w1(0, 1, 0), n1(0, 0, 1);
  // First face: incircle of radius 1 centred at (0, 1, 0), touching AB (the x axis) at
  // T = origin (angle -pi/2); its corners B (right) and A (left) follow from the angles.
  const std::vector<double> first = {-pi / 2, -0.3, 1.2, 2.4};
  const std::vector<Vec3> P = tangential_polygon(Vec3(0, 1, 0), u, w1, 1.0, first);
  // P[0] = B (between -pi/2 and -0.3), P[3] = A (between 2.4 and 3pi/2).
  const Vec3 B = P[0], A = P[3];
  const double tB = B.x(), tA = -A.x(); // tangent lengths along AB from T
  const Vec3 w2 = std::cos(hinge) * w1 + std::sin(hinge) * n1;
  const Vec3 centre2 = -r2 * w2;
  const double dB = std::atan(tB / r2), dA = std::atan(tA / r2);
  std::vector<double> second = {pi / 2 - 2 * dB, pi / 2, pi / 2 + 2 * dA};
  if(!second_is_triangle) second.push_back(0.5 * (pi / 2 + 2 * dA + 2 * pi + pi / 2 - 2 * dB) + 0.2);
  // In the frame (u, w2) of the second face, T is at angle pi/2 from its centre.
  const std::vector<Vec3> Q = tangential_polygon(centre2, u, w2, r2, second);
  // Q[0] = B, Q[1] = A, Q[2...] the other corners.
  Mesh mesh;
  auto add = [&](const Vec3& p) { return mesh.add_vertex(Point_3(p.x(), p.y(), p.z())); };
  const auto a = add(A), b = add(B), p1 = add(P[1]), p2 = add(P[2]);
  mesh.add_face(a, b, p1, p2);
  std::vector<Mesh::Vertex_index> face2 = {b, a};
  for(std::size_t k = 2; k < Q.size(); ++k) face2.push_back(add(Q[k]));
  mesh.add_face(face2);
  return mesh;
}

/// Applies x -> scale * R x + t with a random rotation R and translation t.
inline void random_similarity(Mesh& mesh, double scale, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  const Eigen::Matrix3d R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  const Vec3 t(3 * g(rng), 3 * g(rng), 3 * g(rng));
  for(auto v : mesh.vertices())
  {
    const Point_3& p = mesh.point(v);
    const Vec3 q = scale * (R * Vec3(p.x(), p.y(), p.z())) + t;
    mesh.point(v) = Point_3(q.x(), q.y(), q.z());
  }
}

} // namespace Quad_grids

#endif // QISO_TEST_QUAD_GRIDS_H
