// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The ground truth itself: the exact principal frames against closed forms, the umbilics
// and their indices, and the triangulations (disks, irregular, at the requested size).

#include "reference_surfaces.h"

#include <CGAL/Surface_mesh.h>
#include <CGAL/Simple_cartesian.h>

#include <gtest/gtest.h>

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
