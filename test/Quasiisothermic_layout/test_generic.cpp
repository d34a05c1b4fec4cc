// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The whole pipeline through the package's entry point (Quasiisothermic_mesh_layout:
// curvature -> boundary angles and cones -> conformal layout -> seamless correction -> quad
// mesh -> S-isothermic optimisation), which is written once against boost::graph_traits and
// property maps, instantiated on:
// - CGAL::Surface_mesh with the Exact_predicates_inexact_constructions_kernel (the reference),
// - CGAL::Surface_mesh with CGAL::Simple_cartesian<double>,
// - CGAL::Polyhedron_3 (with ids) through CGAL's graph traits, with dynamic property maps,
// - OpenMesh's PolyMesh_ArrayKernelT through CGAL's graph traits (when OpenMesh is found),
// - a Surface_mesh whose internal points are wrong, the right ones coming from a
//   user-supplied vertex point map (a point property of its own).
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
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/property_map.h>

#include <CGAL/Quasiisothermic_layout.h>

#include "../../src/qiso/input_mesh.h"

#include <boost/property_map/property_map.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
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

/// The whole pipeline on `tm` through the package's entry point, with the vertex point map
/// `vpm`, the quad meshes of type `QuadMesh`.
template <class QuadMesh, class TriangleMesh, class VertexPointMap = CGAL::Default>
Result run_pipeline(TriangleMesh& tm, VertexPointMap vpm = VertexPointMap())
{
  using Layout = QL::Quasiisothermic_mesh_layout<TriangleMesh, QuadMesh, CGAL::Default, CGAL::Default, VertexPointMap>;
  using Vector_3 = typename Layout::Vector_3;
  using Point_2 = typename Layout::Point_2;
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  Layout layout = [&] {
    if constexpr(std::is_same_v<VertexPointMap, CGAL::Default>) return Layout(tm);
    else return Layout(tm, vpm);
  }();
  QL::Quasiisothermic_layout_options options;
  options.grid.cells = 400;
  const auto& report = layout.compute(options);
  const auto vim = CGAL::get_initialized_vertex_index_map(tm);
  const auto fim = CGAL::get_initialized_face_index_map(tm);
  Result r;

  r.kmax.resize(num_vertices(tm));
  r.kmin.resize(num_vertices(tm));
  r.dmax.resize(num_vertices(tm));
  for(vertex_descriptor v : vertices(tm))
  {
    const std::size_t i = get(vim, v);
    r.kmax[i] = get(layout.kmax(), v);
    r.kmin[i] = get(layout.kmin(), v);
    const Vector_3 d = get(layout.dmax(), v);
    r.dmax[i] = {CGAL::to_double(d.x()), CGAL::to_double(d.y()), CGAL::to_double(d.z())};
  }
  std::map<std::pair<std::size_t, std::size_t>, double> alpha_of_edge;
  for(auto e : edges(tm))
  {
    const std::size_t a = get(vim, source(e, tm)), b = get(vim, target(e, tm));
    alpha_of_edge[{std::min(a, b), std::max(a, b)}] = get(layout.alpha(), e);
  }
  for(const auto& kv : alpha_of_edge) r.alpha.push_back(kv.second);
  for(const auto& c : report.cones) r.cones.emplace_back(get(vim, c.vertex), c.curvature_over_pi);
  std::sort(r.cones.begin(), r.cones.end());

  r.modulus_mean = report.modulus.mean;
  r.uv.resize(num_faces(tm));
  for(auto f : faces(tm))
    for(auto h : CGAL::halfedges_around_face(halfedge(f, tm), tm))
    {
      const Point_2 p = get(layout.uv(), h);
      r.uv[get(fim, f)][get(vim, target(h, tm))] = {CGAL::to_double(p.x()), CGAL::to_double(p.y())};
    }

  r.faces_by_sides = report.quad_extraction.faces_by_sides;
  r.quad_vertices = num_vertices(layout.quad_mesh());
  r.quad_edges = num_edges(layout.quad_mesh());
  r.quad_faces = num_faces(layout.quad_mesh());
  auto points_of = [](const QuadMesh& m) {
    std::vector<std::array<double, 3>> points;
    const auto qpm = get(CGAL::vertex_point, m);
    for(auto v : vertices(m))
    {
      const auto& p = get(qpm, v);
      points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    }
    return points;
  };
  r.quad_points = points_of(layout.quad_mesh());
  r.s_isothermic_points = points_of(layout.s_isothermic_mesh());
  r.iterations = report.s_isothermic.optimization.iterations;
  r.planarity = report.s_isothermic.after.planarity.max;
  r.incircle = report.s_isothermic.after.incircle.max;
  r.touch = report.s_isothermic.after.touch.max;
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
  // The mesh's own points are the soup's moved far away and squashed: only the user's map,
  // a point property of its own (which grows with the vertices the pipeline inserts),
  // holds the surface.
  Surface_mesh_epick mesh;
  build<Surface_mesh_epick, Epick::Point_3>(mesh, paraboloid());
  const auto vpm = mesh.add_property_map<Surface_mesh_epick::Vertex_index, Epick::Point_3>("v:user_point").first;
  for(auto v : mesh.vertices())
  {
    const Epick::Point_3 p = mesh.point(v);
    vpm[v] = p;
    mesh.point(v) = Epick::Point_3(1000 + 0.5 * p.x(), -p.y(), 7 * p.z() * p.z());
  }
  expect_same_results(reference(), run_pipeline<Surface_mesh_epick>(mesh, vpm));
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
    const auto p = xyz(split.vertex), a = xyz(split.corners[0]), b = xyz(split.corners[1]);
    for(int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], 0.5 * (a[i] + b[i]), 1e-15);
    EXPECT_EQ(split.weights, (std::array<double, 3>{0.5, 0.5, 0.0}));
    EXPECT_TRUE(split.corners[2] != split.corners[0] && split.corners[2] != split.corners[1]); // the opposite corner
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

/// The README's library snippet, as written there (test_generic.cmake copies it out of
/// README.md), on `mesh`; then what it must have given.
template <class Mesh>
void run_readme_library_snippet(Mesh& mesh)
{
#include "readme_library_snippet.inc"
  EXPECT_TRUE(report.ran(QL::Pipeline_stage::optimize));
  EXPECT_EQ(layout.cones().size(), 2u);
  EXPECT_GT(num_faces(layout.quad_mesh()), 300u);
  EXPECT_EQ(num_faces(layout.s_isothermic_mesh()), num_faces(layout.quad_mesh()));
  EXPECT_EQ(report.incircles, report.s_isothermic.faces_with_incircle);
  EXPECT_LE(report.s_isothermic.after.planarity.max, s_isothermic_residual);
  EXPECT_LT(report.modulus.mean, 0.1);
}

TEST(Generic, ReadmeLibrarySnippet)
{
  Surface_mesh_epick mesh;
  build<Surface_mesh_epick, Epick::Point_3>(mesh, paraboloid());
  run_readme_library_snippet(mesh);
}

TEST(Generic, SplitBoundarySlivers)
{
  expect_boundary_slivers_split<Surface_mesh_epick>();
  expect_boundary_slivers_split<CGAL::Polyhedron_3<Epick, CGAL::Polyhedron_items_with_id_3>>();
#ifdef QISO_TEST_WITH_OPENMESH
  expect_boundary_slivers_split<Open_mesh>();
#endif
}

// ---------------------------------------------------------------------------------------
// The package is the product: a CGAL program that calls the entry point with its default
// options gets what qiso gets, on the bundled meshes and on the real shells of the shared
// data set (where it is on this machine).

namespace fs = std::filesystem;

std::vector<fs::path> equivalence_meshes()
{
  const fs::path data = fs::path(QISO_SOURCE_DIR) / "examples/Quasiisothermic_layout/data";
  std::vector<fs::path> meshes{data / "roof.off", data / "paraboloid.off", data / "ellipsoid.off", data / "enneper.off"};
#ifdef QISO_SHARED_DATA_DIR
  std::vector<fs::path> shared;
  if(fs::is_directory(QISO_SHARED_DATA_DIR))
    for(const auto& entry : fs::directory_iterator(QISO_SHARED_DATA_DIR))
      if(entry.path().extension() == ".off" || entry.path().extension() == ".obj") shared.push_back(entry.path());
  std::sort(shared.begin(), shared.end());
  meshes.insert(meshes.end(), shared.begin(), shared.end());
#endif
  return meshes;
}

/// The numbers after `tag` on the lines of an OBJ file that start with it ("v", "vt", "f").
std::vector<std::vector<double>> obj_records(const fs::path& path, const std::string& tag)
{
  std::ifstream in(path);
  std::vector<std::vector<double>> records;
  for(std::string line; std::getline(in, line);)
  {
    std::istringstream ss(line);
    std::string word;
    if(!(ss >> word) || word != tag) continue;
    std::vector<double> record;
    for(std::string item; ss >> item;) record.push_back(std::stod(item.substr(0, item.find('/'))));
    records.push_back(record);
  }
  return records;
}

/// Largest difference between two lists of records, relative to max(1, |value|).
double max_relative_difference(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b)
{
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for(std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
  {
    EXPECT_EQ(a[i].size(), b[i].size());
    for(std::size_t k = 0; k < std::min(a[i].size(), b[i].size()); ++k)
      d = std::max(d, std::abs(a[i][k] - b[i][k]) / std::max(1.0, std::abs(a[i][k])));
  }
  return d;
}

template <class Mesh>
std::vector<std::vector<double>> point_records(const Mesh& mesh)
{
  std::vector<std::vector<double>> records;
  for(auto v : mesh.vertices())
  {
    const auto& p = mesh.point(v);
    records.push_back({p.x(), p.y(), p.z()});
  }
  return records;
}

template <class Mesh>
std::vector<std::vector<double>> face_records(const Mesh& mesh)
{
  std::vector<std::size_t> number(mesh.number_of_vertices() + mesh.number_of_removed_vertices());
  std::size_t next = 1;
  for(auto v : mesh.vertices()) number[std::size_t(v)] = next++;
  std::vector<std::vector<double>> records;
  for(auto f : mesh.faces())
  {
    std::vector<double> record;
    for(auto v : vertices_around_face(mesh.halfedge(f), mesh)) record.push_back(double(number[std::size_t(v)]));
    records.push_back(record);
  }
  return records;
}

void expect_same_residuals(const QL::Residual_statistics& a, const QL::Residual_statistics& b, const std::string& what)
{
  EXPECT_EQ(a.count, b.count) << what;
  EXPECT_NEAR(a.max, b.max, 1e-12 + 1e-9 * a.max) << what;
  EXPECT_NEAR(a.rms, b.rms, 1e-12 + 1e-9 * a.rms) << what;
}

TEST(Pipeline, LibraryGivesWhatQisoGives)
{
  using Layout = QL::Quasiisothermic_mesh_layout<qiso::Mesh>;
  char pattern[] = "/tmp/qiso-equivalence-XXXXXX";
  ASSERT_NE(::mkdtemp(pattern), nullptr);
  const fs::path work = pattern;
  for(const fs::path& mesh : equivalence_meshes())
  {
    SCOPED_TRACE(mesh.filename().string());
    const fs::path out = work / mesh.stem();
    const std::string command = std::string(QISO_EXECUTABLE) + " '" + mesh.string() + "' -o '" + out.string() +
                                "' --quiet 2> '" + (work / "stderr").string() + "'";
    const int status = std::system(command.c_str());
    std::ifstream err_file(work / "stderr");
    const std::string qiso_error((std::istreambuf_iterator<char>(err_file)), std::istreambuf_iterator<char>());

    qiso::Input_mesh input = qiso::read_input_mesh(mesh.string());
    Layout layout(input.mesh);
    std::string library_error;
    try
    {
      layout.compute();
    }
    catch(const std::invalid_argument& e)
    {
      library_error = "qiso: error: '" + mesh.string() + "': " + e.what() + "\n";
    }
    catch(const std::exception& e)
    {
      library_error = std::string("qiso: error: ") + e.what() + "\n";
    }
    if(status != 0 || !library_error.empty())
    {
      EXPECT_EQ(qiso_error, library_error) << "one of them failed";
      std::cout << "  " << mesh.filename().string() << ": both refuse it: " << library_error;
      continue;
    }
    const Layout::Report& report = layout.report();

    // The same cones, in cones.txt's numbering (the file's vertices, then the inserted ones).
    std::vector<std::vector<double>> cones;
    {
      std::ifstream in(out / "cones.txt");
      for(double v, k; in >> v >> k;) cones.push_back({v, k});
    }
    std::vector<std::vector<double>> library_cones;
    for(const auto& c : report.cones)
    {
      const std::size_t i = std::size_t(c.vertex), read = input.file_vertex_of_mesh_vertex.size();
      library_cones.push_back(
        {double(i < read ? input.file_vertex_of_mesh_vertex[i] : input.file_vertices + (i - read)), double(c.curvature_over_pi)});
    }
    EXPECT_EQ(cones, library_cones);

    // The same layout.obj: the mesh with its inserted vertices, and every corner's uv.
    EXPECT_EQ(max_relative_difference(obj_records(out / "layout.obj", "v"), point_records(input.mesh)), 0.0);
    std::vector<std::vector<double>> uv;
    for(auto f : input.mesh.faces())
      for(auto h : CGAL::halfedges_around_face(input.mesh.halfedge(f), input.mesh))
      {
        const auto p = get(layout.uv(), h);
        uv.push_back({p.x(), p.y()});
      }
    EXPECT_LE(max_relative_difference(obj_records(out / "layout.obj", "vt"), uv), 1e-12);

    // The same quad mesh, and the same S-isothermic mesh with the same residuals.
    EXPECT_EQ(obj_records(out / "quads.obj", "f"), face_records(layout.quad_mesh()));
    EXPECT_LE(max_relative_difference(obj_records(out / "quads.obj", "v"), point_records(layout.quad_mesh())), 1e-12);
    EXPECT_EQ(obj_records(out / "s_isothermic.obj", "f"), face_records(layout.s_isothermic_mesh()));
    EXPECT_LE(max_relative_difference(obj_records(out / "s_isothermic.obj", "v"), point_records(layout.s_isothermic_mesh())),
              1e-12);
    qiso::Mesh written;
    ASSERT_TRUE(CGAL::IO::read_polygon_mesh((out / "s_isothermic.obj").string(), written));
    const QL::S_isothermic_residuals a = QL::measure_s_isothermic_residuals(written), &b = report.s_isothermic.after;
    expect_same_residuals(a.planarity, b.planarity, "planarity");
    expect_same_residuals(a.incircle, b.incircle, "incircle");
    expect_same_residuals(a.touch, b.touch, "touch");
    std::cout << "  " << mesh.filename().string() << ": " << report.cones.size() << " cones, "
              << num_faces(layout.quad_mesh()) << " quad mesh faces, the same from qiso and the library\n";
  }
  fs::remove_all(work);
}

} // namespace
