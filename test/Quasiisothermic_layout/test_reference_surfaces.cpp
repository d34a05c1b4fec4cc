// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The ground truth itself: the exact principal frames against closed forms, the umbilics
// and their indices, and the triangulations (disks, irregular, at the requested size; the
// closed torus and genus-2 surface: closed, oriented outwards, of their genus).

#include "reference_surfaces.h"

#include <CGAL/Surface_mesh.h>
#include <CGAL/Simple_cartesian.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

using namespace Reference_surfaces;

TEST(ReferenceSurfaces, EnneperAndCatenoidFramesMatchClosedForms)
{
  // Enneper: k = +-2/(1+s^2+t^2)^2; catenoid: k = +-1/cosh^2 s; both along the coordinate
  // lines, because (s,t) are curvature-line coordinates.
  const Surface enneper = make_surface("enneper"), catenoid = make_surface("catenoid");
  for(double s = -0.9; s <= 0.9; s += 0.15)
    for(double t = -0.9; t <= 0.9; t += 0.15)
    {
      Principal_frame f = enneper.frame(s, t);
      const double k = 2 / std::pow(1 + s * s + t * t, 2);
      EXPECT_NEAR(f.kmax, k, 1e-12);
      EXPECT_NEAR(f.kmin, -k, 1e-12);
      const Vec2 d = f.dmax_st.normalized();
      EXPECT_LT(std::min(std::abs(d.x()), std::abs(d.y())), 1e-12);

      f = catenoid.frame(s, t);
      EXPECT_NEAR(f.kmax, 1 / std::pow(std::cosh(s), 2), 1e-12);
      EXPECT_NEAR(f.kmin, -1 / std::pow(std::cosh(s), 2), 1e-12);
    }
}

TEST(ReferenceSurfaces, TorusChartIsIsothermic)
{
  // Conformal: Xs.Xt = 0, |Xs| = |Xt|; curvature lines: the coordinate lines; curvatures:
  // the meridian circle 1/r and the parallel cos(phi)/(R + r cos(phi)).
  const Surface torus = make_surface("torus");
  for(double s = -0.3; s <= 2.3; s += 0.2)
    for(double t = -0.6; t <= 0.6; t += 0.2)
    {
      const Chart_point c = torus.evaluate(s, t);
      EXPECT_NEAR(c.Xs.dot(c.Xt), 0, 1e-12);
      EXPECT_NEAR(c.Xs.norm(), c.Xt.norm(), 1e-12);
      const Principal_frame f = torus.frame(s, t);
      const double rho = std::hypot(c.X.x(), c.X.y()), cos_phi = rho - 2.0;
      // Signs with respect to Xs x Xt: positive where it points into the tube, towards
      // the centre of the meridian circle.
      const Vec3 tube_centre = 2.0 * Vec3(c.X.x(), c.X.y(), 0) / rho;
      const double sign = f.normal.dot(tube_centre - c.X) > 0 ? 1 : -1;
      const std::set<double> expected{sign * 1.0, sign * cos_phi / rho};
      EXPECT_NEAR(f.kmin, *expected.begin(), 1e-12);
      EXPECT_NEAR(f.kmax, *expected.rbegin(), 1e-12);
      const Vec2 d = f.dmax_st.normalized();
      EXPECT_LT(std::min(std::abs(d.x()), std::abs(d.y())), 1e-12);
    }
}

TEST(ReferenceSurfaces, FramesArePositivelyOrientedAndUnit)
{
  for(const std::string& name : all_surface_names())
  {
    const Reference_mesh m = make_reference_mesh(name, 400);
    for(const Principal_frame& f : m.frames)
    {
      EXPECT_NEAR(f.dmax.norm(), 1, 1e-12);
      EXPECT_NEAR(f.dmax.dot(f.normal), 0, 1e-12);
      EXPECT_NEAR(f.dmin.cross(f.dmax).dot(f.normal), 1, 1e-12) << name;
      EXPECT_GE(f.kmax, f.kmin);
    }
  }
}

TEST(ReferenceSurfaces, UmbilicsAndTheirIndices)
{
  // z = 2x^2 + y^2: umbilics where 4a^2x^2 = a/b - 1, i.e. (+-1/4, 0), both lemons.
  auto U = find_umbilics(make_surface("paraboloid"));
  ASSERT_EQ(U.size(), 2u);
  EXPECT_NEAR(U[0].st.x(), -0.25, 1e-10);
  EXPECT_NEAR(U[1].st.x(), 0.25, 1e-10);
  EXPECT_NEAR(U[0].st.y(), 0, 1e-10);
  EXPECT_EQ(U[0].twice_index, 1);
  EXPECT_EQ(U[1].twice_index, 1);

  // Ellipsoid a > b > c: umbilics at x = +-a sqrt((a^2-b^2)/(a^2-c^2)), y = 0.
  U = find_umbilics(make_surface("ellipsoid"));
  ASSERT_EQ(U.size(), 2u);
  const double a = 1.5, b = 1.35, c = 0.75, x0 = a * std::sqrt((a * a - b * b) / (a * a - c * c));
  EXPECT_NEAR(U[1].st.x(), x0, 1e-9);
  EXPECT_NEAR(U[0].st.x(), -x0, 1e-9);

  // The roof: two lemons and two stars.
  U = find_umbilics(make_surface("roof"));
  int lemons = 0, stars = 0;
  for(const Umbilic& u : U) (u.twice_index > 0 ? lemons : stars) += 1;
  EXPECT_EQ(lemons, 2);
  EXPECT_EQ(stars, 2);

  for(const std::string& name : isothermic_surface_names()) EXPECT_TRUE(find_umbilics(make_surface(name)).empty()) << name;
}

TEST(ReferenceSurfaces, TriangulationsAreIrregularDisksOfTheRequestedSize)
{
  using Mesh = CGAL::Surface_mesh<CGAL::Simple_cartesian<double>::Point_3>;
  for(const std::string& name : all_surface_names())
    for(int n : {500, 3000})
    {
      const Reference_mesh m = make_reference_mesh(name, n);
      EXPECT_NEAR(double(m.points.size()) / n, 1.0, 0.06) << name;
      Mesh sm;
      copy_to_polygon_mesh(m, sm);
      ASSERT_TRUE(sm.is_valid(false));
      EXPECT_EQ(long(sm.number_of_vertices()) - long(sm.number_of_edges()) + long(sm.number_of_faces()), 1) << name;
      std::size_t loops = 0;
      std::vector<char> seen(sm.number_of_halfedges(), 0);
      for(auto h : halfedges(sm))
        if(sm.is_border(h) && !seen[h])
        {
          ++loops;
          for(auto g : CGAL::halfedges_around_face(h, sm)) seen[g] = 1;
        }
      EXPECT_EQ(loops, 1u) << name;

      // Irregular: interior valences vary, and edge directions in the parameter plane are
      // spread out rather than concentrated on a few grid directions.
      std::map<int, int> valence;
      for(auto v : vertices(sm))
        if(!sm.is_border(v)) ++valence[int(sm.degree(v))];
      EXPECT_GE(valence.size(), 4u) << name;
      std::vector<int> histogram(18, 0);
      for(const auto& t : m.triangles)
        for(int k = 0; k < 3; ++k)
        {
          Vec2 d = m.parameters[t[(k + 1) % 3]] - m.parameters[t[k]];
          double angle = std::atan2(d.y(), d.x());
          if(angle < 0) angle += pi;
          ++histogram[std::min(17, int(angle / pi * 18))];
        }
      const int most = *std::max_element(histogram.begin(), histogram.end());
      EXPECT_LT(most, 3 * int(3 * m.triangles.size() / 18)) << name;
    }
}

TEST(ReferenceSurfaces, NoiseMovesAlongTheNormalByTheRequestedAmount)
{
  Reference_mesh clean = make_reference_mesh("enneper", 800);
  Reference_mesh noisy = clean;
  add_normal_noise(noisy, 0.05);
  const double bound = 0.05 * clean.mean_edge_length();
  double largest = 0;
  for(std::size_t i = 0; i < clean.points.size(); ++i)
  {
    const Vec3 d = noisy.points[i] - clean.points[i];
    EXPECT_NEAR(d.cross(clean.frames[i].normal).norm(), 0, 1e-12);
    EXPECT_LE(d.norm(), bound * (1 + 1e-12));
    largest = std::max(largest, d.norm());
  }
  EXPECT_GT(largest, 0.9 * bound);
}

namespace {

using Mesh = CGAL::Surface_mesh<CGAL::Simple_cartesian<double>::Point_3>;

const Reference_mesh& closed_torus()
{
  static const Reference_mesh m = make_closed_torus_mesh(3, 1, 3000);
  return m;
}

const Reference_mesh& genus_two()
{
  static const Reference_mesh m = make_genus_two_mesh(3000);
  return m;
}

// V - E + F, after checking that the mesh is a closed, consistently oriented 2-manifold:
// every directed edge in exactly one triangle and its reverse in another, no repeated
// triangle, and one fan of triangles around every vertex.
long closed_manifold_euler_characteristic(const Reference_mesh& m)
{
  std::map<std::pair<int, int>, int> directed;
  std::set<std::array<int, 3>> distinct;
  for(const auto& t : m.triangles)
  {
    std::array<int, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    distinct.insert(sorted);
    for(int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  EXPECT_EQ(distinct.size(), m.triangles.size()) << m.name;
  for(const auto& e : directed)
  {
    EXPECT_EQ(e.second, 1) << m.name;
    EXPECT_EQ(directed.count({e.first.second, e.first.first}), 1u) << m.name;
  }
  Mesh sm;
  copy_to_polygon_mesh(m, sm); // Euler::add_face refuses a face that would break the manifold
  EXPECT_EQ(sm.number_of_faces(), m.triangles.size()) << m.name;
  EXPECT_TRUE(sm.is_valid(false)) << m.name;
  EXPECT_TRUE(CGAL::is_closed(sm)) << m.name;
  std::vector<std::size_t> incident(m.points.size(), 0);
  for(const auto& t : m.triangles)
    for(int v : t) ++incident[std::size_t(v)];
  for(auto v : sm.vertices()) EXPECT_EQ(sm.degree(v), incident[v.idx()]) << m.name;
  return long(sm.number_of_vertices()) - long(sm.number_of_edges()) + long(sm.number_of_faces());
}

// Every triangle faces the way of the exact normals at its three vertices.
void expect_outwards(const Reference_mesh& m)
{
  for(const auto& t : m.triangles)
  {
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    for(int v : t) EXPECT_GT(n.dot(m.frames[v].normal), 0) << m.name;
  }
}

void expect_orthonormal_frames(const Reference_mesh& m)
{
  for(const Principal_frame& f : m.frames)
  {
    EXPECT_NEAR(f.dmax.norm(), 1, 1e-12);
    EXPECT_NEAR(f.dmin.norm(), 1, 1e-12);
    EXPECT_NEAR(f.normal.norm(), 1, 1e-12);
    EXPECT_NEAR(f.dmax.dot(f.dmin), 0, 1e-12);
    EXPECT_NEAR(f.dmax.dot(f.normal), 0, 1e-12);
    EXPECT_NEAR(f.dmin.dot(f.normal), 0, 1e-12);
    EXPECT_NEAR(f.dmin.cross(f.dmax).dot(f.normal), 1, 1e-12) << m.name;
    EXPECT_GE(f.kmax, f.kmin);
  }
}

// The frames against the derivative of a normal field that extends the surface's normal
// (whose level sets are surfaces): by central differences, dn(dmax) = -kmax dmax and
// dn(dmin) = -kmin dmin, up to 1e-6 of the curvature.
template <class Normal_field>
void expect_frames_diagonalize_dn(const Reference_mesh& m, const Normal_field& normal)
{
  for(std::size_t i = 0; i < m.points.size(); ++i)
  {
    const Principal_frame& f = m.frames[i];
    // Steps small against the radius of curvature and against the size of the surface.
    const double scale = std::abs(f.kmax) + std::abs(f.kmin), h = std::min(1e-4 / scale, 1e-5 * m.bbox_diagonal());
    auto dn = [&](const Vec3& d) -> Vec3 { return (normal(m.points[i] + h * d) - normal(m.points[i] - h * d)) / (2 * h); };
    const Vec3 along_max = dn(f.dmax), along_min = dn(f.dmin);
    EXPECT_LT(std::abs(along_max.dot(f.dmin)), 1e-6 * scale) << m.name << " vertex " << i;
    EXPECT_LT(std::abs(along_min.dot(f.dmax)), 1e-6 * scale) << m.name << " vertex " << i;
    EXPECT_LT((along_max + f.kmax * f.dmax).norm(), 1e-6 * scale) << m.name << " vertex " << i;
    EXPECT_LT((along_min + f.kmin * f.dmin).norm(), 1e-6 * scale) << m.name << " vertex " << i;
  }
}

} // namespace

TEST(ReferenceSurfaces, ClosedTorusAndGenusTwoAreClosedOutwardManifolds)
{
  const Reference_mesh &torus = closed_torus(), &genus = genus_two();
  EXPECT_EQ(closed_manifold_euler_characteristic(torus), 0);
  EXPECT_EQ(closed_manifold_euler_characteristic(genus), -2);
  for(const Reference_mesh* m : {&torus, &genus})
  {
    EXPECT_NEAR(double(m->points.size()) / 3000, 1.0, 0.05) << m->name;
    EXPECT_EQ(m->frames.size(), m->points.size());
    EXPECT_EQ(m->umbilic.size(), m->points.size());
    expect_outwards(*m);
    expect_orthonormal_frames(*m);
  }
  EXPECT_EQ(torus.name, "closed-torus");
  EXPECT_TRUE(torus.isothermic);
  EXPECT_EQ(genus.name, "genus-two");
  EXPECT_FALSE(genus.isothermic);
}

TEST(ReferenceSurfaces, ClosedTorusFramesFollowTheParallelsAndMeridians)
{
  // R = 3, r = 1: the points at the parameters, the outward normal from the core circle, dmax
  // along the parallel with kmax = -cos(phi) / rho, dmin along the meridian with kmin = -1/r.
  const Reference_mesh& m = closed_torus();
  const double R = 3, r = 1;
  auto outward = [R](const Vec3& p) {
    const Vec3 core = R * Vec3(p.x(), p.y(), 0).normalized();
    return Vec3((p - core).normalized());
  };
  const Surface S = [&] {
    Surface s;
    s.chart = [R, r](const Jet& a, const Jet& b) { return torus_chart(a, b, R, r); };
    return s;
  }();
  const double sigma_period = 2 * pi * r / std::sqrt(R * R - r * r);
  for(std::size_t i = 0; i < m.points.size(); ++i)
  {
    const Vec3& p = m.points[i];
    const Principal_frame& f = m.frames[i];
    EXPECT_GE(m.parameters[i].x(), 0);
    EXPECT_LT(m.parameters[i].x(), sigma_period);
    EXPECT_LT((S.position(m.parameters[i].x(), m.parameters[i].y()) - p).norm(), 1e-12);
    const double rho = std::hypot(p.x(), p.y());
    EXPECT_NEAR(std::hypot(rho - R, p.z()), r, 1e-12);
    EXPECT_LT((f.normal - outward(p)).norm(), 1e-12);
    const Vec3 parallel = Vec3(-p.y(), p.x(), 0) / rho;
    EXPECT_NEAR(std::abs(f.dmax.dot(parallel)), 1, 1e-12);
    EXPECT_NEAR(std::abs(f.dmin.dot(f.normal.cross(parallel))), 1, 1e-12);
    EXPECT_NEAR(f.kmax, -(rho - R) / r / rho, 1e-12);
    EXPECT_NEAR(f.kmin, -1 / r, 1e-12);
    EXPECT_FALSE(m.umbilic[i]);
  }
  EXPECT_TRUE(m.umbilics.empty());
  expect_frames_diagonalize_dn(m, outward);
}

TEST(ReferenceSurfaces, GenusTwoFramesAndUmbilicsAreExact)
{
  const Reference_mesh& m = genus_two();
  const Genus_two_surface F;
  auto normal = [&F](const Vec3& p) { return Vec3(F.gradient(p).normalized()); };
  for(std::size_t i = 0; i < m.points.size(); ++i)
  {
    const Vec3& p = m.points[i];
    EXPECT_LT(std::abs(F.value(p)), 1e-12);
    // The gradient against central differences of F; the frame's normal along it.
    const double h = 1e-6;
    Vec3 g;
    for(int k = 0; k < 3; ++k) g[k] = (F.value(p + h * Vec3::Unit(k)) - F.value(p - h * Vec3::Unit(k))) / (2 * h);
    EXPECT_LT((g - F.gradient(p)).norm(), 1e-8 * g.norm());
    EXPECT_LT((m.frames[i].normal - g.normalized()).norm(), 1e-6);
  }
  expect_frames_diagonalize_dn(m, normal);

  // Four stars, on the plane x = 0, and the indices add up to the Euler characteristic.
  ASSERT_EQ(m.umbilics.size(), 4u);
  int twice_total = 0;
  for(const Umbilic& u : m.umbilics)
  {
    twice_total += u.twice_index;
    EXPECT_EQ(u.twice_index, -1);
    EXPECT_NEAR(u.position.x(), 0, 1e-10);
    EXPECT_LT(std::abs(F.value(u.position)), 1e-12);
    const Principal_frame f = implicit_frame(F.gradient(u.position), F.hessian(u.position));
    EXPECT_LT(f.kmax - f.kmin, 1e-9 * std::abs(f.kmax));
  }
  EXPECT_EQ(twice_total, -4);
}
