// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Cone singularities from the curvature line field: the index on fields with known
// singularities, the discrete Poincare-Hopf / Gauss-Bonnet bookkeeping, the cones of the
// analytic surfaces against their exact umbilics, robustness to noise and re-indexing.
// Then the seamless integer-grid correction of the layout with those cones: transitions,
// cone positions and boundary directions checked from the corner coordinates themselves.

#include "reference_surfaces.h"


#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_confidence.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_singularities.h>
#include <CGAL/Quasiisothermic_layout/cut_graph.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>
#include <CGAL/Quasiisothermic_layout/interpolate_principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/place_cones_at_umbilics.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace QL = CGAL::Quasiisothermic_layout;
using namespace Reference_surfaces;

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
using edge_descriptor = Mesh::Edge_index;

namespace {

Kernel::Vector_3 to_cgal(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 to_eigen(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }
Vec3 to_eigen(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }
Kernel::Point_3 to_cgal_point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

/// A reference mesh with its curvature maps, as the curvature stage leaves them.
struct Field_mesh
{
  Mesh mesh;
  Mesh::Property_map<vertex_descriptor, double> kmax, kmin;
  Mesh::Property_map<vertex_descriptor, Kernel::Vector_3> dmax, dmin;
  Mesh::Property_map<edge_descriptor, double> alpha;
  double mean_edge_length = 0;

  explicit Field_mesh(const Reference_mesh& ref)
  {
    copy_to_polygon_mesh(ref, mesh);
    kmax = mesh.add_property_map<vertex_descriptor, double>("v:kmax", 0).first;
    kmin = mesh.add_property_map<vertex_descriptor, double>("v:kmin", 0).first;
    dmax = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmax", CGAL::NULL_VECTOR).first;
    dmin = mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmin", CGAL::NULL_VECTOR).first;
    alpha = mesh.add_property_map<edge_descriptor, double>("e:alpha", 0).first;
    mean_edge_length = ref.mean_edge_length();
    for(vertex_descriptor v : mesh.vertices())
    {
      const Principal_frame& f = ref.frames[v.idx()];
      put(kmax, v, f.kmax);
      put(kmin, v, f.kmin);
      put(dmax, v, to_cgal(f.dmax));
      put(dmin, v, to_cgal(f.dmin));
    }
    update_alpha();
  }
  void update_alpha() { QL::compute_curvature_line_angles(mesh, dmax, alpha); }
  Vec3 point(vertex_descriptor v) const { return to_eigen(mesh.point(v)); }
};

/// The cone curvature (over pi) that Gauss-Bonnet asks of a layout with every boundary
/// edge at its alpha, computed here from first principles: walking the boundary with the
/// surface on the left, an edge with line angle a has the direction pi/2 - a, so the layout's
/// interior angle at a vertex is pi + a_out - a_in modulo pi, the positive one closest to the
/// surface angle sum; then sum of cone curvatures = 2 pi - sum (pi - theta).
int required_cone_curvature(const Field_mesh& m)
{
  const Mesh& mesh = m.mesh;
  double boundary_turn = 0;
  for(auto h : mesh.halfedges())
  {
    if(!mesh.is_border(h)) continue;
    const vertex_descriptor v = mesh.source(h); // h runs against the walk: v -> previous
    const double a_in = m.alpha[mesh.edge(h)], a_out = m.alpha[mesh.edge(mesh.prev(h))];
    double surface = 0;
    for(auto g : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
    {
      if(mesh.is_border(g)) continue;
      const Vec3 o = m.point(mesh.target(g)), a = m.point(mesh.source(g)), b = m.point(mesh.target(mesh.next(g)));
      surface += std::acos(std::clamp((a - o).normalized().dot((b - o).normalized()), -1.0, 1.0));
    }
    double theta = pi + a_out - a_in;
    theta += pi * std::round((surface - theta) / pi);
    while(theta <= 0) theta += pi; // a layout angle is positive
    boundary_turn += pi - theta;
  }
  return int(std::lround((2 * pi - boundary_turn) / pi));
}

struct Expected_singularity
{
  Vec3 position;
  int twice_index;
};

/// Every cone within `tolerance` of an expected singularity of its sign, one cone each.
void expect_cones_at(const Field_mesh& m, const std::vector<QL::Cone<vertex_descriptor>>& cones,
                     const std::vector<Expected_singularity>& expected, double tolerance, const std::string& what)
{
  ASSERT_EQ(cones.size(), expected.size()) << what;
  std::vector<char> used(cones.size(), 0);
  for(const Expected_singularity& s : expected)
  {
    int best = -1;
    double best_distance = 1e300;
    for(std::size_t k = 0; k < cones.size(); ++k)
    {
      if(used[k] || cones[k].curvature_over_pi != s.twice_index) continue;
      const double d = (m.point(cones[k].vertex) - s.position).norm();
      if(d < best_distance)
      {
        best_distance = d;
        best = int(k);
      }
    }
    ASSERT_GE(best, 0) << what << ": no cone of sign " << s.twice_index << " left";
    used[best] = 1;
    EXPECT_LE(best_distance, tolerance) << what << ": cone of sign " << s.twice_index << " at "
                                        << best_distance / m.mean_edge_length << " mean edge lengths";
  }
}

std::vector<Expected_singularity> exact_umbilics(const Reference_mesh& ref)
{
  std::vector<Expected_singularity> out;
  for(const Umbilic& u : ref.umbilics) out.push_back({u.position, u.twice_index});
  return out;
}

Surface plane_disk(double radius)
{
  Surface S;
  S.name = "plane";
  S.chart = [](const Jet& s, const Jet& t) { return Jet3{s, t, Jet(0.0)}; };
  S.domain = Domain::disk(Vec2(0, 0), radius);
  return S;
}

/// A planar line field with singularities: angle of the line = sum of k_i arg(z - z_i) / 2.
void set_planar_field(Field_mesh& m, const std::vector<std::pair<Vec2, int>>& singularities)
{
  for(vertex_descriptor v : m.mesh.vertices())
  {
    const Vec3 p = m.point(v);
    double angle = 0.3;
    for(const auto& [z, k] : singularities) angle += 0.5 * k * std::atan2(p.y() - z.y(), p.x() - z.x());
    put(m.dmax, v, Kernel::Vector_3(std::cos(angle), std::sin(angle), 0));
    put(m.kmax, v, 1.0);
    put(m.kmin, v, 0.0);
  }
  m.update_alpha();
}

QL::Curvature_line_singularity_parameters raw_field()
{
  QL::Curvature_line_singularity_parameters p;
  p.smoothing_length = 0;
  p.cancellation_radius = 0;
  return p;
}

} // namespace

// ---------------------------------------------------------------------------------------
// The index on fields whose singularities are known.
// ---------------------------------------------------------------------------------------

TEST(CurvatureLineIndex, PlanarFieldsWithKnownSingularities)
{
  Field_mesh m(make_reference_mesh(plane_disk(1.0), 1500, 3));
  const double h = m.mean_edge_length;
  struct Case
  {
    std::string name;
    std::vector<std::pair<Vec2, int>> singularities;
  };
  const std::vector<Case> cases = {
    {"sqrt(z): lemon", {{Vec2(0.113, 0.047), +1}}},
    {"sqrt(conj z): star", {{Vec2(-0.071, 0.139), -1}}},
    {"two lemons, two stars",
     {{Vec2(-0.45, 0.2), +1}, {Vec2(0.5, -0.1), +1}, {Vec2(0.05, 0.55), -1}, {Vec2(0.02, -0.5), -1}}},
    {"z: a +1 at one point", {{Vec2(0.2, -0.3), +2}}},
    {"none", {}},
  };
  for(const Case& c : cases)
  {
    set_planar_field(m, c.singularities);
    std::vector<Expected_singularity> expected;
    int expected_total = 0;
    for(const auto& [z, k] : c.singularities)
    {
      for(int copy = 0; copy < std::abs(k); ++copy) expected.push_back({Vec3(z.x(), z.y(), 0), k > 0 ? 1 : -1});
      expected_total += k;
    }
    // The raw field: exactly the singularities, each at a vertex of the triangle holding it.
    const auto raw = QL::compute_curvature_line_singularities(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, raw_field());
    EXPECT_LT(raw.index_rounding, 1e-9) << c.name;
    EXPECT_EQ(raw.total_twice_index, expected_total) << c.name;
    EXPECT_EQ(raw.interior_twice_index, expected_total) << c.name;
    EXPECT_EQ(raw.total_twice_index, required_cone_curvature(m)) << c.name;
    int sum_abs = 0;
    for(const auto& s : raw.singularities)
    {
      sum_abs += std::abs(s.twice_index);
      double nearest = 1e300;
      for(const auto& [z, k] : c.singularities)
        if(k * s.twice_index > 0) nearest = std::min(nearest, (m.point(s.vertex) - Vec3(z.x(), z.y(), 0)).norm());
      EXPECT_LE(nearest, 1.5 * h) << c.name;
    }
    EXPECT_EQ(sum_abs, int(expected.size())) << c.name;

    // The cones, with the default smoothing.
    const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, expected_total);
    EXPECT_EQ(cones.removed + cones.added, 0) << c.name;
    expect_cones_at(m, cones.cones, expected, 2 * h, c.name);
  }
}

TEST(CurvatureLineIndex, NearbyPairsCancel)
{
  Field_mesh m(make_reference_mesh(plane_disk(1.0), 1500, 4));
  const double h = m.mean_edge_length;
  // A lemon and a star 1.5 edges apart, and a lone lemon far away.
  set_planar_field(m, {{Vec2(0.1, 0.1), +1}, {Vec2(0.1 + 1.5 * h, 0.1), -1}, {Vec2(-0.5, -0.3), +1}});
  QL::Curvature_line_singularity_parameters p = raw_field();
  const auto raw = QL::compute_curvature_line_singularities(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, p);
  EXPECT_EQ(raw.singularities.size(), 3u);
  p.cancellation_radius = 3;
  const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, 1, p);
  EXPECT_EQ(cones.cancelled, 2);
  expect_cones_at(m, cones.cones, {{Vec3(-0.5, -0.3, 0), +1}}, 1.5 * h, "pair cancelled");
  p.cancellation_radius = 1;
  const auto kept = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, 1, p);
  EXPECT_EQ(kept.cancelled, 0);
  EXPECT_EQ(kept.cones.size(), 3u);
}

TEST(CurvatureLineCones, ConesOfOneSignKeepTheirSeparation)
{
  Field_mesh m(make_reference_mesh(plane_disk(1.0), 1500, 4));
  const double h = m.mean_edge_length;
  // Two stars 1.2 edges apart and a lemon far away, none cancelled.
  set_planar_field(m, {{Vec2(0.1, 0.1), -1}, {Vec2(0.1 + 1.2 * h, 0.1), -1}, {Vec2(-0.5, -0.3), +1}});
  const int required = required_cone_curvature(m);
  QL::Curvature_line_singularity_parameters p = raw_field();
  p.localisation_radius = 0;
  auto star_distance = [&](const std::vector<QL::Cone<vertex_descriptor>>& cones) {
    std::vector<Vec3> stars;
    for(const auto& c : cones)
      if(c.curvature_over_pi < 0) stars.push_back(m.point(c.vertex));
    EXPECT_EQ(stars.size(), 2u);
    return stars.size() == 2 ? (stars[0] - stars[1]).norm() : 0.0;
  };
  p.min_cone_separation = 0;
  const auto close = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required, p);
  EXPECT_LT(star_distance(close.cones), 2.5 * h) << "the stars where the field has them";
  EXPECT_EQ(close.separated, 0);
  p.min_cone_separation = 4;
  const auto apart = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required, p);
  // Along edges at least 4 mean edge lengths, so in space at least about 3 on this mesh.
  EXPECT_GE(star_distance(apart.cones), 3 * h);
  EXPECT_LE(star_distance(apart.cones), 6 * h) << "moved no farther than needed";
  EXPECT_EQ(apart.separated, 1);
  EXPECT_EQ(QL::total_curvature_over_pi(apart.cones), required);
}

TEST(CurvatureLineCones, ClosedSurfaceGetsAnEvenNumberOfPositiveCones)
{
  // On a sphere, a line field with five lemons and one star: in the stereographic chart
  // z = (x + iy) / (1 - z) its angle is arg(f(z)) / 2, f with five zeros and one pole (at
  // infinity it is regular: f grows like z^4).
  Field_mesh m(make_closed_ellipsoid_mesh(1.0, 0.999, 0.998, 2000));
  const std::vector<std::complex<double>> lemons = {{0, 0}, {0.9, 0}, {-0.9, 0}, {0, 0.9}, {0, -0.9}};
  const std::complex<double> star(0.45, 0.45);
  auto chart_point = [](std::complex<double> z) -> Vec3 {
    const double n = std::norm(z);
    return Vec3(2 * z.real(), 2 * z.imag(), n - 1) / (n + 1);
  };
  for(vertex_descriptor v : m.mesh.vertices())
  {
    const Vec3 p = m.point(v).normalized();
    const std::complex<double> z(p.x() / (1 - p.z()), p.y() / (1 - p.z()));
    std::complex<double> f = 1.0 / (z - star);
    for(const auto& a : lemons) f *= z - a;
    const double angle = 0.5 * std::arg(f), step = 1e-6 * (1 + std::abs(z));
    const Vec3 du = (chart_point(z + step) - chart_point(z - step)) / (2 * step);
    const Vec3 dv = (chart_point(z + std::complex<double>(0, step)) - chart_point(z - std::complex<double>(0, step))) / (2 * step);
    put(m.dmax, v, to_cgal((std::cos(angle) * du + std::sin(angle) * dv).normalized()));
    put(m.kmax, v, 1.0);
    put(m.kmin, v, 0.0);
  }
  m.update_alpha();
  const auto raw = QL::compute_curvature_line_singularities(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, raw_field());
  int lemons_found = 0, stars_found = 0;
  for(const auto& s : raw.singularities) (s.twice_index > 0 ? lemons_found : stars_found) += std::abs(s.twice_index);
  EXPECT_EQ(lemons_found, 5);
  EXPECT_EQ(stars_found, 1);
  QL::Curvature_line_singularity_parameters p = raw_field();
  p.localisation_radius = 0;
  const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, 4, p);
  int positive = 0;
  for(const auto& c : cones.cones) positive += c.curvature_over_pi > 0;
  EXPECT_EQ(positive % 2, 0) << "a seamless layout of a closed surface needs an even number of +pi cones";
  EXPECT_EQ(cones.cancelled_pairs, 1);
  EXPECT_EQ(cones.cones.size(), 4u) << "the star and the lemon nearest it cancelled";
  EXPECT_EQ(QL::total_curvature_over_pi(cones.cones), 4);
}

TEST(CurvatureLineIndex, SingularitiesNearTheBoundaryBecomeInteriorCones)
{
  Field_mesh m(make_reference_mesh(plane_disk(1.0), 1200, 5));
  const double h = m.mean_edge_length;
  for(int k = 0; k < 12; ++k)
  {
    const double a = 2 * pi * k / 12 + 0.1;
    for(double r : {1.0 - 0.2 * h, 1.0 - 0.6 * h})
    {
      const Vec2 z(r * std::cos(a), r * std::sin(a));
      const int sign = k % 2 ? 1 : -1;
      set_planar_field(m, {{z, sign}});
      const int required = required_cone_curvature(m);
      const auto raw = QL::compute_curvature_line_singularities(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, raw_field());
      EXPECT_EQ(raw.total_twice_index, required);
      const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required);
      EXPECT_EQ(QL::total_curvature_over_pi(cones.cones), required);
      EXPECT_EQ(cones.removed + cones.added, 0);
      for(const auto& cone : cones.cones)
      {
        EXPECT_FALSE(m.mesh.is_border(cone.vertex));
        EXPECT_LE((m.point(cone.vertex) - Vec3(z.x(), z.y(), 0)).norm(), 2.5 * h);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Gauss-Bonnet bookkeeping: for ANY field and ANY boundary angles alpha, the indices of all
// vertices add up to the cone curvature that the boundary angles ask of the layout.
// ---------------------------------------------------------------------------------------

TEST(CurvatureLineIndex, PoincareHopfHoldsForRandomFieldsOnCurvedSurfaces)
{
  for(const std::string name : {"paraboloid", "roof", "torus-polygon", "ellipsoid"})
  {
    Field_mesh m(make_reference_mesh(name, 800, 2));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> uniform(-pi, pi);
    for(int trial = 0; trial < 3; ++trial)
    {
      for(vertex_descriptor v : m.mesh.vertices())
      {
        // A random tangent direction and a random anisotropy.
        const Vec3 n = [&] {
          Vec3 s = Vec3::Zero();
          for(auto f : CGAL::faces_around_target(m.mesh.halfedge(v), m.mesh))
            if(f != Mesh::null_face())
            {
              auto h = m.mesh.halfedge(f);
              const Vec3 a = m.point(m.mesh.source(h)), b = m.point(m.mesh.target(h)),
                         c = m.point(m.mesh.target(m.mesh.next(h)));
              s += (b - a).cross(c - a);
            }
          return Vec3(s.normalized());
        }();
        const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
        const double a = uniform(rng);
        put(m.dmax, v, to_cgal(std::cos(a) * e1 + std::sin(a) * e2));
        put(m.kmax, v, 1.0 + std::abs(uniform(rng)));
        put(m.kmin, v, 0.0);
      }
      m.update_alpha();
      if(trial == 2) // boundary angles unrelated to the field
        for(edge_descriptor e : m.mesh.edges()) put(m.alpha, e, 0.5 * uniform(rng));
      const int required = required_cone_curvature(m);
      std::vector<double> theta(m.mesh.number_of_vertices());
      const auto boundary =
        QL::compute_boundary_angles(m.mesh, m.alpha, CGAL::make_property_map(theta));
      EXPECT_EQ(boundary.required_cone_curvature_over_pi, required) << name;
      for(double smoothing : {0.0, 2.0})
      {
        QL::Curvature_line_singularity_parameters p = raw_field();
        p.smoothing_length = smoothing;
        const auto raw = QL::compute_curvature_line_singularities(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, p);
        EXPECT_LT(raw.index_rounding, 1e-9) << name;
        EXPECT_EQ(raw.total_twice_index, required) << name << " trial " << trial << " smoothing " << smoothing;
        int sum = 0;
        for(const auto& s : raw.singularities) sum += s.twice_index;
        EXPECT_EQ(sum, raw.total_twice_index);
        if(smoothing == 0 && trial < 2)
        {
          EXPECT_GT(raw.singularities.size(), 50u) << "a random field is singular";
        }
        // Whatever the field, the cones fit the requirement.
        const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required, p);
        EXPECT_EQ(QL::total_curvature_over_pi(cones.cones), required);
        EXPECT_EQ(cones.removed + cones.added, 0);
        for(const auto& cone : cones.cones) EXPECT_FALSE(m.mesh.is_border(cone.vertex));
      }
    }
  }
}

TEST(CurvatureLineIndex, ReconciliationWithAnotherTotalDropsTheLeastSignificantCones)
{
  const Reference_mesh ref = make_reference_mesh("roof", 3000);
  Field_mesh m(ref);
  const int required = required_cone_curvature(m);
  ASSERT_EQ(required, 0);
  // Asking for +1: the star nearest the boundary goes.
  auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, +1);
  EXPECT_EQ(QL::total_curvature_over_pi(cones.cones), 1);
  EXPECT_EQ(cones.removed, 1);
  EXPECT_EQ(cones.added, 0);
  std::vector<Expected_singularity> expected;
  Expected_singularity nearest_star{Vec3::Zero(), 0};
  double nearest_star_distance = 1e300;
  std::vector<int> boundary;
  for(vertex_descriptor v : m.mesh.vertices())
    if(m.mesh.is_border(v)) boundary.push_back(int(v.idx()));
  for(const Umbilic& u : ref.umbilics)
  {
    double d = 1e300;
    for(int b : boundary) d = std::min(d, (ref.points[b] - u.position).norm());
    if(u.twice_index < 0 && d < nearest_star_distance)
    {
      nearest_star_distance = d;
      nearest_star = {u.position, u.twice_index};
    }
  }
  for(const Umbilic& u : ref.umbilics)
    if(!(u.position == nearest_star.position)) expected.push_back({u.position, u.twice_index});
  expect_cones_at(m, cones.cones, expected, 2 * m.mean_edge_length, "roof asked for +1");

  // The paraboloid asked for 0 loses both lemons; asked for 3 it gets one more +1 cone.
  Field_mesh p(make_reference_mesh("paraboloid", 1500));
  ASSERT_EQ(required_cone_curvature(p), 2);
  cones = QL::detect_curvature_line_cones(p.mesh, p.kmax, p.kmin, p.dmax, p.alpha, 0);
  EXPECT_TRUE(cones.cones.empty());
  EXPECT_EQ(cones.removed, 2);
  cones = QL::detect_curvature_line_cones(p.mesh, p.kmax, p.kmin, p.dmax, p.alpha, 3);
  EXPECT_EQ(QL::total_curvature_over_pi(cones.cones), 3);
  EXPECT_EQ(cones.added, 1);
  for(const auto& cone : cones.cones) EXPECT_FALSE(p.mesh.is_border(cone.vertex));
}

// ---------------------------------------------------------------------------------------
// The exact principal fields of the analytic surfaces.
// ---------------------------------------------------------------------------------------

TEST(CurvatureLineCones, ExactFieldsOfTheReferenceSurfaces)
{
  for(const std::string& name : all_surface_names())
  {
    const Reference_mesh ref = make_reference_mesh(name, 3000);
    Field_mesh m(ref);
    const int required = required_cone_curvature(m);
    const std::vector<Expected_singularity> expected = exact_umbilics(ref);
    int expected_total = 0;
    for(const auto& s : expected) expected_total += s.twice_index;
    EXPECT_EQ(required, expected_total) << name << ": the boundary angles ask for the umbilics";

    const auto raw = QL::compute_curvature_line_singularities(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, raw_field());
    EXPECT_EQ(raw.total_twice_index, required) << name;
    EXPECT_EQ(raw.singularities.size(), expected.size()) << name << ": the exact field has no spurious singularity";

    const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required);
    EXPECT_EQ(cones.removed + cones.added + cones.cancelled + cones.moved_inwards, 0) << name;
    expect_cones_at(m, cones.cones, expected, 2 * m.mean_edge_length, name);
    // Each at the interior vertex nearest to its umbilic: the best place for the layout.
    for(const auto& s : expected)
    {
      double nearest = 1e300;
      for(vertex_descriptor v : m.mesh.vertices())
        if(!m.mesh.is_border(v)) nearest = std::min(nearest, (m.point(v) - s.position).norm());
      double cone_distance = 1e300;
      for(const auto& cone : cones.cones)
        if(cone.curvature_over_pi == s.twice_index)
          cone_distance = std::min(cone_distance, (m.point(cone.vertex) - s.position).norm());
      EXPECT_NEAR(cone_distance, nearest, 1e-12) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Robustness.
// ---------------------------------------------------------------------------------------

namespace {

/// Adds complex Gaussian noise of standard deviation sigma (relative to the mean of
/// (kmax - kmin)/2) to the traceless curvature tensor (kmax - kmin)/2 exp(2i phi) of every
/// vertex: the error of a curvature estimate, whose directions are noise near umbilics.
void add_tensor_noise(Field_mesh& m, const Reference_mesh& ref, double sigma, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  double mean = 0;
  for(const auto& f : ref.frames) mean += 0.5 * (f.kmax - f.kmin);
  mean /= double(ref.frames.size());
  for(vertex_descriptor v : m.mesh.vertices())
  {
    const Principal_frame& f = ref.frames[v.idx()];
    const std::complex<double> q = 0.5 * (f.kmax - f.kmin) + sigma * mean * std::complex<double>(normal(rng), normal(rng));
    const double phi = 0.5 * std::arg(q), mid = 0.5 * (f.kmax + f.kmin);
    put(m.dmax, v, to_cgal(std::cos(phi) * f.dmax + std::sin(phi) * f.normal.cross(f.dmax)));
    put(m.kmax, v, mid + std::abs(q));
    put(m.kmin, v, mid - std::abs(q));
  }
  m.update_alpha();
}

/// Rotates every direction by a uniform random angle in [-amplitude, amplitude].
void add_angular_noise(Field_mesh& m, const Reference_mesh& ref, double amplitude, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  for(vertex_descriptor v : m.mesh.vertices())
  {
    const Principal_frame& f = ref.frames[v.idx()];
    const double a = uniform(rng);
    put(m.dmax, v, to_cgal(std::cos(a) * f.dmax + std::sin(a) * f.normal.cross(f.dmax)));
  }
  m.update_alpha();
}

} // namespace

TEST(CurvatureLineCones, SameConesUnderNoise)
{
  // The estimated field is modelled by noise on the exact one (no curvature estimator is
  // used here): Gaussian noise of 30% of the mean anisotropy on the traceless curvature
  // tensor, the error model of an estimate, whose directions are noise near umbilics; or
  // every direction turned by a uniform random angle up to 45 degrees. The boundary angles
  // come from the smoothed field, as the layout would take them. With so much noise at every
  // vertex, no single direction is defined (compute_curvature_line_confidence()); the
  // detection is asked to take the field as defined everywhere, as a user who knows it is.
  QL::Curvature_line_singularity_parameters defined_everywhere;
  defined_everywhere.confidence.undefined_ratio = 0;
  defined_everywhere.confidence.defined_ratio = 1e-12;
  for(const std::string name : {"paraboloid", "ellipsoid", "roof", "enneper", "torus"})
  {
    const Reference_mesh ref = make_reference_mesh(name, 3000, 0.01); // 1% normal noise
    const std::vector<Expected_singularity> expected = exact_umbilics(ref);
    for(int model = 0; model < 2; ++model)
      for(unsigned seed : {5u, 6u})
      {
        Field_mesh m(ref);
        const std::string what =
          name + (model == 0 ? " tensor noise 30%" : " angular noise 45 degrees") + " seed " + std::to_string(seed);
        if(model == 0) add_tensor_noise(m, ref, 0.30, seed);
        else add_angular_noise(m, ref, 45 * pi / 180, seed);
        auto smoothed = m.mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:smoothed_dmax").first;
        QL::smooth_curvature_line_field(m.mesh, m.kmax, m.kmin, m.dmax, smoothed, defined_everywhere);
        QL::compute_curvature_line_angles(m.mesh, smoothed, m.alpha);
        const int required = required_cone_curvature(m);
        int expected_total = 0;
        for(const auto& s : expected) expected_total += s.twice_index;
        EXPECT_EQ(required, expected_total) << what;
        const auto raw = QL::compute_curvature_line_singularities(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, raw_field());
        const auto cones =
          QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required, defined_everywhere);
        EXPECT_EQ(QL::total_curvature_over_pi(cones.cones), required) << what;
        EXPECT_EQ(cones.removed + cones.added, 0) << what;
        expect_cones_at(m, cones.cones, expected, 2 * m.mean_edge_length, what);
        if(model == 0 && !expected.empty())
        {
          EXPECT_GT(raw.singularities.size(), expected.size()) << what << ": noisy";
        }
        std::cout << what << ": raw singularities " << raw.singularities.size() << ", smoothed "
                  << cones.field.singularities.size() << ", cancelled " << cones.cancelled << ", cones "
                  << cones.cones.size() << '\n';
      }
  }
}

TEST(CurvatureLineCones, SameConesFromTheCurvatureEstimatorWithOnePercentNoise)
{
  // The package's default estimator on the mesh with and without 1% normal noise; the
  // boundary angles from its directions, as the pipeline takes them.
  for(const std::string name : {"paraboloid", "ellipsoid", "roof", "enneper", "catenoid-polygon", "torus"})
    for(double noise : {0.0, 0.01})
    {
      const Reference_mesh ref = make_reference_mesh(name, 3000, noise);
      Field_mesh m(ref);
      auto dmin = m.mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:dmin").first;
      QL::estimate_principal_curvatures(m.mesh, m.kmax, m.kmin, m.dmax, dmin);
      m.update_alpha();
      const int required = required_cone_curvature(m);
      const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required);
      const std::string what = name + " noise " + std::to_string(noise);
      EXPECT_EQ(cones.removed + cones.added, 0) << what;
      expect_cones_at(m, cones.cones, exact_umbilics(ref), 2 * m.mean_edge_length, what);
    }
}

namespace {

/// The confidence of every vertex of `m`, from its curvature maps.
std::vector<double> confidence_of(const Field_mesh& m, const QL::Curvature_line_confidence_parameters& settings = {})
{
  std::map<vertex_descriptor, double> values;
  auto map = boost::make_assoc_property_map(values);
  QL::compute_curvature_line_confidence(m.mesh, m.kmax, m.kmin, m.dmax, map, settings);
  std::vector<double> out;
  for(vertex_descriptor v : m.mesh.vertices()) out.push_back(values.at(v));
  return out;
}

void estimate_curvature(Field_mesh& m)
{
  auto dmin = m.mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:estimated_dmin").first;
  QL::estimate_principal_curvatures(m.mesh, m.kmax, m.kmin, m.dmax, dmin);
  m.update_alpha();
}

double fraction(const std::vector<double>& c, const std::function<bool(std::size_t)>& counted,
                const std::function<bool(double)>& test)
{
  std::size_t n = 0, hit = 0;
  for(std::size_t v = 0; v < c.size(); ++v)
    if(counted(v))
    {
      ++n;
      hit += test(c[v]) ? 1 : 0;
    }
  return n > 0 ? double(hit) / double(n) : 1.0;
}

} // namespace

TEST(CurvatureLineConfidence, UmbilicNearUmbilicAndAnisotropicSurfaces)
{
  auto all = [](std::size_t) { return true; };
  auto defined = [](double c) { return c >= 1; };
  auto undefined = [](double c) { return c <= 0; };
  for(bool estimated : {false, true})
    for(double noise : {0.0, 0.01})
    {
      if(!estimated && noise > 0) continue;
      const std::string how = estimated ? " estimated, noise " + std::to_string(noise) : " exact";
      // Umbilic everywhere: nothing defined, whether the curvatures are exact (no anisotropy
      // at all) or estimated (anisotropy as large as its error).
      {
        Field_mesh m(make_reference_mesh("sphere-cap", 3000, noise));
        if(estimated) estimate_curvature(m);
        EXPECT_GE(fraction(confidence_of(m), all, undefined), estimated ? 0.97 : 1.0) << "sphere-cap" << how;
      }
      // Nearly umbilic (semi-axes 1.06, 1, 0.95) but not umbilic: defined but near its two
      // umbilics, which are just inside the boundary.
      {
        const Reference_mesh ref = make_reference_mesh("near-sphere", 3000, noise);
        Field_mesh m(ref);
        if(estimated) estimate_curvature(m);
        EXPECT_GE(fraction(confidence_of(m), all, defined), noise > 0 ? 0.9 : 0.97) << "near-sphere" << how;
      }
      // Anisotropic: defined but within a few edge lengths of its umbilics.
      {
        const Reference_mesh ref = make_reference_mesh("paraboloid", 3000, noise);
        Field_mesh m(ref);
        if(estimated) estimate_curvature(m);
        const std::vector<double> c = confidence_of(m);
        auto far_from_umbilics = [&](std::size_t v) {
          for(const Umbilic& u : ref.umbilics)
            if((ref.points[v] - u.position).norm() < 5 * m.mean_edge_length) return false;
          return true;
        };
        EXPECT_EQ(fraction(c, far_from_umbilics, defined), 1.0) << "paraboloid" << how;
        EXPECT_LT(fraction(c, all, defined), 1.0) << "paraboloid" << how << ": its umbilics";
      }
      // Umbilic in part: the cylinder wall defined, the hemispherical cap not, away from
      // where they meet.
      {
        const Reference_mesh ref = make_reference_mesh("capsule", 3000, noise);
        Field_mesh m(ref);
        if(estimated) estimate_curvature(m);
        const std::vector<double> c = confidence_of(m);
        const double margin = 4 * m.mean_edge_length;
        auto on_wall = [&](std::size_t v) { return ref.points[v].z() < -margin; };
        auto on_cap = [&](std::size_t v) { return ref.points[v].z() > margin; };
        EXPECT_GE(fraction(c, on_wall, defined), 0.97) << "capsule wall" << how;
        EXPECT_GE(fraction(c, on_cap, undefined), estimated ? 0.95 : 1.0) << "capsule cap" << how;
      }
    }
}

TEST(CurvatureLineConfidence, InvariantUnderRigidMotionAndScaling)
{
  const Reference_mesh ref = make_reference_mesh("capsule", 2000);
  Field_mesh m(ref);
  const std::vector<double> before = confidence_of(m);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const double scale = 3.7;
  for(vertex_descriptor v : m.mesh.vertices())
  {
    m.mesh.point(v) = to_cgal_point(scale * (R * m.point(v)) + Vec3(5, -2, 1));
    m.kmax[v] /= scale;
    m.kmin[v] /= scale;
    m.dmax[v] = to_cgal(R * to_eigen(m.dmax[v]));
  }
  const std::vector<double> after = confidence_of(m);
  for(std::size_t v = 0; v < before.size(); ++v) EXPECT_NEAR(after[v], before[v], 1e-6) << v;
}

TEST(CurvatureLineField, ContinuesTheWallsParallelsIntoTheCapsulesCap)
{
  // The curvature lines of the cylinder wall are its parallels and rulings; on the
  // hemispherical cap they are not defined. The field continued over the cap from the
  // parallels turns once around the pole: two lemons (+pi cones) near it.
  for(double noise : {0.0, 0.01})
  {
    const Reference_mesh ref = make_reference_mesh("capsule", 3000, noise);
    Field_mesh m(ref);
    estimate_curvature(m);
    auto line_dmax = m.mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:line_dmax").first;
    auto confidence = m.mesh.add_property_map<vertex_descriptor, double>("v:field_confidence").first;
    const QL::Curvature_line_smoothing_report field =
      QL::continue_curvature_line_field(m.mesh, m.kmax, m.kmin, m.dmax, line_dmax, confidence);
    EXPECT_GT(field.confidence.undefined_vertices, 0u);
    QL::compute_curvature_line_angles(m.mesh, line_dmax, m.alpha);
    const int required = required_cone_curvature(m);
    EXPECT_EQ(required, 2) << "noise " << noise;
    const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, required);
    ASSERT_EQ(cones.cones.size(), 2u) << "noise " << noise;
    for(const auto& cone : cones.cones)
    {
      EXPECT_EQ(cone.curvature_over_pi, 1);
      EXPECT_LE((m.point(cone.vertex) - Vec3(0, 0, 1)).norm(), 0.25) << "noise " << noise << ": the pole";
    }
    // Where the directions are defined, the field is the estimate's.
    for(vertex_descriptor v : m.mesh.vertices())
      if(confidence[v] >= 1) EXPECT_EQ(line_dmax[v], m.dmax[v]);
  }
}

TEST(CurvatureLineField, SphereCapHasNoSingularity)
{
  // Umbilic everywhere: a smooth line field of the disk without singularity, whose boundary
  // angles need no cone, with exact curvatures (no anisotropy), estimated ones, and estimated
  // ones under 1% noise.
  for(int variant = 0; variant < 3; ++variant)
  {
    const Reference_mesh ref = make_reference_mesh("sphere-cap", 3000, variant == 2 ? 0.01 : 0.0);
    Field_mesh m(ref);
    if(variant > 0) estimate_curvature(m);
    auto line_dmax = m.mesh.add_property_map<vertex_descriptor, Kernel::Vector_3>("v:line_dmax").first;
    auto confidence = m.mesh.add_property_map<vertex_descriptor, double>("v:field_confidence").first;
    QL::continue_curvature_line_field(m.mesh, m.kmax, m.kmin, m.dmax, line_dmax, confidence);
    QL::compute_curvature_line_angles(m.mesh, line_dmax, m.alpha);
    EXPECT_EQ(required_cone_curvature(m), 0) << "variant " << variant;
    const auto cones = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha, 0);
    EXPECT_TRUE(cones.cones.empty()) << "variant " << variant;
    EXPECT_TRUE(cones.field.singularities.empty()) << "variant " << variant;
  }
}

TEST(CurvatureLineCones, SameConesAfterReindexing)
{
  for(const std::string name : {"roof", "ellipsoid"})
  {
    const Reference_mesh ref = make_reference_mesh(name, 2000);
    Reference_mesh shuffled = ref;
    std::vector<int> order(ref.points.size());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(3);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<int> inverse(order.size());
    for(std::size_t i = 0; i < order.size(); ++i)
    {
      shuffled.points[i] = ref.points[order[i]];
      shuffled.frames[i] = ref.frames[order[i]];
      shuffled.parameters[i] = ref.parameters[order[i]];
      inverse[order[i]] = int(i);
    }
    for(auto& t : shuffled.triangles)
    {
      for(int& v : t) v = inverse[v];
      std::rotate(t.begin(), t.begin() + (&t - &shuffled.triangles[0]) % 3, t.end());
    }
    std::shuffle(shuffled.triangles.begin(), shuffled.triangles.end(), rng);
    Field_mesh a(ref), b(shuffled);
    // Some noise, the same per original vertex, so that the smoothing and cancellation work.
    add_tensor_noise(a, ref, 0.1, 9);
    for(vertex_descriptor v : b.mesh.vertices())
    {
      const vertex_descriptor w(order[v.idx()]);
      put(b.dmax, v, a.dmax[w]);
      put(b.kmax, v, a.kmax[w]);
      put(b.kmin, v, a.kmin[w]);
    }
    a.update_alpha();
    b.update_alpha();
    const auto ca = QL::detect_curvature_line_cones(a.mesh, a.kmax, a.kmin, a.dmax, a.alpha, required_cone_curvature(a));
    const auto cb = QL::detect_curvature_line_cones(b.mesh, b.kmax, b.kmin, b.dmax, b.alpha, required_cone_curvature(b));
    ASSERT_EQ(ca.cones.size(), cb.cones.size()) << name;
    std::map<int, int> from_a, from_b;
    for(const auto& c : ca.cones) from_a[int(c.vertex.idx())] = c.curvature_over_pi;
    for(const auto& c : cb.cones) from_b[order[c.vertex.idx()]] = c.curvature_over_pi;
    EXPECT_EQ(from_a, from_b) << name;
    EXPECT_EQ(ca.field.singularities.size(), cb.field.singularities.size()) << name;
  }
}

// ---------------------------------------------------------------------------------------
// The seamless integer-grid layout.
// ---------------------------------------------------------------------------------------

namespace {

using Halfedge_uv = Mesh::Property_map<Mesh::Halfedge_index, Kernel::Point_2>;

template <class HalfedgeUvMap>
Vec2 corner(const HalfedgeUvMap& uv, Mesh::Halfedge_index h)
{
  const Kernel::Point_2 p = get(uv, h);
  return {p.x(), p.y()};
}

/// Checks, from the corner coordinates alone, that across every cut edge the two sides
/// differ by a rotation by a multiple of pi/2 and an integer translation; returns the largest
/// deviation and the quarter turns seen.
template <class HalfedgeUvMap, class EdgeSeamMap>
double largest_transition_defect(const Mesh& mesh, const HalfedgeUvMap& uv, const EdgeSeamMap& seam,
                                 std::set<int>* turns = nullptr)
{
  double worst = 0;
  for(edge_descriptor e : mesh.edges())
  {
    if(!get(seam, e) || mesh.is_border(e)) continue;
    const auto h = mesh.halfedge(e), o = mesh.opposite(h);
    // Side 1: face(h) with corners prev(h) (source) and h (target); side 2: o and prev(o).
    const Vec2 a1 = corner(uv, mesh.prev(h)), b1 = corner(uv, h), a2 = corner(uv, o), b2 = corner(uv, mesh.prev(o));
    double best = 1e300;
    int best_k = 0;
    for(int k = 0; k < 4; ++k)
    {
      const Eigen::Rotation2Dd R(k * pi / 2);
      const Vec2 ta = a2 - R * a1, tb = b2 - R * b1;
      const Vec2 t = (0.5 * (ta + tb)).array().round().matrix();
      const double d = std::max((ta - t).norm(), (tb - t).norm());
      if(d < best)
      {
        best = d;
        best_k = k;
      }
    }
    if(turns) turns->insert(best_k);
    worst = std::max(worst, best);
  }
  return worst;
}

struct Layout_result
{
  std::vector<QL::Cone<vertex_descriptor>> cones;
  QL::Parameterization_report parameterization;
  QL::Modulus_statistics modulus_before, modulus_after;
  QL::Seamless_layout_report seamless;
};

/// Cones from the exact field (the positive ones at vertices inserted at their umbilics, as
/// qiso places them, unless `at_vertices`), the layout with them, and its seamless correction.
Layout_result seamless_layout(Field_mesh& m, Halfedge_uv& uv, Mesh::Property_map<edge_descriptor, bool>& seam,
                              double spacing, bool at_vertices = false,
                              const std::function<void()>& before_correction = {})
{
  Layout_result r;
  std::vector<double> theta(m.mesh.number_of_vertices());
  const auto boundary = QL::compute_boundary_angles(m.mesh, m.alpha, CGAL::make_property_map(theta));
  const auto found = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha,
                                                     boundary.required_cone_curvature_over_pi);
  r.cones = found.cones;
  if(!at_vertices)
  {
    const auto placed = QL::place_cones_at_umbilics(m.mesh, r.cones, found.umbilics);
    QL::interpolate_principal_curvatures(placed.inserted, m.kmax, m.kmin, m.dmax, m.dmin);
    m.update_alpha();
  }
  auto log_scale = m.mesh.add_property_map<vertex_descriptor, double>("v:log_scale", 0).first;
  QL::Parameterization_options options;
  options.spacing_in_mean_edge_lengths = spacing;
  QL::Quasiisothermic_parameterization<Mesh> parameterization(options);
  r.parameterization = parameterization.parameterize(m.mesh, m.alpha, r.cones, uv, log_scale, seam);
  r.modulus_before = QL::compute_modulus(m.mesh, m.alpha, uv);
  if(before_correction) before_correction();
  r.seamless = QL::make_seamless(m.mesh, uv, seam, r.cones);
  r.modulus_after = QL::compute_modulus(m.mesh, m.alpha, uv);
  return r;
}

} // namespace

TEST(SeamlessLayout, TransitionsConesAndBoundaryOnTheReferenceSurfaces)
{
  // Mean modulus targets against the exact directions (the layout is fed exact directions).
  // The +pi cones are at vertices inserted at their umbilics: on this ellipsoid the interior
  // vertex nearest to one umbilic is 0.64 mean edge lengths away, and a cone there leaves an
  // error that decays only like 1/r (mean modulus 0.0126 with the cones at the nearest
  // vertices; see ConePlacement below).
  const std::map<std::string, double> mean_modulus_target = {
    {"paraboloid", 0.02}, {"ellipsoid", 0.01}, {"roof", 0.15}, {"enneper", 0.002}};
  for(const auto& [name, target] : mean_modulus_target)
  {
    const Reference_mesh ref = make_reference_mesh(name, 3000);
    Field_mesh m(ref);
    auto uv = m.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
    auto seam = m.mesh.add_property_map<edge_descriptor, bool>("e:seam", false).first;
    const Layout_result r = seamless_layout(m, uv, seam, 0);
    const QL::Seamless_layout_report& s = r.seamless;
    std::cout << name << ": " << r.cones.size() << " cones, " << s.seam_edges << " cut edges, " << s.transitions
              << " transitions; seam defect " << s.max_seam_defect_before << " -> " << s.max_seam_defect
              << "; mean modulus " << r.modulus_before.mean << " -> " << r.modulus_after.mean << " (max "
              << r.modulus_before.max << " -> " << r.modulus_after.max << "); Beltrami mean "
              << s.mean_conformal_distortion << " max " << s.max_conformal_distortion << "; max rotation "
              << s.max_rotation << "; scale " << s.min_scale << ".." << s.max_scale << "; max displacement "
              << s.max_displacement << "; flips " << s.flipped_triangles_before << " -> " << s.flipped_triangles
              << '\n';

    // Seamless, checked from the corners: a rotation by k pi (never pi/2) and an integer
    // translation across every cut edge.
    std::set<int> turns;
    EXPECT_LE(largest_transition_defect(m.mesh, uv, seam, &turns), 1e-6) << name;
    for(int k : turns) EXPECT_EQ(k % 2, 0) << name << ": a curvature line layout turns by multiples of pi";
    EXPECT_LE(s.max_seam_defect, 1e-6) << name;
    if(!r.cones.empty())
    {
      EXPECT_GT(s.max_seam_defect_before, 1e-3) << name << ": the input was not seamless";
    }

    // Cones on half-integer points: +pi at an edge midpoint, -pi at a cell centre or vertex.
    for(const auto& cone : r.cones)
    {
      const Vec2 c2 = 2 * corner(uv, m.mesh.halfedge(cone.vertex));
      const Vec2 rounded = c2.array().round().matrix();
      EXPECT_LE((c2 - rounded).norm(), 2e-6) << name;
      const long parity = ((long(rounded.x()) + long(rounded.y())) % 2 + 2) % 2;
      EXPECT_EQ(parity, cone.curvature_over_pi > 0 ? 1 : 0) << name << " cone " << cone.vertex;
      for(auto h : CGAL::halfedges_around_target(m.mesh.halfedge(cone.vertex), m.mesh))
        if(!m.mesh.is_border(h))
        {
          EXPECT_LE((2 * corner(uv, h) - rounded).norm(), 2e-6) << "a leaf cone has one wedge";
        }
    }

    // Boundary edges still at their alpha.
    EXPECT_LE(r.modulus_after.boundary_max, 1e-8) << name;
    EXPECT_LE(s.max_boundary_direction_change, 1e-8) << name;
    EXPECT_TRUE(s.boundary_directions_exact) << name;

    // No flipped triangle; the modulus meets the target.
    EXPECT_EQ(s.flipped_triangles, 0u) << name;
    EXPECT_LE(r.modulus_after.mean, target) << name;
    if(r.cones.empty())
    {
      EXPECT_EQ(s.seam_edges, 0u);
      EXPECT_LE(s.max_displacement, 1e-9) << name << ": nothing to correct";
    }
  }
}

TEST(SeamlessLayout, TrianglesFoldedInTheInputComeOutUnfolded)
{
  // The conformal layout of a sliver can come out folded. Here interior vertices off the
  // cut and the cones are moved across the opposite side of one of their triangles, folding
  // it: the correction fits each folded triangle to its mirror image and untangles what the
  // unfolding rounds leave, so every triangle comes out positive, the layout still seamless.
  const Reference_mesh ref = make_reference_mesh("paraboloid", 3000);
  Field_mesh m(ref);
  auto uv = m.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto seam = m.mesh.add_property_map<edge_descriptor, bool>("e:seam", false).first;
  std::size_t folded = 0;
  auto fold_some_triangles = [&] {
    std::set<vertex_descriptor> near_cut_or_cone;
    for(edge_descriptor e : m.mesh.edges())
      if(get(seam, e))
        for(int i = 0; i < 2; ++i)
          for(vertex_descriptor w : CGAL::vertices_around_target(m.mesh.vertex(e, i), m.mesh)) near_cut_or_cone.insert(w);
    for(vertex_descriptor v : m.mesh.vertices())
    {
      if(folded == 5) break;
      if(m.mesh.is_border(v) || near_cut_or_cone.count(v) || v.idx() % 97 != 0) continue;
      const auto h = m.mesh.halfedge(v);
      if(m.mesh.is_border(h)) continue;
      // v to the mirror image of its position across the opposite side of face(h).
      const Vec2 a = corner(uv, m.mesh.next(h)), b = corner(uv, m.mesh.prev(h)), p = corner(uv, h);
      const Vec2 side = (b - a).normalized(), r = p - a;
      const Vec2 mirrored = a + 2 * r.dot(side) * side - r;
      for(auto g : CGAL::halfedges_around_target(h, m.mesh))
        if(!m.mesh.is_border(g)) put(uv, g, Kernel::Point_2(mirrored.x(), mirrored.y()));
      ++folded;
    }
  };
  const Layout_result r = seamless_layout(m, uv, seam, 0, false, fold_some_triangles);
  ASSERT_EQ(folded, 5u);
  ASSERT_FALSE(r.cones.empty());
  EXPECT_GE(r.seamless.flipped_triangles_before, folded);
  EXPECT_EQ(r.seamless.flipped_triangles, 0u);
  EXPECT_LE(r.seamless.max_seam_defect, 1e-6);
  EXPECT_LE(largest_transition_defect(m.mesh, uv, seam), 1e-6);
  for(auto f : m.mesh.faces())
  {
    const auto h = m.mesh.halfedge(f);
    const Vec2 p0 = corner(uv, h), p1 = corner(uv, m.mesh.next(h)), p2 = corner(uv, m.mesh.prev(h));
    const Vec2 e1 = p1 - p0, e2 = p2 - p0;
    EXPECT_GT(e1.x() * e2.y() - e1.y() * e2.x(), 0) << "face " << f;
  }
}

TEST(SeamlessLayout, StarKernelCentroidSeesEveryTriangle)
{
  // The untangling puts a vertex at the centroid of the kernel of its star: from there every
  // triangle of the star is positive. Random star-shaped polygons around the origin (so the
  // kernel is not empty), a regular one (the kernel is the polygon, its centroid the centre)
  // and a clockwise one (no kernel).
  using Side = std::array<Eigen::Vector2d, 2>;
  auto sides_of = [](const std::vector<Eigen::Vector2d>& polygon) {
    std::vector<Side> sides;
    for(std::size_t i = 0; i < polygon.size(); ++i) sides.push_back({{polygon[i], polygon[(i + 1) % polygon.size()]}});
    return sides;
  };
  std::vector<Eigen::Vector2d> regular;
  for(int i = 0; i < 6; ++i) regular.emplace_back(3 + std::cos(i * QL::internal::pi / 3), -2 + std::sin(i * QL::internal::pi / 3));
  Eigen::Vector2d c;
  ASSERT_TRUE(QL::internal::star_kernel_centroid(sides_of(regular), c));
  EXPECT_LE((c - Eigen::Vector2d(3, -2)).norm(), 1e-12);
  std::reverse(regular.begin(), regular.end());
  EXPECT_FALSE(QL::internal::star_kernel_centroid(sides_of(regular), c));

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> radius(0.05, 1.0), jitter(-0.2, 0.2);
  for(int trial = 0; trial < 200; ++trial)
  {
    const int n = 3 + trial % 10;
    std::vector<Eigen::Vector2d> polygon;
    for(int i = 0; i < n; ++i)
    {
      const double angle = (i + 0.5 + jitter(rng)) * 2 * QL::internal::pi / n, r = radius(rng);
      polygon.emplace_back(r * std::cos(angle), r * std::sin(angle));
    }
    const std::vector<Side> sides = sides_of(polygon);
    ASSERT_TRUE(QL::internal::star_kernel_centroid(sides, c)) << "trial " << trial;
    for(const Side& s : sides)
    {
      const Eigen::Vector2d a = s[0] - c, b = s[1] - c;
      EXPECT_GT(a.x() * b.y() - a.y() * b.x(), 0) << "trial " << trial;
    }
  }
}

TEST(SeamlessLayout, ConeOnTheFirstVertex)
{
  // The paraboloid with its vertices renumbered so that the vertex nearest to an umbilic,
  // where a cone goes, is vertex 0. The gauge of the correction (one wedge held in place)
  // must not be that cone's: it could then reach its half-integer point only by the
  // translation of the whole layout, which the other cone needs as well, and the grid
  // would stay discontinuous across the cut.
  Reference_mesh ref = make_reference_mesh("paraboloid", 3000);
  ASSERT_FALSE(ref.umbilics.empty());
  std::size_t nearest = 0;
  for(std::size_t i = 0; i < ref.parameters.size(); ++i)
    if((ref.parameters[i] - ref.umbilics[0].st).norm() < (ref.parameters[nearest] - ref.umbilics[0].st).norm())
      nearest = i;
  std::swap(ref.points[0], ref.points[nearest]);
  std::swap(ref.parameters[0], ref.parameters[nearest]);
  std::swap(ref.frames[0], ref.frames[nearest]);
  for(auto& t : ref.triangles)
    for(int& v : t) v = v == 0 ? int(nearest) : v == int(nearest) ? 0 : v;
  Field_mesh m(ref);
  auto uv = m.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto seam = m.mesh.add_property_map<edge_descriptor, bool>("e:seam", false).first;
  const Layout_result r = seamless_layout(m, uv, seam, 0, true);
  ASSERT_EQ(r.cones.size(), 2u);
  ASSERT_TRUE(r.cones[0].vertex == vertex_descriptor(0) || r.cones[1].vertex == vertex_descriptor(0))
    << "the test needs a cone on vertex 0";
  EXPECT_LE(r.seamless.max_seam_defect, 1e-6);
  EXPECT_LE(largest_transition_defect(m.mesh, uv, seam), 1e-6);
  EXPECT_LE(r.seamless.max_cone_offset, 1e-6);
}

TEST(ConePlacement, InsertedVerticesLieOnTheSurfaceAtTheExactUmbilics)
{
  for(const std::string name : {"paraboloid", "ellipsoid", "roof"})
  {
    const Reference_mesh ref = make_reference_mesh(name, 3000);
    Field_mesh m(ref);
    std::vector<double> theta(m.mesh.number_of_vertices());
    const auto boundary = QL::compute_boundary_angles(m.mesh, m.alpha, CGAL::make_property_map(theta));
    const auto found = QL::detect_curvature_line_cones(m.mesh, m.kmax, m.kmin, m.dmax, m.alpha,
                                                       boundary.required_cone_curvature_over_pi);
    auto area = [](const Mesh& mesh) {
      double a = 0;
      for(auto f : mesh.faces())
      {
        const auto h = mesh.halfedge(f);
        a += std::sqrt(CGAL::squared_area(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                          mesh.point(mesh.target(mesh.next(h)))));
      }
      return a;
    };
    const double area_before = area(m.mesh);
    const std::size_t vertices_before = m.mesh.number_of_vertices();
    auto nearest_umbilic = [&](const Vec3& p) {
      double d = 1e300;
      for(const Umbilic& u : ref.umbilics) d = std::min(d, (p - u.position).norm());
      return d / ref.mean_edge_length();
    };
    std::vector<double> before;
    for(const auto& c : found.cones)
      if(c.curvature_over_pi > 0) before.push_back(nearest_umbilic(m.point(c.vertex)));
    std::vector<QL::Cone<vertex_descriptor>> cones = found.cones;
    const auto placed = QL::place_cones_at_umbilics(m.mesh, cones, found.umbilics);

    // Valid triangles, the same surface: every new vertex on its triangle, the area unchanged.
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m.mesh)) << name;
    EXPECT_TRUE(CGAL::is_triangle_mesh(m.mesh)) << name;
    EXPECT_EQ(m.mesh.number_of_vertices(), vertices_before + placed.inserted.size()) << name;
    EXPECT_NEAR(area(m.mesh), area_before, 1e-12 * area_before) << name;
    for(const auto& i : placed.inserted)
    {
      EXPECT_GE(std::size_t(i.vertex), vertices_before) << name << ": new vertices come last";
      double sum = 0;
      Vec3 p = Vec3::Zero();
      for(int k = 0; k < 3; ++k)
      {
        EXPECT_GE(i.weights[std::size_t(k)], 0.0);
        sum += i.weights[std::size_t(k)];
        p += i.weights[std::size_t(k)] * m.point(i.corners[std::size_t(k)]);
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
      EXPECT_LE((p - m.point(i.vertex)).norm(), 1e-12 * ref.bbox_diagonal()) << name;
    }
    // The +pi cones now sit at their umbilics (up to the error of the located zero), much
    // nearer than the vertices they were at; the -pi cones stay.
    std::vector<double> after;
    for(const auto& c : cones)
      if(c.curvature_over_pi > 0) after.push_back(nearest_umbilic(m.point(c.vertex)));
    ASSERT_EQ(after.size(), before.size());
    EXPECT_EQ(placed.inserted.size() + placed.moved_to_corner + placed.already_at_corner, after.size()) << name;
    for(std::size_t k = 0; k < after.size(); ++k)
    {
      std::cout << name << ": +pi cone " << k << " at " << before[k] << " -> " << after[k]
                << " mean edge lengths from its umbilic\n";
      EXPECT_LE(after[k], 0.15) << name;
      EXPECT_LE(after[k], before[k]) << name;
    }
    for(const auto& c : cones)
      if(c.curvature_over_pi < 0) EXPECT_LT(std::size_t(c.vertex), vertices_before) << name;
  }

  // The layout's mean modulus on the ellipsoid, against the exact directions, both ways.
  double mean[2];
  for(int at_vertices = 0; at_vertices < 2; ++at_vertices)
  {
    const Reference_mesh ref = make_reference_mesh("ellipsoid", 3000);
    Field_mesh m(ref);
    auto uv = m.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
    auto seam = m.mesh.add_property_map<edge_descriptor, bool>("e:seam", false).first;
    mean[at_vertices] = seamless_layout(m, uv, seam, 0, at_vertices == 1).modulus_after.mean;
  }
  std::cout << "ellipsoid: mean modulus " << mean[1] << " with the cones at the nearest vertices, " << mean[0]
            << " at vertices inserted at the umbilics\n";
  EXPECT_LT(mean[0], 0.5 * mean[1]);
}

TEST(SeamlessLayout, AlreadySeamlessLayoutsStayAndMismatchedCutsAreRefused)
{
  const Reference_mesh ref = make_reference_mesh("roof", 1500);
  Field_mesh m(ref);
  auto uv = m.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto seam = m.mesh.add_property_map<edge_descriptor, bool>("e:seam", false).first;
  const Layout_result r = seamless_layout(m, uv, seam, 0);
  ASSERT_EQ(r.cones.size(), 4u);
  ASSERT_LE(r.seamless.max_seam_defect, 1e-6);
  // A second correction has nothing left to do.
  std::vector<Kernel::Point_2> before;
  for(auto h : m.mesh.halfedges()) before.push_back(uv[h]);
  const QL::Seamless_layout_report again = QL::make_seamless(m.mesh, uv, seam, r.cones);
  EXPECT_LE(again.max_seam_defect_before, 1e-6);
  EXPECT_LE(again.max_displacement, 1e-6);
  EXPECT_LE(largest_transition_defect(m.mesh, uv, seam), 1e-6);
  // A cut edge the coordinates do not know of, or one missing, is refused with no change.
  edge_descriptor inner = *m.mesh.edges().begin();
  for(edge_descriptor e : m.mesh.edges())
    if(!seam[e] && !m.mesh.is_border(e) && !m.mesh.is_border(m.mesh.source(m.mesh.halfedge(e))) &&
       !m.mesh.is_border(m.mesh.target(m.mesh.halfedge(e))))
    {
      inner = e;
      break;
    }
  std::vector<Kernel::Point_2> kept;
  for(auto h : m.mesh.halfedges()) kept.push_back(uv[h]);
  edge_descriptor cut_edge = inner;
  for(edge_descriptor e : m.mesh.edges())
    if(seam[e]) cut_edge = e;
  seam[cut_edge] = false;
  EXPECT_THROW(QL::make_seamless(m.mesh, uv, seam, r.cones), std::invalid_argument);
  seam[cut_edge] = true;
  std::size_t i = 0;
  for(auto h : m.mesh.halfedges()) EXPECT_EQ(uv[h], kept[i++]);
}

TEST(SeamlessLayout, PipelineLayoutStage)
{
  // What the pipeline's layout stage does on the paraboloid (two lemons): two cones with the
  // total the boundary angles ask for, a seamless layout, and log scale factors that
  // describe it.
  const Reference_mesh ref = make_reference_mesh("paraboloid", 2000);
  Mesh mesh;
  copy_to_polygon_mesh(ref, mesh);
  QL::Quasiisothermic_layout_options options;
  options.last_stage = QL::Pipeline_stage::layout;
  QL::Quasiisothermic_mesh_layout<Mesh> layout(mesh);
  const auto& report = layout.compute(options);
  ASSERT_TRUE(report.cone_detection);
  const auto& detection = *report.cone_detection;
  ASSERT_EQ(report.cones.size(), 2u);
  EXPECT_EQ(detection.detection.required_curvature_over_pi, 2);
  EXPECT_EQ(QL::total_curvature_over_pi(report.cones), 2);
  EXPECT_LE(std::abs(detection.gauss_bonnet_residual), 1e-9);
  // Every located cone is counted once.
  const auto& placed = detection.placement;
  EXPECT_EQ(placed.inserted.size() + placed.moved_to_corner + placed.already_at_corner + placed.kept, 2u);

  ASSERT_TRUE(report.seamless);
  const QL::Seamless_layout_report& s = *report.seamless;
  EXPECT_LE(s.max_seam_defect, 1e-6);
  EXPECT_GT(s.max_seam_defect_before, 1e-3);
  EXPECT_EQ(s.flipped_triangles, 0u);
  EXPECT_LE(s.max_boundary_direction_change, 1e-8);
  EXPECT_LE(report.log_scale_refit_rms, 0.01);
  const auto uv = layout.uv();
  const auto seam = layout.seams();
  EXPECT_LE(largest_transition_defect(mesh, uv, seam), 1e-6);
  // The refitted log scale describes the corrected layout: |uv edge| = exp((u_i+u_j)/2) l_ij.
  const auto log_scale = layout.log_scale();
  double worst = 0;
  for(edge_descriptor e : mesh.edges())
  {
    auto h = mesh.halfedge(e);
    if(mesh.is_border(h)) h = mesh.opposite(h);
    const double flat = (corner(uv, h) - corner(uv, mesh.prev(h))).norm();
    const double surface = std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
    worst = std::max(worst, std::abs(std::log(flat / surface) -
                                     0.5 * (get(log_scale, mesh.source(h)) + get(log_scale, mesh.target(h)))));
  }
  EXPECT_LE(worst, 0.02);
  std::cout << "log scale: largest edge misfit " << worst << ", rms " << report.log_scale_refit_rms << '\n';
}

TEST(SeamlessLayout, ConeOnAnotherConesCutAndGreedyRounding)
{
  // Two +pi cones on the paraboloid where the second lies on the cut of the first: the cut
  // graph then has a chain that ends at a cone and one that passes one.
  const Reference_mesh ref = make_reference_mesh("paraboloid", 1500);
  Field_mesh m(ref);
  const QL::Cone<vertex_descriptor> first{vertex_descriptor(0), 1};
  vertex_descriptor inner = first.vertex;
  double deepest = -1;
  std::vector<int> boundary;
  for(vertex_descriptor v : m.mesh.vertices())
    if(m.mesh.is_border(v)) boundary.push_back(int(v.idx()));
  for(vertex_descriptor v : m.mesh.vertices())
  {
    double d = 1e300;
    for(int b : boundary) d = std::min(d, (m.point(v) - ref.points[b]).norm());
    if(d > deepest)
    {
      deepest = d;
      inner = v;
    }
  }
  auto probe = m.mesh.add_property_map<edge_descriptor, bool>("e:probe", false).first;
  QL::compute_cut_graph(m.mesh, std::vector<QL::Cone<vertex_descriptor>>{{inner, 1}}, probe);
  // A vertex of that path, a few edges down.
  std::vector<vertex_descriptor> path{inner};
  for(bool extended = true; extended;)
  {
    extended = false;
    for(auto h : CGAL::halfedges_around_source(path.back(), m.mesh))
      if(probe[m.mesh.edge(h)] && (path.size() < 2 || m.mesh.target(h) != path[path.size() - 2]))
      {
        path.push_back(m.mesh.target(h));
        extended = true;
        break;
      }
  }
  ASSERT_GT(path.size(), 6u);
  const std::vector<QL::Cone<vertex_descriptor>> cones{{inner, 1}, {path[4], 1}};

  auto uv = m.mesh.add_property_map<Mesh::Halfedge_index, Kernel::Point_2>("h:uv").first;
  auto seam = m.mesh.add_property_map<edge_descriptor, bool>("e:seam", false).first;
  auto log_scale = m.mesh.add_property_map<vertex_descriptor, double>("v:log_scale", 0).first;
  QL::Quasiisothermic_parameterization<Mesh>().parameterize(m.mesh, m.alpha, cones, uv, log_scale, seam);
  std::vector<Kernel::Point_2> input;
  for(auto h : m.mesh.halfedges()) input.push_back(uv[h]);
  for(std::size_t combinations : {std::size_t(4096), std::size_t(0)})
  {
    std::size_t i = 0;
    for(auto h : m.mesh.halfedges()) uv[h] = input[i++];
    QL::Seamless_layout_parameters parameters;
    parameters.max_rounding_combinations = combinations; // 0: greedy
    const QL::Seamless_layout_report s = QL::make_seamless(m.mesh, uv, seam, cones, parameters);
    EXPECT_EQ(s.transitions, 2u);
    EXPECT_LE(s.max_seam_defect, 1e-6);
    EXPECT_LE(largest_transition_defect(m.mesh, uv, seam), 1e-6);
    EXPECT_LE(s.max_cone_offset, 1e-6);
    EXPECT_EQ(s.flipped_triangles, 0u);
    EXPECT_LE(s.max_boundary_direction_change, 1e-8);
    for(const auto& cone : cones)
      for(auto h : CGAL::halfedges_around_target(m.mesh.halfedge(cone.vertex), m.mesh))
      {
        if(m.mesh.is_border(h)) continue;
        const Vec2 c2 = 2 * corner(uv, h), rounded = c2.array().round().matrix();
        EXPECT_LE((c2 - rounded).norm(), 2e-6);
        EXPECT_EQ(((long(rounded.x()) + long(rounded.y())) % 2 + 2) % 2, 1) << "a +pi cone at an edge midpoint";
      }
  }
}
