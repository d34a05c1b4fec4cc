// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The whole pipeline as library calls (curvature -> boundary angles and cones -> conformal
// layout -> seamless correction -> quad mesh -> S-isothermic optimisation), written once
// against boost::graph_traits and property maps and instantiated on:
// - CGAL::Surface_mesh with the Exact_predicates_inexact_constructions_kernel (the reference),
// - CGAL::Surface_mesh with CGAL::Simple_cartesian<double>,
// - CGAL::Polyhedron_3 (with ids) through CGAL's graph traits, with dynamic property maps,
// - OpenMesh's PolyMesh_ArrayKernelT through CGAL's graph traits (when OpenMesh is found),
// - a Surface_mesh whose internal points are wrong, the right ones coming from a
//   user-supplied vertex point map over a std::vector.
// Every instantiation must give the reference's results: the same curvatures, the same
// cones, the same texture coordinates up to round-off, the same quad mesh, and the same
// S-isothermic mesh (OpenMesh, which orders the halfedges around a vertex differently, to
// the accuracy of the estimates; see its test).
//
// The input is the bundled paraboloid z = 2x^2 + y^2 (two lemons: two +pi cones), built
// from one polygon soup for every mesh type so that all see the elements in one order.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Polyhedron_items_with_id_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/boost/graph/properties_Polyhedron_3.h>

#ifdef QISO_TEST_WITH_OPENMESH
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <CGAL/boost/graph/graph_traits_PolyMesh_ArrayKernelT.h>
#include <CGAL/boost/graph/properties_PolyMesh_ArrayKernelT.h>
#endif

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/property_map.h>

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/detect_curvature_line_cones.h>
#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>
#include <CGAL/Quasiisothermic_layout/modulus.h>
#include <CGAL/Quasiisothermic_layout/optimize_s_isothermic.h>
#include <CGAL/Quasiisothermic_layout/principal_curvatures.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>
#include <CGAL/Quasiisothermic_layout/split_boundary_slivers.h>

#include <boost/property_map/property_map.hpp>
#include <boost/property_map/vector_property_map.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

namespace QL = CGAL::Quasiisothermic_layout;
namespace PMP = CGAL::Polygon_mesh_processing;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Cartesian = CGAL::Simple_cartesian<double>;

struct Soup
{
  std::vector<Epick::Point_3> points;
  std::vector<std::vector<std::size_t>> faces;
};

const Soup& paraboloid()
{
  static const Soup soup = [] {
    Soup s;
    const std::string path = std::string(QISO_SOURCE_DIR) + "/examples/Quasiisothermic_layout/data/paraboloid.off";
    if(!CGAL::IO::read_polygon_soup(path, s.points, s.faces) || s.faces.empty())
      throw std::runtime_error("cannot read " + path);
    return s;
  }();
  return soup;
}

/// A mesh of type `Mesh` with point type `Point`, built from the soup.
template <class Mesh, class Point>
void build(Mesh& mesh, const Soup& soup)
{
  std::vector<Point> points;
  for(const auto& p : soup.points) points.emplace_back(p.x(), p.y(), p.z());
  PMP::polygon_soup_to_polygon_mesh(points, soup.faces, mesh);
}

/// What every stage produced, indexed by the position of the elements in the soup.
struct Result
{
  std::vector<double> kmax, kmin;
  std::vector<std::array<double, 3>> dmax;
  std::vector<double> alpha;                               // per edge, by (min, max) vertex pair
  std::vector<std::pair<std::size_t, int>> cones;          // vertex index, curvature / pi
  std::vector<std::map<std::size_t, std::array<double, 2>>> uv; // per face: vertex index -> uv
  double modulus_mean = 0;
  std::map<std::size_t, std::size_t> faces_by_sides;
  std::size_t quad_vertices = 0, quad_edges = 0, quad_faces = 0;
  std::vector<std::array<double, 3>> quad_points;          // before the optimisation
  std::vector<std::array<double, 3>> s_isothermic_points;  // after
  int iterations = 0;
  double planarity = 0, incircle = 0, touch = 0;
};

/// The whole pipeline on `tm` (with the vertex point map of `np`), the quad mesh in a
/// `QuadMesh`.
template <class QuadMesh, class TriangleMesh, class NamedParameters = CGAL::parameters::Default_named_parameters>
Result run_pipeline(TriangleMesh& tm, const NamedParameters& np = CGAL::parameters::default_values())
{
  using GT = typename CGAL::GetGeomTraits<TriangleMesh, NamedParameters>::type;
  using Vector_3 = typename GT::Vector_3;
  using Point_2 = typename GT::Point_2;
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  const auto vim = CGAL::get_initialized_vertex_index_map(tm);
  const auto fim = CGAL::get_initialized_face_index_map(tm);
  Result r;

  // Curvature.
  auto kmax = get(CGAL::dynamic_vertex_property_t<double>(), tm);
  auto kmin = get(CGAL::dynamic_vertex_property_t<double>(), tm);
  auto dmax = get(CGAL::dynamic_vertex_property_t<Vector_3>(), tm);
  auto dmin = get(CGAL::dynamic_vertex_property_t<Vector_3>(), tm);
  QL::estimate_principal_curvatures(tm, kmax, kmin, dmax, dmin, QL::Principal_curvature_options(), np);
  auto alpha = get(CGAL::dynamic_edge_property_t<double>(), tm);
  QL::compute_curvature_line_angles(tm, dmax, alpha, np);
  r.kmax.resize(num_vertices(tm));
  r.kmin.resize(num_vertices(tm));
  r.dmax.resize(num_vertices(tm));
  for(vertex_descriptor v : vertices(tm))
  {
    const std::size_t i = get(vim, v);
    r.kmax[i] = get(kmax, v);
    r.kmin[i] = get(kmin, v);
    const Vector_3 d = get(dmax, v);
    r.dmax[i] = {CGAL::to_double(d.x()), CGAL::to_double(d.y()), CGAL::to_double(d.z())};
  }
  std::map<std::pair<std::size_t, std::size_t>, double> alpha_of_edge;
  for(auto e : edges(tm))
  {
    const std::size_t a = get(vim, source(e, tm)), b = get(vim, target(e, tm));
    alpha_of_edge[{std::min(a, b), std::max(a, b)}] = get(alpha, e);
  }
  for(const auto& kv : alpha_of_edge) r.alpha.push_back(kv.second);

  // Boundary angles, cones, layout, seamless correction.
  auto theta = get(CGAL::dynamic_vertex_property_t<double>(), tm);
  const QL::Boundary_angles_summary boundary = QL::compute_boundary_angles(tm, alpha, theta, np);
  const auto found =
    QL::detect_curvature_line_cones(tm, kmax, kmin, dmax, alpha, boundary.required_cone_curvature_over_pi, {}, np);
  for(const auto& c : found.cones) r.cones.emplace_back(get(vim, c.vertex), c.curvature_over_pi);
  std::sort(r.cones.begin(), r.cones.end());

  auto uv = get(CGAL::dynamic_halfedge_property_t<Point_2>(), tm);
  auto log_scale = get(CGAL::dynamic_vertex_property_t<double>(), tm);
  // The seams in a map over the edge indices: CGAL 5.5's dynamic bool properties do not
  // work on OpenMesh (its bool properties have no bool& to hand out).
  const auto eim = CGAL::get_initialized_edge_index_map(tm);
  boost::vector_property_map<bool, std::remove_const_t<decltype(eim)>> seam(num_edges(tm), eim);
  QL::Parameterization_options options;
  options.cells = 400;
  QL::Quasiisothermic_parameterization<TriangleMesh> parameterization(options);
  parameterization.parameterize(tm, alpha, found.cones, uv, log_scale, seam, np);
  QL::make_seamless(tm, uv, seam, found.cones);
  r.modulus_mean = QL::compute_modulus(tm, alpha, uv).mean;
  r.uv.resize(num_faces(tm));
  for(auto f : faces(tm))
    for(auto h : CGAL::halfedges_around_face(halfedge(f, tm), tm))
    {
      const Point_2 p = get(uv, h);
      r.uv[get(fim, f)][get(vim, target(h, tm))] = {CGAL::to_double(p.x()), CGAL::to_double(p.y())};
    }

  // The quad mesh.
  QuadMesh quads;
  const auto extraction = QL::extract_quad_mesh(tm, uv, log_scale, quads, QL::Quad_extraction_options(), np);
  r.faces_by_sides = extraction.faces_by_sides;
  r.quad_vertices = num_vertices(quads);
  r.quad_edges = num_edges(quads);
  r.quad_faces = num_faces(quads);
  const auto qpm = get(CGAL::vertex_point, quads);
  for(auto v : vertices(quads))
  {
    const auto& p = get(qpm, v);
    r.quad_points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
  }

  // S-isothermic optimisation against the input surface.
  const QL::S_isothermic_report report =
    QL::optimize_s_isothermic(quads, tm, QL::S_isothermic_options(), CGAL::parameters::default_values(), np);
  for(auto v : vertices(quads))
  {
    const auto& p = get(qpm, v);
    r.s_isothermic_points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
  }
  r.iterations = report.optimization.iterations;
  r.planarity = report.after.planarity.max;
  r.incircle = report.after.incircle.max;
  r.touch = report.after.touch.max;
  return r;
}

/// Largest difference between two arrays of points.
template <std::size_t N>
double max_difference(const std::vector<std::array<double, N>>& a, const std::vector<std::array<double, N>>& b)
{
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for(std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    for(std::size_t k = 0; k < N; ++k) d = std::max(d, std::abs(a[i][k] - b[i][k]));
  return d;
}

/// How closely two instantiations must agree.
struct Tolerances
{
  double curvature = 1e-9;  ///< principal curvatures, and 1 - |cos| of the directions
  double alpha = 1e-9;      ///< edge angles (radians)
  double uv = 1e-9;         ///< texture coordinates, relative to the layout's extent
  /// Whether the layout may differ by an integer translation per face, which the grid,
  /// the quad mesh and the modulus do not see (the seamless rounding's free choice).
  bool uv_up_to_integer_translation = false;
  double modulus = 1e-9;    ///< the mean modulus (radians)
  double points = 1e-9;     ///< quad mesh and S-isothermic vertices
  bool same_iterations = true;
};

/// The largest S-isothermic residual (relative to the local edge length) the reference
/// run reaches on this grid of 400 cells: it stops at its iteration limit there.
constexpr double s_isothermic_residual = 1e-6;

/// The results of two instantiations agree: exactly where the computation is the same
/// sequence of floating-point operations, to round-off where the arithmetic may differ.
void expect_same_results(const Result& a, const Result& b, const Tolerances& tolerance = Tolerances())
{
  ASSERT_EQ(a.kmax.size(), b.kmax.size());
  double curvature = 0, direction = 0;
  for(std::size_t i = 0; i < a.kmax.size(); ++i)
  {
    curvature = std::max({curvature, std::abs(a.kmax[i] - b.kmax[i]), std::abs(a.kmin[i] - b.kmin[i])});
    const double dot = a.dmax[i][0] * b.dmax[i][0] + a.dmax[i][1] * b.dmax[i][1] + a.dmax[i][2] * b.dmax[i][2];
    direction = std::max(direction, 1 - std::abs(dot)); // a line: the sign does not matter
  }
  EXPECT_LE(curvature, tolerance.curvature) << "principal curvatures differ";
  EXPECT_LE(direction, tolerance.curvature) << "principal directions differ";
  ASSERT_EQ(a.alpha.size(), b.alpha.size());
  double alpha = 0;
  for(std::size_t i = 0; i < a.alpha.size(); ++i)
    alpha = std::max(alpha, QL::internal::line_angle_distance(a.alpha[i], b.alpha[i]));
  EXPECT_LE(alpha, tolerance.alpha) << "edge angles differ";

  EXPECT_EQ(a.cones, b.cones);

  ASSERT_EQ(a.uv.size(), b.uv.size());
  double uv = 0, extent = 1;
  for(std::size_t f = 0; f < a.uv.size(); ++f)
  {
    ASSERT_EQ(a.uv[f].size(), b.uv[f].size());
    ASSERT_FALSE(a.uv[f].empty());
    // The integer translation between the two faces, when it is allowed.
    std::array<double, 2> shift{0, 0};
    if(tolerance.uv_up_to_integer_translation)
    {
      const auto& [v0, p0] = *a.uv[f].begin();
      const auto it = b.uv[f].find(v0);
      ASSERT_NE(it, b.uv[f].end()) << "face " << f << " has other vertices";
      shift = {std::round(it->second[0] - p0[0]), std::round(it->second[1] - p0[1])};
    }
    for(const auto& [v, p] : a.uv[f])
    {
      const auto it = b.uv[f].find(v);
      ASSERT_NE(it, b.uv[f].end()) << "face " << f << " has other vertices";
      uv = std::max({uv, std::abs(p[0] + shift[0] - it->second[0]), std::abs(p[1] + shift[1] - it->second[1])});
      extent = std::max({extent, std::abs(p[0]), std::abs(p[1])});
    }
  }
  EXPECT_LE(uv, tolerance.uv * extent) << "texture coordinates differ (grid units)";
  EXPECT_NEAR(a.modulus_mean, b.modulus_mean, tolerance.modulus);

  EXPECT_EQ(a.faces_by_sides, b.faces_by_sides);
  EXPECT_EQ(a.quad_vertices, b.quad_vertices);
  EXPECT_EQ(a.quad_edges, b.quad_edges);
  EXPECT_EQ(a.quad_faces, b.quad_faces);
  EXPECT_LE(max_difference(a.quad_points, b.quad_points), tolerance.points) << "quad mesh vertices differ";

  if(tolerance.same_iterations) EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_LE(max_difference(a.s_isothermic_points, b.s_isothermic_points), tolerance.points)
    << "S-isothermic vertices differ";
  EXPECT_LE(std::max({b.planarity, b.incircle, b.touch}), s_isothermic_residual);
}

using Surface_mesh_epick = CGAL::Surface_mesh<Epick::Point_3>;

/// The reference: Surface_mesh with Epick.
const Result& reference()
{
  static const Result r = [] {
    Surface_mesh_epick mesh;
    build<Surface_mesh_epick, Epick::Point_3>(mesh, paraboloid());
    return run_pipeline<Surface_mesh_epick>(mesh);
  }();
  return r;
}

TEST(Generic, ReferenceRunIsSound)
{
  const Result& r = reference();
  // Two lemons, two cones of curvature +pi.
  ASSERT_EQ(r.cones.size(), 2u);
  EXPECT_EQ(r.cones[0].second, 1);
  EXPECT_EQ(r.cones[1].second, 1);
  EXPECT_GT(r.quad_faces, 300u);
  EXPECT_LT(r.modulus_mean, 0.1);
  EXPECT_LE(std::max({r.planarity, r.incircle, r.touch}), s_isothermic_residual);
}

TEST(Generic, SimpleCartesianKernel)
{
  using Mesh = CGAL::Surface_mesh<Cartesian::Point_3>;
  Mesh mesh;
  build<Mesh, Cartesian::Point_3>(mesh, paraboloid());
  expect_same_results(reference(), run_pipeline<Mesh>(mesh));
}

TEST(Generic, Polyhedron3)
{
  // With ids, as CGAL's graph algorithms ask of a Polyhedron_3: the index maps are its ids.
  using Mesh = CGAL::Polyhedron_3<Epick, CGAL::Polyhedron_items_with_id_3>;
  Mesh mesh;
  build<Mesh, Epick::Point_3>(mesh, paraboloid());
  expect_same_results(reference(), run_pipeline<Mesh>(mesh));
}

#ifdef QISO_TEST_WITH_OPENMESH
struct Double_traits : public OpenMesh::DefaultTraits
{
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using Open_mesh = OpenMesh::PolyMesh_ArrayKernelT<Double_traits>;

TEST(Generic, OpenMesh)
{
  Open_mesh mesh;
  build<Open_mesh, Epick::Point_3>(mesh, paraboloid()); // CGAL's graph traits see OpenMesh's points as Epick's
  // OpenMesh visits the halfedges around a vertex in another order than Surface_mesh, so
  // the estimators sum in another order and ties in the choices of the pipeline (adaptive
  // neighbourhoods, shortest cut paths, the rounding of the seamless layout) may fall the
  // other way: the results agree to the accuracy of the estimates (measured: curvatures to
  // 2e-3, quad vertices to 4e-5 on a surface of diameter 1.6), the layout up to integer
  // translations, and the discrete results (cones, face counts) exactly.
  Tolerances t;
  t.curvature = 1e-2;
  t.alpha = 1e-3;
  t.uv = 1e-3;
  t.uv_up_to_integer_translation = true;
  t.modulus = 1e-5;
  t.points = 1e-3;
  t.same_iterations = false;
  expect_same_results(reference(), run_pipeline<Open_mesh>(mesh), t);
}
#endif

TEST(Generic, UserSuppliedVertexPointMap)
{
  // The mesh's own points are the soup's moved far away and squashed: only the
  // user's map, over a std::vector indexed by vertex, holds the surface.
  Surface_mesh_epick mesh;
  build<Surface_mesh_epick, Epick::Point_3>(mesh, paraboloid());
  std::vector<Epick::Point_3> points(mesh.number_of_vertices());
  for(auto v : mesh.vertices())
  {
    const Epick::Point_3 p = mesh.point(v);
    points[std::size_t(v)] = p;
    mesh.point(v) = Epick::Point_3(1000 + 0.5 * p.x(), -p.y(), 7 * p.z() * p.z());
  }
  const auto vpm = boost::make_iterator_property_map(points.begin(), get(boost::vertex_index, mesh));
  expect_same_results(reference(), run_pipeline<Surface_mesh_epick>(mesh, CGAL::parameters::vertex_point_map(vpm)));
}

/// A planar 4 x 4 grid of unit cells whose bottom-left cell has an extra vertex s 0.005
/// above its bottom edge, a quarter along it: the boundary triangle (a, b, s) has an angle
/// of 178.8 degrees at s. Halving that edge leaves 177.7 degrees in (a, m, s), so a second
/// round halves (a, m) as well.
Soup grid_with_boundary_sliver()
{
  Soup s;
  auto index = [](std::size_t i, std::size_t j) { return j * 5 + i; };
  for(std::size_t j = 0; j < 5; ++j)
    for(std::size_t i = 0; i < 5; ++i) s.points.emplace_back(double(i), double(j), 0.0);
  const std::size_t sliver = s.points.size();
  s.points.emplace_back(0.25, 0.005, 0.0);
  for(std::size_t j = 0; j < 4; ++j)
    for(std::size_t i = 0; i < 4; ++i)
    {
      const std::size_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      if(i == 0 && j == 0)
        s.faces.insert(s.faces.end(), {{a, b, sliver}, {a, sliver, d}, {sliver, b, c}, {sliver, c, d}});
      else
        s.faces.insert(s.faces.end(), {{a, b, c}, {a, c, d}});
    }
  return s;
}

template <class Mesh>
void expect_boundary_slivers_split()
{
  using vertex_descriptor = typename boost::graph_traits<Mesh>::vertex_descriptor;
  using halfedge_descriptor = typename boost::graph_traits<Mesh>::halfedge_descriptor;
  Mesh mesh;
  build<Mesh, Epick::Point_3>(mesh, grid_with_boundary_sliver());
  const auto vpm = get(CGAL::vertex_point, mesh);
  auto xyz = [&](vertex_descriptor v) {
    const auto& p = get(vpm, v);
    return std::array<double, 3>{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  };
  auto angle_at = [&](vertex_descriptor c, vertex_descriptor a, vertex_descriptor b) {
    const auto pc = xyz(c), pa = xyz(a), pb = xyz(b);
    double dot = 0, la = 0, lb = 0;
    for(int i = 0; i < 3; ++i)
    {
      dot += (pa[i] - pc[i]) * (pb[i] - pc[i]);
      la += (pa[i] - pc[i]) * (pa[i] - pc[i]);
      lb += (pb[i] - pc[i]) * (pb[i] - pc[i]);
    }
    return std::acos(dot / std::sqrt(la * lb)) * 180 / CGAL_PI;
  };
  // The largest angle opposite a boundary edge, the area (the grid's 16), the smallest
  // signed area of a triangle (all face +z).
  auto measure = [&](double& worst, double& area, double& smallest) {
    worst = 0, area = 0, smallest = 1;
    for(auto f : faces(mesh))
    {
      const halfedge_descriptor h = halfedge(f, mesh);
      const auto p = xyz(source(h, mesh)), q = xyz(target(h, mesh)), r = xyz(target(next(h, mesh), mesh));
      const double a = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
      area += a;
      smallest = std::min(smallest, a);
      for(halfedge_descriptor g : CGAL::halfedges_around_face(h, mesh))
        if(CGAL::is_border(opposite(g, mesh), mesh))
          worst = std::max(worst, angle_at(target(next(g, mesh), mesh), source(g, mesh), target(g, mesh)));
    }
  };
  double worst = 0, area = 0, smallest = 0;
  measure(worst, area, smallest);
  ASSERT_GT(worst, 178.0);
  const std::size_t nv = num_vertices(mesh), nf = num_faces(mesh);

  const auto inserted = QL::split_boundary_slivers(mesh);
  ASSERT_EQ(inserted.size(), 2u);
  EXPECT_EQ(num_vertices(mesh), nv + 2);
  EXPECT_EQ(num_faces(mesh), nf + 2);
  for(const auto& split : inserted)
  {
    EXPECT_TRUE(CGAL::is_border(split.vertex, mesh));
    const auto p = xyz(split.vertex), a = xyz(split.source), b = xyz(split.target);
    for(int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], 0.5 * (a[i] + b[i]), 1e-15);
  }
  EXPECT_NEAR(xyz(inserted[0].vertex)[0], 0.5, 1e-15);
  EXPECT_NEAR(xyz(inserted[1].vertex)[0], 0.25, 1e-15);
  measure(worst, area, smallest);
  EXPECT_LE(worst, 150.0);
  EXPECT_NEAR(area, 16.0, 1e-12);
  EXPECT_GT(smallest, 0.0);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(mesh));

  // A mesh without slivers stays as it is.
  Mesh smooth;
  build<Mesh, Epick::Point_3>(smooth, paraboloid());
  const std::size_t smooth_faces = num_faces(smooth);
  EXPECT_TRUE(QL::split_boundary_slivers(smooth).empty());
  EXPECT_EQ(num_faces(smooth), smooth_faces);
}

TEST(Generic, SplitBoundarySlivers)
{
  expect_boundary_slivers_split<Surface_mesh_epick>();
  expect_boundary_slivers_split<CGAL::Polyhedron_3<Epick, CGAL::Polyhedron_items_with_id_3>>();
#ifdef QISO_TEST_WITH_OPENMESH
  expect_boundary_slivers_split<Open_mesh>();
#endif
}

} // namespace
