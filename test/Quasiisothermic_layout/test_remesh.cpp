// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The quad extraction against exact ground truth:
// - planar layouts, where every face of the quad mesh is the intersection of a grid cell
//   with the domain polygon, computed here by exact rational clipping; grid lines through
//   vertices, along edges, along the border and touching it at a corner;
// - isothermic reference surfaces with their exact isothermic coordinates as the layout:
//   validity, distance to the surface, alignment with the exact principal directions,
//   quad fraction, counts against the spacing, refinement;
// - seamless maps with cones and cuts from closed forms (sqrt(z), z^(3/2)): the faces at
//   the cones, and the same quad mesh wherever the cut is put;
// - seams that are pure grid symmetries; invariance under re-indexing, grid symmetries of
//   the layout and rigid motions; the projective lifting against its circumcircle property;
// - the remesh stage of qiso;
// - the seamless correction before it: the same layout with every kind of solver traits
//   model, a failing factorization; the log scale factors refitted to a conformal layout
//   against the conformal map's own, under scaling of the layout and of the surface.

#include "reference_surfaces.h"


#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>
#include <CGAL/Quasiisothermic_layout/Quasiisothermic_parameterization.h>
#include <CGAL/Quasiisothermic_layout/Sparse_cholesky_solver_traits.h>
#include <CGAL/Quasiisothermic_layout/curvature_line_angles.h>
#include <CGAL/Quasiisothermic_layout/extract_quad_mesh.h>
#include <CGAL/Quasiisothermic_layout/seamless_layout.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties_Polyhedron_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

namespace {

namespace QL = CGAL::Quasiisothermic_layout;
using Reference_surfaces::Vec2;
using Reference_surfaces::Vec3;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using vertex_descriptor = Mesh::Vertex_index;
using halfedge_descriptor = Mesh::Halfedge_index;
using face_descriptor = Mesh::Face_index;
constexpr double pi = Reference_surfaces::pi;

// ---------------------------------------------------------------------------------------
// Meshes and layouts.
// ---------------------------------------------------------------------------------------

/// A planar triangulated polygon in the z = 0 plane: a constrained Delaunay triangulation of
/// the boundary polygon (kept as given, collinear points included), the interior points and
/// extra constrained segments, restricted to the inside of the boundary.
Mesh planar_mesh(const std::vector<Vec2>& boundary, const std::vector<Vec2>& interior,
                 const std::vector<std::pair<Vec2, Vec2>>& constraints = {})
{
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Fb = CGAL::Constrained_triangulation_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<int, K>>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
  CDT cdt;
  std::vector<CDT::Vertex_handle> bv;
  for(const Vec2& p : boundary) bv.push_back(cdt.insert(K::Point_2(p.x(), p.y())));
  for(std::size_t i = 0; i < bv.size(); ++i) cdt.insert_constraint(bv[i], bv[(i + 1) % bv.size()]);
  for(const auto& c : constraints)
    cdt.insert_constraint(K::Point_2(c.first.x(), c.first.y()), K::Point_2(c.second.x(), c.second.y()));
  for(const Vec2& p : interior) cdt.insert(K::Point_2(p.x(), p.y()));
  // Inside: odd nesting level across the boundary constraints, from the infinite face.
  std::set<std::pair<K::Point_2, K::Point_2>> boundary_segments;
  for(std::size_t i = 0; i < boundary.size(); ++i)
  {
    K::Point_2 a(boundary[i].x(), boundary[i].y()), b(boundary[(i + 1) % boundary.size()].x(), boundary[(i + 1) % boundary.size()].y());
    boundary_segments.insert({a, b});
    boundary_segments.insert({b, a});
  }
  for(auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::vector<CDT::Face_handle> stack{cdt.infinite_face()};
  cdt.infinite_face()->info() = 0;
  while(!stack.empty())
  {
    CDT::Face_handle f = stack.back();
    stack.pop_back();
    for(int k = 0; k < 3; ++k)
    {
      CDT::Face_handle g = f->neighbor(k);
      if(g->info() != -1) continue;
      const K::Point_2& a = f->vertex(f->cw(k))->point();
      const K::Point_2& b = f->vertex(f->ccw(k))->point();
      const bool crosses = cdt.is_constrained(CDT::Edge(f, k)) && boundary_segments.count({a, b});
      g->info() = crosses ? 1 - f->info() : f->info();
      stack.push_back(g);
    }
  }
  Mesh m;
  std::map<CDT::Vertex_handle, vertex_descriptor> index;
  for(auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    index[v] = m.add_vertex(K::Point_3(v->point().x(), v->point().y(), 0));
  for(auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if(f->info() == 1) m.add_face(index[f->vertex(0)], index[f->vertex(1)], index[f->vertex(2)]);
  std::vector<vertex_descriptor> isolated;
  for(vertex_descriptor v : m.vertices())
    if(m.is_isolated(v)) isolated.push_back(v);
  for(vertex_descriptor v : isolated) m.remove_vertex(v);
  m.collect_garbage();
  return m;
}

Mesh to_mesh(const Reference_surfaces::Reference_mesh& ref)
{
  Mesh m;
  Reference_surfaces::copy_to_polygon_mesh(ref, m);
  return m;
}

using Uv_map = Mesh::Property_map<halfedge_descriptor, K::Point_2>;
using Scale_map = Mesh::Property_map<vertex_descriptor, double>;

/// Sets the corner uv of every face through `corner_uv(face, vertex)`.
template <class F>
Uv_map set_uv(Mesh& m, F corner_uv)
{
  static_assert(std::is_same<decltype(corner_uv(face_descriptor(), vertex_descriptor())), Vec2>::value,
                "corner_uv must return a Vec2, not an expression of temporaries");
  Uv_map uv = m.add_property_map<halfedge_descriptor, K::Point_2>("h:uv").first;
  for(face_descriptor f : m.faces())
    for(halfedge_descriptor h : halfedges_around_face(m.halfedge(f), m))
    {
      const Vec2 p = corner_uv(f, m.target(h));
      uv[h] = K::Point_2(p.x(), p.y());
    }
  return uv;
}

/// Removes a property map given by value (remove_property_map resets its argument).
template <class Map>
void drop(Mesh& m, Map map)
{
  m.remove_property_map(map);
}

/// The options that keep the trimmed cells exact: the cell intersected with the surface.
QL::Quad_extraction_options exact_border()
{
  QL::Quad_extraction_options options;
  options.border = QL::Border_panels::exact;
  return options;
}

Vec2 xy(const Mesh& m, vertex_descriptor v) { return Vec2(m.point(v).x(), m.point(v).y()); }
Vec3 xyz(const K::Point_3& p) { return Vec3(p.x(), p.y(), p.z()); }

// ---------------------------------------------------------------------------------------
// Checks of the output.
// ---------------------------------------------------------------------------------------

struct Mesh_check
{
  bool valid = false;
  long euler = 0;
  std::size_t boundary_loops = 0;
  std::size_t repeated_vertex_faces = 0;
  double min_edge = 0, mean_edge = 0;
  double min_vertex_distance = 0; // between any two distinct vertices
  std::map<std::size_t, std::size_t> sizes;
  std::size_t interior_vertices_not_valence_4 = 0;
};

Mesh_check check_mesh(const Mesh& q)
{
  Mesh_check c;
  c.valid = CGAL::is_valid_polygon_mesh(q);
  c.euler = long(q.number_of_vertices()) - long(q.number_of_edges()) + long(q.number_of_faces());
  std::set<halfedge_descriptor> seen;
  for(halfedge_descriptor h : q.halfedges())
    if(q.is_border(h) && !seen.count(h))
    {
      ++c.boundary_loops;
      for(halfedge_descriptor g : halfedges_around_face(h, q)) seen.insert(g);
    }
  for(face_descriptor f : q.faces())
  {
    std::vector<vertex_descriptor> vs;
    for(vertex_descriptor v : vertices_around_face(q.halfedge(f), q)) vs.push_back(v);
    ++c.sizes[vs.size()];
    std::sort(vs.begin(), vs.end());
    if(std::adjacent_find(vs.begin(), vs.end()) != vs.end()) ++c.repeated_vertex_faces;
  }
  c.min_edge = std::numeric_limits<double>::max();
  for(auto e : q.edges())
  {
    const double l = std::sqrt(CGAL::squared_distance(q.point(q.source(q.halfedge(e))), q.point(q.target(q.halfedge(e)))));
    c.min_edge = std::min(c.min_edge, l);
    c.mean_edge += l / double(q.number_of_edges());
  }
  std::vector<Vec3> p;
  for(vertex_descriptor v : q.vertices()) p.push_back(xyz(q.point(v)));
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) { return a.x() < b.x(); });
  c.min_vertex_distance = std::numeric_limits<double>::max();
  for(std::size_t i = 0; i < p.size(); ++i)
    for(std::size_t j = i + 1; j < p.size() && p[j].x() - p[i].x() < c.min_vertex_distance; ++j)
      c.min_vertex_distance = std::min(c.min_vertex_distance, (p[j] - p[i]).norm());
  for(vertex_descriptor v : q.vertices())
    if(!q.is_border(v) && q.degree(v) != 4) ++c.interior_vertices_not_valence_4;
  return c;
}

void expect_valid_disk(const Mesh& q, const Mesh_check& c)
{
  EXPECT_TRUE(c.valid);
  EXPECT_EQ(c.euler, 1);
  EXPECT_EQ(c.boundary_loops, 1u);
  EXPECT_EQ(c.repeated_vertex_faces, 0u);
  EXPECT_GT(q.number_of_faces(), 0u);
  EXPECT_GT(c.min_edge, 1e-8 * c.mean_edge);
  EXPECT_GT(c.min_vertex_distance, 1e-8 * c.mean_edge);
}

using AABB_primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using AABB_tree = CGAL::AABB_tree<CGAL::AABB_traits<K, AABB_primitive>>;

/// The largest distance of a vertex of `q` to the input surface.
double max_distance_to_surface(const Mesh& q, const AABB_tree& tree)
{
  double d = 0;
  for(vertex_descriptor v : q.vertices()) d = std::max(d, std::sqrt(tree.squared_distance(q.point(v))));
  return d;
}

/// The point of the input under `p`: its face and barycentric coordinates there.
std::pair<face_descriptor, std::array<double, 3>> locate(const Mesh& input, const AABB_tree& tree, const K::Point_3& p)
{
  const auto hit = tree.closest_point_and_primitive(p);
  const face_descriptor f = hit.second;
  std::array<Vec3, 3> c;
  int k = 0;
  for(vertex_descriptor v : vertices_around_face(input.halfedge(f), input)) c[std::size_t(k++)] = xyz(input.point(v));
  const Vec3 x = xyz(hit.first);
  const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
  std::array<double, 3> b{{n.dot((c[1] - x).cross(c[2] - x)), n.dot((c[2] - x).cross(c[0] - x)), n.dot((c[0] - x).cross(c[1] - x))}};
  const double s = b[0] + b[1] + b[2];
  for(double& w : b) w /= s;
  return {f, b};
}

/// The (s,t) parameters of a point of the input surface, interpolated from its vertices.
Vec2 parameters_at(const Mesh& input, const AABB_tree& tree, const Reference_surfaces::Reference_mesh& ref,
                   const K::Point_3& p)
{
  const auto [f, b] = locate(input, tree, p);
  Vec2 st(0, 0);
  int k = 0;
  for(vertex_descriptor v : vertices_around_face(input.halfedge(f), input))
    st += b[std::size_t(k++)] * ref.parameters.at(std::size_t(v)); // `input` must be the reference mesh itself
  return st;
}

/// Mean and max angle (degrees) of the edges of whole cells against the nearest exact
/// principal direction at their midpoints, in the tangent plane.
std::pair<double, double> principal_deviation(const Mesh& q, const Mesh& input, const AABB_tree& tree,
                                              const Reference_surfaces::Reference_mesh& ref,
                                              const Reference_surfaces::Surface& S,
                                              const std::vector<Vec3>& away_from = {}, double radius = 0)
{
  std::vector<char> trimmed(q.number_of_faces(), 0);
  for(face_descriptor f : q.faces())
    for(halfedge_descriptor h : halfedges_around_face(q.halfedge(f), q))
      if(q.is_border(q.opposite(h))) trimmed[std::size_t(f)] = 1;
  double sum = 0, worst = 0;
  std::size_t n = 0;
  for(auto e : q.edges())
  {
    const halfedge_descriptor h = q.halfedge(e);
    if(q.is_border(e) || trimmed[std::size_t(q.face(h))] || trimmed[std::size_t(q.face(q.opposite(h)))]) continue;
    const Vec3 a = xyz(q.point(q.source(h))), b = xyz(q.point(q.target(h)));
    const Vec3 mid = 0.5 * (a + b);
    if(std::any_of(away_from.begin(), away_from.end(), [&](const Vec3& c) { return (c - mid).norm() < radius; })) continue;
    const Vec2 st = parameters_at(input, tree, ref, K::Point_3(mid.x(), mid.y(), mid.z()));
    const Reference_surfaces::Principal_frame fr = S.frame(st.x(), st.y());
    const Vec3 chord = b - a;
    const double angle = std::atan2(std::abs(chord.dot(fr.dmin)), std::abs(chord.dot(fr.dmax))) * 180 / pi;
    const double deviation = std::min(angle, 90 - angle);
    sum += deviation;
    worst = std::max(worst, deviation);
    ++n;
  }
  return {n ? sum / double(n) : 0.0, worst};
}

/// The isothermic layout uv = k (s,t) + shift, optionally turned by quarter turns, and the
/// exact log scale factors u = log(k / |X_s|) of that map.
struct Isothermic_layout
{
  Uv_map uv;
  Scale_map log_scale;
};

Isothermic_layout isothermic_layout(Mesh& m, const Reference_surfaces::Reference_mesh& ref,
                                    const Reference_surfaces::Surface& S, double k, Vec2 shift, int quarter_turns = 0)
{
  Isothermic_layout L;
  L.uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) {
    Vec2 p = k * ref.parameters[std::size_t(v)];
    for(int r = 0; r < quarter_turns; ++r) p = Vec2(-p.y(), p.x());
    return Vec2(p + shift);
  });
  L.log_scale = m.add_property_map<vertex_descriptor, double>("v:log_scale", 0.0).first;
  for(vertex_descriptor v : m.vertices())
  {
    const Vec2 st = ref.parameters[std::size_t(v)];
    L.log_scale[v] = std::log(k / S.evaluate(st.x(), st.y()).Xs.norm());
  }
  return L;
}

double parameter_area(const Reference_surfaces::Reference_mesh& ref)
{
  double a = 0;
  for(const auto& t : ref.triangles)
  {
    const Vec2 p = ref.parameters[std::size_t(t[0])], q = ref.parameters[std::size_t(t[1])], r = ref.parameters[std::size_t(t[2])];
    a += 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
  }
  return a;
}

/// The vertex positions, sorted, for comparing two outputs that may number them differently.
std::vector<Vec3> sorted_points(const Mesh& q)
{
  std::vector<Vec3> p;
  for(vertex_descriptor v : q.vertices()) p.push_back(xyz(q.point(v)));
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) {
    return std::make_tuple(a.x(), a.y(), a.z()) < std::make_tuple(b.x(), b.y(), b.z());
  });
  return p;
}

/// Whether two quad meshes are the same up to vertex and face order: the same vertices (to
/// `tolerance`) and the same faces as cyclic vertex sequences.
::testing::AssertionResult same_quad_mesh(const Mesh& a, const Mesh& b, double tolerance)
{
  if(a.number_of_vertices() != b.number_of_vertices() || a.number_of_faces() != b.number_of_faces())
    return ::testing::AssertionFailure() << "sizes differ: " << a.number_of_vertices() << "/" << a.number_of_faces()
                                         << " vs " << b.number_of_vertices() << "/" << b.number_of_faces();
  // Match the vertices through a coarse spatial key and the nearest point.
  std::vector<std::pair<Vec3, vertex_descriptor>> pb;
  for(vertex_descriptor v : b.vertices()) pb.emplace_back(xyz(b.point(v)), v);
  std::sort(pb.begin(), pb.end(), [](const auto& x, const auto& y) { return x.first.x() < y.first.x(); });
  std::map<vertex_descriptor, vertex_descriptor> match;
  double worst = 0;
  for(vertex_descriptor v : a.vertices())
  {
    const Vec3 p = xyz(a.point(v));
    auto it = std::lower_bound(pb.begin(), pb.end(), p.x() - tolerance, [](const auto& x, double value) { return x.first.x() < value; });
    double best = std::numeric_limits<double>::max();
    vertex_descriptor w;
    for(; it != pb.end() && it->first.x() <= p.x() + tolerance; ++it)
      if((it->first - p).norm() < best)
      {
        best = (it->first - p).norm();
        w = it->second;
      }
    if(best > tolerance) return ::testing::AssertionFailure() << "vertex " << p.transpose() << " has no match";
    worst = std::max(worst, best);
    match[v] = w;
  }
  auto canonical = [](std::vector<vertex_descriptor> c) {
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    return c;
  };
  std::set<std::vector<vertex_descriptor>> fb;
  for(face_descriptor f : b.faces())
  {
    std::vector<vertex_descriptor> c;
    for(vertex_descriptor v : vertices_around_face(b.halfedge(f), b)) c.push_back(v);
    fb.insert(canonical(c));
  }
  for(face_descriptor f : a.faces())
  {
    std::vector<vertex_descriptor> c;
    for(vertex_descriptor v : vertices_around_face(a.halfedge(f), a)) c.push_back(match[v]);
    if(!fb.count(canonical(c))) return ::testing::AssertionFailure() << "a face of the first mesh is not in the second";
  }
  return ::testing::AssertionSuccess() << "largest vertex distance " << worst;
}

// ---------------------------------------------------------------------------------------
// Exact ground truth for planar layouts: cell intersected with the domain polygon.
// ---------------------------------------------------------------------------------------

using Q = CGAL::Exact_rational;
struct Qpoint
{
  Q x, y;
  bool operator==(const Qpoint& o) const { return x == o.x && y == o.y; }
  bool operator<(const Qpoint& o) const { return x < o.x || (x == o.x && y < o.y); }
};

/// Sutherland-Hodgman clip of a convex polygon by {x[axis] * side >= c * side}.
std::vector<Qpoint> clip(const std::vector<Qpoint>& poly, int axis, const Q& c, int side)
{
  std::vector<Qpoint> out;
  auto coord = [axis](const Qpoint& p) -> const Q& { return axis == 0 ? p.x : p.y; };
  auto inside = [&](const Qpoint& p) { return side > 0 ? coord(p) >= c : coord(p) <= c; };
  for(std::size_t i = 0; i < poly.size(); ++i)
  {
    const Qpoint& s = poly[i];
    const Qpoint& e = poly[(i + 1) % poly.size()];
    auto cut = [&]() {
      const Q t = (c - coord(s)) / (coord(e) - coord(s));
      Qpoint x{s.x + t * (e.x - s.x), s.y + t * (e.y - s.y)};
      if(axis == 0) x.x = c;
      else x.y = c;
      return x;
    };
    if(inside(e))
    {
      if(!inside(s)) out.push_back(cut());
      out.push_back(e);
    }
    else if(inside(s))
      out.push_back(cut());
  }
  std::vector<Qpoint> dedup;
  for(const Qpoint& p : out)
    if(dedup.empty() || !(dedup.back() == p)) dedup.push_back(p);
  while(dedup.size() > 1 && dedup.front() == dedup.back()) dedup.pop_back();
  return dedup;
}

Q twice_area(const std::vector<Qpoint>& p)
{
  Q a = 0;
  for(std::size_t i = 0; i < p.size(); ++i)
  {
    const Qpoint &s = p[i], &e = p[(i + 1) % p.size()];
    a += s.x * e.y - s.y * e.x;
  }
  return a;
}

struct Exact_cells
{
  std::map<std::pair<long, long>, std::vector<Qpoint>> faces; // cell -> cell cut by the domain
  std::size_t vertices = 0;
};

/// The faces the quad mesh of a planar convex domain must have: every grid cell clipped by
/// the border polygon of `m` (in the layout `uv_of_vertex`), where it has positive area.
template <class Uv_of_vertex>
Exact_cells exact_cells(const Mesh& m, Uv_of_vertex uv_of_vertex)
{
  std::vector<Qpoint> border;
  halfedge_descriptor start;
  for(halfedge_descriptor h : m.halfedges())
    if(m.is_border(h)) { start = m.opposite(h); break; }
  // The border of the surface, counterclockwise: the faces' halfedges along it.
  halfedge_descriptor h = start;
  do
  {
    const Vec2 p = uv_of_vertex(m.target(h));
    border.push_back({Q(p.x()), Q(p.y())});
    // next border-adjacent halfedge: turn around target(h) until the opposite is border
    halfedge_descriptor g = m.next(h);
    while(!m.is_border(m.opposite(g))) g = m.next(m.opposite(g));
    h = g;
  } while(h != start);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for(const Qpoint& p : border)
  {
    lo[0] = std::min(lo[0], CGAL::to_double(p.x));
    lo[1] = std::min(lo[1], CGAL::to_double(p.y));
    hi[0] = std::max(hi[0], CGAL::to_double(p.x));
    hi[1] = std::max(hi[1], CGAL::to_double(p.y));
  }
  Exact_cells out;
  std::set<Qpoint> all;
  for(long i = long(std::floor(lo[0])) - 1; i <= long(std::ceil(hi[0])); ++i)
    for(long j = long(std::floor(lo[1])) - 1; j <= long(std::ceil(hi[1])); ++j)
    {
      std::vector<Qpoint> p = clip(border, 0, Q(i), +1);
      p = clip(p, 0, Q(i + 1), -1);
      p = clip(p, 1, Q(j), +1);
      p = clip(p, 1, Q(j + 1), -1);
      if(p.size() < 3 || twice_area(p) == 0) continue;
      out.faces[{i, j}] = p;
      all.insert(p.begin(), p.end());
    }
  out.vertices = all.size();
  return out;
}

/// Compares the quad mesh of a planar layout uv = A (x,y) + b (A a similarity) with the
/// exact cells: the same faces, each with the same corners and area.
template <class To_uv>
void expect_exact_cells(const Mesh& input, const Mesh& q, To_uv to_uv)
{
  const Exact_cells exact = exact_cells(input, [&](vertex_descriptor v) { return to_uv(xy(input, v)); });
  ASSERT_EQ(q.number_of_faces(), exact.faces.size());
  EXPECT_EQ(q.number_of_vertices(), exact.vertices);
  std::set<std::pair<long, long>> matched;
  for(face_descriptor f : q.faces())
  {
    std::vector<Vec2> c;
    for(vertex_descriptor v : vertices_around_face(q.halfedge(f), q)) c.push_back(to_uv(Vec2(q.point(v).x(), q.point(v).y())));
    Vec2 centre(0, 0);
    for(const Vec2& p : c) centre += p / double(c.size());
    const std::pair<long, long> cell{long(std::floor(centre.x())), long(std::floor(centre.y()))};
    const auto it = exact.faces.find(cell);
    ASSERT_TRUE(it != exact.faces.end()) << "a face in cell " << cell.first << ',' << cell.second << " that the domain does not meet";
    EXPECT_TRUE(matched.insert(cell).second) << "two faces in cell " << cell.first << ',' << cell.second;
    EXPECT_EQ(c.size(), it->second.size()) << "cell " << cell.first << ',' << cell.second;
    double area = 0;
    for(std::size_t i = 0; i < c.size(); ++i)
    {
      const Vec2 &a = c[i], &b = c[(i + 1) % c.size()];
      area += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_NEAR(area, CGAL::to_double(twice_area(it->second)), 1e-11) << "cell " << cell.first << ',' << cell.second;
  }
}

/// n points on the unit circle, exactly on the axes where they cross them (n divisible by 4).
std::vector<Vec2> unit_circle(int n)
{
  std::vector<Vec2> b;
  for(int i = 0; i < n; ++i)
  {
    if(i % (n / 4) == 0)
    {
      const int q = i / (n / 4);
      b.push_back(Vec2(q == 0 ? 1 : (q == 2 ? -1 : 0), q == 1 ? 1 : (q == 3 ? -1 : 0)));
    }
    else
      b.push_back(Vec2(std::cos(2 * pi * i / n), std::sin(2 * pi * i / n)));
  }
  return b;
}

std::vector<Vec2> square_grid_points(double lo, double hi, int n, bool border)
{
  std::vector<Vec2> p;
  for(int i = 0; i <= n; ++i)
    for(int j = 0; j <= n; ++j)
    {
      const bool on = i == 0 || j == 0 || i == n || j == n;
      if(on == border) p.push_back(Vec2(lo + (hi - lo) * i / n, lo + (hi - lo) * j / n));
    }
  return p;
}

std::vector<Vec2> square_border(double lo, double hi, int n)
{
  std::vector<Vec2> b;
  for(int i = 0; i < n; ++i) b.push_back(Vec2(lo + (hi - lo) * i / n, lo));
  for(int i = 0; i < n; ++i) b.push_back(Vec2(hi, lo + (hi - lo) * i / n));
  for(int i = 0; i < n; ++i) b.push_back(Vec2(hi - (hi - lo) * i / n, hi));
  for(int i = 0; i < n; ++i) b.push_back(Vec2(lo, hi - (hi - lo) * i / n));
  return b;
}

std::vector<Vec2> random_points_in_convex(const std::vector<Vec2>& poly, int n, unsigned seed, double margin)
{
  std::mt19937_64 rng(seed);
  Vec2 lo = poly[0], hi = poly[0];
  for(const Vec2& p : poly)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
  std::vector<Vec2> out;
  while(int(out.size()) < n)
  {
    const Vec2 p(ux(rng), uy(rng));
    bool inside = true;
    for(std::size_t i = 0; i < poly.size() && inside; ++i)
    {
      const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      const Vec2 d = (b - a).normalized();
      inside = d.x() * (p - a).y() - d.y() * (p - a).x() > margin;
    }
    if(inside) out.push_back(p);
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Exact-predicate corner cases on planar layouts.
// ---------------------------------------------------------------------------------------

TEST(QuadExtraction, GridLinesAlongEdgesAndThroughVertices)
{
  // A regular triangulation of [0,4]^2 with vertices at multiples of 1/2 and uv = (x,y):
  // every grid line runs along mesh edges, every grid point is a vertex, the border is on
  // grid lines. Exactly the 16 unit squares.
  std::vector<Vec2> interior = square_grid_points(0, 4, 8, false);
  for(double x = 0.5; x < 4; x += 1) // the border midpoints, now inside
    for(const Vec2& p : {Vec2(x, 0.25), Vec2(x, 3.75), Vec2(0.25, x), Vec2(3.75, x)}) interior.push_back(p);
  Mesh m = planar_mesh(square_border(0, 4, 4), interior);
  const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return xy(m, v); });
  Mesh q;
  const auto r = QL::extract_quad_mesh(m, uv, q);
  const Mesh_check c = check_mesh(q);
  expect_valid_disk(q, c);
  EXPECT_EQ(q.number_of_faces(), 16u);
  EXPECT_EQ(q.number_of_vertices(), 25u);
  EXPECT_EQ(c.sizes.at(4), 16u);
  EXPECT_EQ(r.interior_faces, 4u);
  EXPECT_EQ(r.grid_vertices, 9u);
  EXPECT_EQ(r.boundary_input_vertices, 0u); // every border vertex of the input is on a grid line
  expect_exact_cells(m, q, [](const Vec2& p) { return p; });
}

TEST(QuadExtraction, ExactCellsOnIrregularMeshesWithPlantedDegeneracies)
{
  // Convex domains with corners on grid points and half-integers; random interior points
  // plus points planted exactly on grid points, on grid lines and on grid lines through
  // edges' ends; layouts that put the border along grid lines, through grid points,
  // touching grid lines at a corner only (the diamond's corners), and in generic position.
  struct Case
  {
    std::vector<Vec2> border;
    Vec2 shift;
    double scale;
    int quarter_turns;
  };
  const std::vector<Vec2> diamond{Vec2(2, 0), Vec2(3, 1), Vec2(4, 2), Vec2(3, 3), Vec2(2, 4), Vec2(1, 3), Vec2(0, 2), Vec2(1, 1)};
  const std::vector<Vec2> hexagon{Vec2(0.5, 0), Vec2(3.5, 0), Vec2(4.5, 2), Vec2(3.5, 4), Vec2(0.5, 4), Vec2(-0.5, 2)};
  std::vector<Vec2> boxed = square_border(0, 4, 4);
  const std::vector<Case> cases{{diamond, Vec2(0, 0), 1, 0},   {diamond, Vec2(0.5, 0), 1, 0},
                                {diamond, Vec2(0.25, 0.5), 2, 1}, {hexagon, Vec2(0, 0), 1, 0},
                                {hexagon, Vec2(0, 0.5), 2, 3},  {boxed, Vec2(0.5, 0.5), 1, 0},
                                {boxed, Vec2(0.125, 0.375), 1.5, 2}, {hexagon, Vec2(0.3183098861837907, 0.2718281828459045), 2.2360679774997898, 0}};
  int index = 0;
  for(const Case& cs : cases)
  {
    SCOPED_TRACE("case " + std::to_string(index++));
    std::vector<Vec2> interior = random_points_in_convex(cs.border, 60, 11 + index, 0.05);
    // Planted: points that land on grid points and grid lines of this layout.
    for(double x = -1; x <= 5; x += 0.5)
      for(double y = -1; y <= 5; y += 0.5)
      {
        const Vec2 p(x, y);
        bool inside = true;
        for(std::size_t i = 0; i < cs.border.size() && inside; ++i)
        {
          const Vec2 a = cs.border[i], b = cs.border[(i + 1) % cs.border.size()];
          inside = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() > 1e-9;
        }
        if(inside && (int(2 * x + 3 * y) % 3 == 0)) interior.push_back(p);
      }
    Mesh m = planar_mesh(cs.border, interior);
    auto to_uv = [&](const Vec2& p) {
      Vec2 w = cs.scale * p;
      for(int r = 0; r < cs.quarter_turns; ++r) w = Vec2(-w.y(), w.x());
      return Vec2(w + cs.shift);
    };
    const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return to_uv(xy(m, v)); });
    Mesh q;
    const auto r = QL::extract_quad_mesh(m, uv, q, exact_border());
    const Mesh_check c = check_mesh(q);
    expect_valid_disk(q, c);
    EXPECT_EQ(r.merged_vertices, 0u);
    expect_exact_cells(m, q, to_uv);
  }
}

TEST(QuadExtraction, GridPointOnBorderVertexAndTangentLines)
{
  // A triangle domain whose corners are grid points, and a pentagon with a corner on a
  // grid point where the grid line only touches the domain: the faces are the exact cells.
  for(const std::vector<Vec2>& border :
      {std::vector<Vec2>{Vec2(0, 0), Vec2(3, 0), Vec2(0, 3)},
       std::vector<Vec2>{Vec2(1, 0), Vec2(3, 1.5), Vec2(2.5, 3), Vec2(0.5, 3), Vec2(0, 1.5)}})
  {
    Mesh m = planar_mesh(border, random_points_in_convex(border, 40, 5, 0.02));
    const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return xy(m, v); });
    Mesh q;
    QL::extract_quad_mesh(m, uv, q, exact_border());
    expect_valid_disk(q, check_mesh(q));
    expect_exact_cells(m, q, [](const Vec2& p) { return p; });
  }
}

TEST(QuadExtraction, RoundOffCoincidencesAtTheBorderAreMerged)
{
  // Border vertices that miss grid lines by 2^-40 go onto them; the exact predicates would
  // see distinct points, round-off would not. The quad mesh is the one of the exact square.
  const double e = std::ldexp(1.0, -40);
  {
    std::vector<Vec2> border{Vec2(0, 0), Vec2(1 - e, 0), Vec2(2, 0), Vec2(3, 0), Vec2(3, 1 + e), Vec2(3, 2 - e),
                             Vec2(3, 3), Vec2(2 + e, 3), Vec2(1, 3), Vec2(0, 3), Vec2(0, 2 + e), Vec2(0, 1)};
    std::vector<Vec2> interior = random_points_in_convex(border, 50, 3, 0.05);
    interior.push_back(Vec2(1 + e, 2 - e)); // and an interior vertex next to a grid point
    Mesh m = planar_mesh(border, interior);
    const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return xy(m, v); });
    Mesh q;
    const auto r = QL::extract_quad_mesh(m, uv, q, exact_border());
    const Mesh_check c = check_mesh(q);
    expect_valid_disk(q, c);
    EXPECT_EQ(r.snapped_border_vertices, 5u);
    EXPECT_EQ(q.number_of_faces(), 9u);
    EXPECT_EQ(c.sizes.at(4), 9u);
    EXPECT_GT(c.min_edge, 1e-3);
  }
  // A border edge that misses the grid point (1,1) by 3e-13 on either side: the two grid
  // lines cross it within round-off of the point; the crossings are merged into it, and the
  // sliver of the cell beyond collapses.
  for(double delta : {3e-13, -3e-13})
  {
    std::vector<Vec2> border{Vec2(0, 0), Vec2(1.7, 0), Vec2(1.7, 0.3 + delta), Vec2(0.3, 1.7), Vec2(0, 1.7)};
    Mesh m = planar_mesh(border, random_points_in_convex(border, 40, 4, 0.05));
    const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return xy(m, v); });
    Mesh q;
    const auto r = QL::extract_quad_mesh(m, uv, q, exact_border());
    const Mesh_check c = check_mesh(q);
    expect_valid_disk(q, c);
    EXPECT_GT(r.merged_vertices, 0u);
    EXPECT_EQ(q.number_of_faces(), 3u);
    EXPECT_GT(c.min_edge, 1e-3);
  }
}

TEST(QuadExtraction, BorderAlongAGridLineUpToRoundOff)
{
  // A border that follows a grid line except for round-off, as the layout makes of a border
  // that is a curvature line: its vertices alternate 1e-14 above and below v = 0. Without
  // care the grid line would cut sliver faces off the row below it.
  std::vector<Vec2> border;
  for(int i = 0; i < 8; ++i) border.push_back(Vec2(0.5 * i, (i % 2 ? 1 : -1) * 1e-14));
  for(const Vec2& p : {Vec2(4, 0), Vec2(4, 2), Vec2(4, 4), Vec2(2, 4), Vec2(0, 4), Vec2(0, 2)}) border.push_back(p);
  Mesh m = planar_mesh(border, random_points_in_convex({Vec2(0, 0), Vec2(4, 0), Vec2(4, 4), Vec2(0, 4)}, 80, 9, 0.05));
  const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return xy(m, v); });
  Mesh q;
  const auto r = QL::extract_quad_mesh(m, uv, q, exact_border());
  const Mesh_check c = check_mesh(q);
  expect_valid_disk(q, c);
  EXPECT_EQ(r.snapped_border_vertices, 8u);
  EXPECT_EQ(q.number_of_faces(), 16u);
  // Every face a whole unit cell (the bottom row with the border's midpoints as fifth vertices).
  for(face_descriptor f : q.faces())
  {
    double area = 0;
    for(halfedge_descriptor h : halfedges_around_face(q.halfedge(f), q))
    {
      const Vec2 a = xy(q, q.source(h)), b = xy(q, q.target(h));
      area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    EXPECT_NEAR(area, 1.0, 1e-12);
  }
  EXPECT_EQ(c.sizes.at(5), 4u);
  // Straight panels: the midpoints go, the 16 cells are quads.
  Mesh straight;
  const auto rs = QL::extract_quad_mesh(m, uv, straight);
  expect_valid_disk(straight, check_mesh(straight));
  EXPECT_EQ(straight.number_of_faces(), 16u);
  EXPECT_EQ(rs.faces_by_sides.at(4), 16u);
  EXPECT_EQ(rs.dropped_border_vertices, 4u);
}

/// The distance from `p` to the closed polygon `loop`.
double distance_to_loop(const Vec2& p, const std::vector<Vec2>& loop)
{
  double d = std::numeric_limits<double>::max();
  for(std::size_t i = 0; i < loop.size(); ++i)
  {
    const Vec2 a = loop[i], b = loop[(i + 1) % loop.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    d = std::min(d, (a + t * (b - a) - p).norm());
  }
  return d;
}

/// The border loop of a polygon mesh in the z = 0 plane, and the smallest face area.
std::vector<Vec2> border_loop(const Mesh& q)
{
  std::vector<Vec2> loop;
  for(halfedge_descriptor h : q.halfedges())
    if(q.is_border(h))
    {
      for(halfedge_descriptor g : halfedges_around_face(h, q)) loop.push_back(xy(q, q.target(g)));
      break;
    }
  return loop;
}
double smallest_face_area(const Mesh& q)
{
  double smallest = std::numeric_limits<double>::max();
  for(face_descriptor f : q.faces())
  {
    double area = 0;
    for(halfedge_descriptor h : halfedges_around_face(q.halfedge(f), q))
    {
      const Vec2 a = xy(q, q.source(h)), b = xy(q, q.target(h));
      area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    }
    smallest = std::min(smallest, area);
  }
  return smallest;
}

TEST(QuadExtraction, StraightBorderPanels)
{
  // Planar domains with uv = k R (x,y) + shift, so the grid spacing is 1/k everywhere: a
  // circle sampled by 512 vertices and a square with 40 collinear vertices per side, turned
  // against the grid. With straight panels the quad mesh's border is a chain of chords
  // between grid line crossings within the tolerance of the input border, the corners of the
  // square stay, and no short border edge or sliver face is left; the exact border has them.
  const QL::Quad_extraction_options straight;
  struct Case
  {
    std::string name;
    std::vector<Vec2> border;
    std::vector<Vec2> corners;
  };
  std::vector<Vec2> square = square_border(-1, 1, 40);
  const std::vector<Case> cases{{"circle", unit_circle(512), {}},
                                {"square", square, {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}}};
  for(const Case& cs : cases)
  {
    Mesh m = planar_mesh(cs.border, random_points_in_convex(cs.border, 1500, 17, 0.01));
    const double input_area = [&] {
      double a = 0;
      for(std::size_t i = 0; i < cs.border.size(); ++i)
      {
        const Vec2 p = cs.border[i], q = cs.border[(i + 1) % cs.border.size()];
        a += 0.5 * (p.x() * q.y() - p.y() * q.x());
      }
      return a;
    }();
    std::size_t exact_slivers = 0, exact_short = 0;
    int index = 0;
    for(const Vec2 shift : {Vec2(0.1, 0.2), Vec2(0.5, 0.5), Vec2(0.3183, 0.2718), Vec2(0.91, 0.07), Vec2(0.0, 0.61)})
    {
      SCOPED_TRACE(cs.name + " layout " + std::to_string(index++));
      const double k = 6.3 + 0.1 * index, angle = 0.3 * index, h = 1 / k;
      auto to_uv = [&](const Vec2& p) {
        return Vec2(k * Vec2(std::cos(angle) * p.x() - std::sin(angle) * p.y(), std::sin(angle) * p.x() + std::cos(angle) * p.y()) + shift);
      };
      const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return to_uv(xy(m, v)); });
      Mesh q, e;
      const auto r = QL::extract_quad_mesh(m, uv, q, straight);
      const auto re = QL::extract_quad_mesh(m, uv, e, exact_border());
      drop(m, uv);
      const Mesh_check c = check_mesh(q);
      expect_valid_disk(q, c);
      EXPECT_GT(r.dropped_border_vertices, 0u);
      EXPECT_LE(r.max_border_chord_deviation, straight.border_chord_tolerance);
      // Faces of at most five sides on the circle (a convex arc through a cell), and six on
      // the square (a corner besides); interior cells untouched.
      EXPECT_LE(c.sizes.rbegin()->first, cs.corners.empty() ? 5u : 6u);
      EXPECT_EQ(r.interior_non_quads, 0u);
      EXPECT_GE(r.quad_fraction(), re.quad_fraction());
      EXPECT_LE(r.faces, re.faces);
      // The border: every quad mesh border vertex on the input border or (a grid point that
      // took over a short edge) within min_border_edge of it; every input border vertex
      // within the tolerances of the quad mesh border.
      const std::vector<Vec2> loop = border_loop(q);
      std::size_t on_input = 0;
      for(const Vec2& p : loop)
      {
        const double d = distance_to_loop(p, cs.border);
        EXPECT_LE(d, straight.min_border_edge * h + 1e-12);
        if(d < 1e-12) ++on_input;
      }
      EXPECT_GT(on_input, loop.size() / 2);
      for(const Vec2& p : cs.border)
        EXPECT_LE(distance_to_loop(p, loop), std::max(straight.border_chord_tolerance, straight.min_border_edge) * h + 1e-12);
      // The corners of the square are vertices of the quad mesh, or a grid point within
      // min_border_edge took them over; nothing else of the input border is left off the grid.
      for(const Vec2& corner : cs.corners)
      {
        double nearest = std::numeric_limits<double>::max();
        for(const Vec2& p : loop) nearest = std::min(nearest, (p - corner).norm());
        EXPECT_LE(nearest, straight.min_border_edge * h + 1e-12);
      }
      EXPECT_LE(r.boundary_input_vertices, cs.corners.size());
      // No edge at the border shorter than min_border_edge, no sliver.
      double shortest = std::numeric_limits<double>::max();
      for(auto edge : q.edges())
      {
        const halfedge_descriptor g = q.halfedge(edge);
        if(!q.is_border(q.source(g)) && !q.is_border(q.target(g))) continue;
        shortest = std::min(shortest, (xy(q, q.source(g)) - xy(q, q.target(g))).norm());
      }
      EXPECT_GE(shortest, straight.min_border_edge * h * (1 - 1e-9));
      EXPECT_GE(smallest_face_area(q), 0.02 * h * h);
      const double exact_smallest = smallest_face_area(e);
      if(exact_smallest < 0.02 * h * h) ++exact_slivers;
      double exact_shortest = std::numeric_limits<double>::max();
      for(auto edge : e.edges())
      {
        const halfedge_descriptor g = e.halfedge(edge);
        if(e.is_border(g) || e.is_border(e.opposite(g)))
          exact_shortest = std::min(exact_shortest, (xy(e, e.source(g)) - xy(e, e.target(g))).norm());
      }
      if(exact_shortest < straight.min_border_edge * h) ++exact_short;
      // The area changes by at most the tolerances along the border.
      double area = 0;
      for(std::size_t i = 0; i < loop.size(); ++i)
        area += 0.5 * (loop[i].x() * loop[(i + 1) % loop.size()].y() - loop[i].y() * loop[(i + 1) % loop.size()].x());
      // chords: at most the tolerance times the perimeter; a collapse: at most
      // min_border_edge times the two edges it shortens.
      const double perimeter = cs.corners.empty() ? 2 * pi : 8.0;
      EXPECT_NEAR(std::abs(area), input_area,
                  straight.border_chord_tolerance * h * perimeter +
                    double(r.collapsed_border_edges) * straight.min_border_edge * h * 2 * h);
      std::cout << "[ figures  ] " << cs.name << " layout " << index << ": straight " << r.faces << " faces, "
                << 100 * r.quad_fraction() << "% quads, smallest face " << smallest_face_area(q) / (h * h)
                << " cells; exact " << re.faces << " faces, " << 100 * re.quad_fraction() << "% quads, smallest face "
                << exact_smallest / (h * h) << " cells\n";

      // The tolerances are relative to the grid spacing: the same panels at any scale.
      Mesh big = m;
      for(vertex_descriptor v : big.vertices()) big.point(v) = K::Point_3(1000 * big.point(v).x(), 1000 * big.point(v).y(), 0);
      const Uv_map big_uv = set_uv(big, [&](face_descriptor, vertex_descriptor v) { return to_uv(xy(m, v)); });
      Mesh qb;
      const auto rb = QL::extract_quad_mesh(big, big_uv, qb, straight);
      EXPECT_EQ(rb.faces_by_sides, r.faces_by_sides);
      EXPECT_EQ(rb.vertices, r.vertices);
    }
    // The layouts do cut slivers and short edges off the exact cells.
    EXPECT_GT(exact_slivers + exact_short, 0u);
  }
}

// ---------------------------------------------------------------------------------------
// Seams that are grid symmetries, and the layout's own symmetries.
// ---------------------------------------------------------------------------------------

TEST(QuadExtraction, SeamsThatAreGridSymmetriesAreSewn)
{
  // The disk cut along a chord, the lower half laid out in a chart turned by a multiple of
  // pi/2 and shifted by an integer vector: the same quad mesh as without the cut.
  const std::vector<Vec2> border = unit_circle(96);
  std::vector<Vec2> interior = random_points_in_convex(border, 900, 21, 0.02);
  std::vector<std::pair<Vec2, Vec2>> chord;
  for(int i = -10; i < 10; ++i) chord.push_back({Vec2(i / 10.0, 0), Vec2((i + 1) / 10.0, 0)});
  interior.erase(std::remove_if(interior.begin(), interior.end(), [](const Vec2& p) { return std::abs(p.y()) < 0.02; }),
                 interior.end());
  Mesh m = planar_mesh(border, interior, chord);
  const double k = 7.3;
  const Vec2 shift(0.37, -0.21);
  Mesh reference;
  {
    const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return Vec2(k * xy(m, v) + shift); });
    QL::extract_quad_mesh(m, uv, reference);
    drop(m, uv);
  }
  for(int turns = 0; turns < 4; ++turns)
  {
    SCOPED_TRACE("quarter turns " + std::to_string(turns));
    const Vec2 t(3 - turns, 2 * turns - 5);
    const Uv_map uv = set_uv(m, [&](face_descriptor f, vertex_descriptor v) {
      Vec2 w = k * xy(m, v) + shift;
      Vec2 centre(0, 0);
      for(vertex_descriptor x : vertices_around_face(m.halfedge(f), m)) centre += xy(m, x) / 3;
      if(centre.y() < 0)
      {
        for(int r = 0; r < turns; ++r) w = Vec2(-w.y(), w.x());
        w += t;
      }
      return w;
    });
    Mesh q;
    const auto r = QL::extract_quad_mesh(m, uv, q);
    EXPECT_EQ(r.seam_edges, turns == 0 && t == Vec2(0, 0) ? 0u : 20u);
    EXPECT_TRUE(r.cones.empty());
    expect_valid_disk(q, check_mesh(q));
    EXPECT_TRUE(same_quad_mesh(q, reference, 1e-12));
    drop(m, uv);
  }
}

TEST(QuadExtraction, NonSeamlessLayoutsAreRefused)
{
  std::vector<Vec2> border = square_border(-1, 1, 8);
  std::vector<std::pair<Vec2, Vec2>> chord;
  for(int i = -4; i < 4; ++i) chord.push_back({Vec2(i / 4.0, 0), Vec2((i + 1) / 4.0, 0)});
  Mesh m = planar_mesh(border, random_points_in_convex(border, 200, 2, 0.05), chord);
  auto centre_y = [&](face_descriptor f) {
    double y = 0;
    for(vertex_descriptor x : vertices_around_face(m.halfedge(f), m)) y += xy(m, x).y();
    return y;
  };
  // A translation by a non-integer vector across the chord.
  {
    const Uv_map uv = set_uv(m, [&](face_descriptor f, vertex_descriptor v) {
      return Vec2(5 * xy(m, v) + (centre_y(f) < 0 ? Vec2(0.5, 0) : Vec2(0, 0)));
    });
    Mesh q;
    try
    {
      QL::extract_quad_mesh(m, uv, q);
      ADD_FAILURE() << "a non-integer translation was accepted";
    }
    catch(const QL::Quad_extraction_error& e)
    {
      EXPECT_NE(std::string(e.what()).find("not seamless"), std::string::npos) << e.what();
    }
    EXPECT_EQ(q.number_of_vertices(), 0u);
    drop(m, uv);
  }
  // A mirrored (folded) layout.
  {
    const Uv_map uv = set_uv(m, [&](face_descriptor, vertex_descriptor v) { return Vec2(-5 * xy(m, v).x(), 5 * xy(m, v).y()); });
    Mesh q;
    EXPECT_THROW(QL::extract_quad_mesh(m, uv, q), QL::Quad_extraction_error);
    drop(m, uv);
  }
  // A rotation by an angle that is no multiple of pi/2.
  {
    const Uv_map uv = set_uv(m, [&](face_descriptor f, vertex_descriptor v) {
      Vec2 w = 5 * xy(m, v);
      if(centre_y(f) < 0) w = Vec2(std::cos(0.3) * w.x() - std::sin(0.3) * w.y(), std::sin(0.3) * w.x() + std::cos(0.3) * w.y());
      return w;
    });
    Mesh q;
    EXPECT_THROW(QL::extract_quad_mesh(m, uv, q), QL::Quad_extraction_error);
    drop(m, uv);
  }
}

TEST(QuadExtraction, FoldsInsideOneGridCellAreHarmlessAndOthersRefused)
{
  // A fold that no grid line meets leaves the quad mesh as it is; one that a grid line meets
  // is refused. The fold: an interior vertex mirrored across the opposite side of one of its
  // triangles.
  const std::vector<Vec2> border = square_border(-1, 1, 8);
  Mesh m = planar_mesh(border, random_points_in_convex(border, 400, 9, 0.02), {});
  const double k = 2.3;
  auto layout = [&](face_descriptor, vertex_descriptor v) { return Vec2(k * xy(m, v)); };
  Mesh reference;
  {
    const Uv_map uv = set_uv(m, layout);
    QL::extract_quad_mesh(m, uv, reference);
    drop(m, uv);
  }
  auto inside_one_cell = [](const std::vector<Vec2>& points) {
    for(int a = 0; a < 2; ++a)
      for(const Vec2& p : points)
        if(std::floor(p[a]) != std::floor(points[0][a]) || p[a] == std::floor(p[a])) return false;
    return true;
  };
  // The first interior vertex, mirrored, whose star (with its mirror image) lies inside one
  // cell (want_inside) or meets a grid line.
  auto mirrored_vertex = [&](bool want_inside, vertex_descriptor& moved, Vec2& image) {
    for(vertex_descriptor v : vertices(m))
    {
      if(is_border(v, m)) continue;
      const halfedge_descriptor h = m.halfedge(v);
      const Vec2 p = k * xy(m, v), a = k * xy(m, m.target(m.next(h))), b = k * xy(m, m.source(h));
      const Vec2 d = (b - a).normalized();
      const Vec2 mirror = 2 * (a + d * d.dot(p - a)) - p;
      std::vector<Vec2> star{p, mirror};
      for(vertex_descriptor w : vertices_around_target(h, m)) star.push_back(k * xy(m, w));
      if(inside_one_cell(star) == want_inside)
      {
        moved = v;
        image = mirror;
        return true;
      }
    }
    return false;
  };
  for(bool inside : {true, false})
  {
    SCOPED_TRACE(inside ? "a fold inside one cell" : "a fold across a grid line");
    vertex_descriptor moved;
    Vec2 image;
    ASSERT_TRUE(mirrored_vertex(inside, moved, image));
    const Uv_map uv = set_uv(m, [&](face_descriptor f, vertex_descriptor v) { return v == moved ? image : layout(f, v); });
    Mesh q;
    if(inside)
    {
      const auto r = QL::extract_quad_mesh(m, uv, q);
      EXPECT_GE(r.folded_triangles_inside_cells, 1u);
      EXPECT_TRUE(same_quad_mesh(q, reference, 1e-12));
    }
    else
    {
      try
      {
        QL::extract_quad_mesh(m, uv, q);
        ADD_FAILURE() << "a fold across a grid line was accepted";
      }
      catch(const QL::Quad_extraction_error& e)
      {
        EXPECT_NE(std::string(e.what()).find("is folded"), std::string::npos) << e.what();
      }
      EXPECT_EQ(q.number_of_vertices(), 0u);
    }
    drop(m, uv);
  }
}

// ---------------------------------------------------------------------------------------
// Cones: w = lambda z^p + w0 on a planar disk, p = 1/2 (angle pi) or 3/2 (angle 3 pi).
// ---------------------------------------------------------------------------------------

/// A disk of radius 1, graded towards the origin, with mesh edges along the whole real axis
/// (so that the cut can be put on either half).
Mesh graded_disk()
{
  const std::vector<Vec2> border = unit_circle(128);
  std::vector<Vec2> interior;
  std::vector<std::pair<Vec2, Vec2>> axis;
  const int rings = 16;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  std::vector<double> radius{0};
  for(int m = 1; m < rings; ++m) radius.push_back(std::pow(double(m) / rings, 1.6));
  radius.push_back(1);
  for(int m = 1; m < rings; ++m)
  {
    const double r = radius[std::size_t(m)], dr = r - radius[std::size_t(m) - 1];
    const int count = std::max(12, 2 * int(std::lround(pi * r / dr)));
    for(int i = 0; i < count; ++i)
    {
      if(i == 0 || 2 * i == count) continue; // the axis points are added below
      const double a = 2 * pi * (i + jitter(rng)) / count;
      interior.push_back(r * Vec2(std::cos(a), std::sin(a)));
    }
  }
  interior.push_back(Vec2(0, 0));
  for(int s : {-1, 1})
    for(int m = 0; m < rings; ++m)
    {
      const Vec2 a(s * radius[std::size_t(m)], 0), b(s * radius[std::size_t(m) + 1], 0);
      axis.push_back({a, b});
      if(m > 0) interior.push_back(a);
    }
  return planar_mesh(border, interior, axis);
}

/// The corner uv of the cone map with the cut on the negative (cut_angle = pi) or positive
/// (cut_angle = 0) real axis: the argument of a corner is taken within pi of its face's
/// centre, measured from the cut.
Uv_map cone_layout(Mesh& m, double power, double lambda, Vec2 w0, double cut_angle, bool round_to_dyadic = true)
{
  // Rounding to multiples of 2^-40 makes the two sides of the cut exact images of each other
  // and puts cut edges that should lie on a grid line exactly on it.
  auto rounded = [round_to_dyadic](const Vec2& p) {
    if(!round_to_dyadic) return p;
    const double q = std::ldexp(1.0, -40);
    return Vec2(std::round(p.x() / q) * q, std::round(p.y() / q) * q);
  };
  return set_uv(m, [&, power, lambda, w0, cut_angle, rounded](face_descriptor f, vertex_descriptor v) {
    Vec2 centre(0, 0);
    for(vertex_descriptor x : vertices_around_face(m.halfedge(f), m)) centre += xy(m, x) / 3;
    auto arg_from_cut = [cut_angle](const Vec2& p) {
      double a = std::atan2(p.y(), p.x()) - cut_angle - pi; // in (-2 pi, 0]
      while(a <= -pi) a += 2 * pi;
      while(a > pi) a -= 2 * pi;
      return a; // in (-pi, pi], zero opposite the cut
    };
    const Vec2 p = xy(m, v);
    if(p.norm() == 0) return w0;
    const double ac = arg_from_cut(centre);
    double a = arg_from_cut(p);
    if(a - ac > pi) a -= 2 * pi;
    if(a - ac < -pi) a += 2 * pi;
    const double angle = power * (a + cut_angle + pi), r = lambda * std::pow(p.norm(), power);
    return rounded(Vec2(w0 + r * Vec2(std::cos(angle), std::sin(angle))));
  });
}

struct Cone_case
{
  const char* name;
  double power;
  Vec2 w0;
  bool at_vertex;
  std::size_t valence_or_sides;
  std::size_t interior_non_quads;  // faces other than quads away from the border
  std::size_t irregular_vertices;  // interior vertices of valence other than 4
};

TEST(QuadExtraction, ConesGiveTheirFacesAndCutsAreSewn)
{
  Mesh m = graded_disk();
  const double lambda = 9.1;
  // A +pi cone at an edge midpoint: a triangle and a valence-3 vertex (the segment from
  // the cone to the grid point folds onto itself); at a grid point: a valence-2 vertex.
  // A -pi cone at a cell centre: a hexagon; at a grid point: a valence-6 vertex; at an
  // edge midpoint: a valence-3 vertex with three pentagons.
  const std::vector<Cone_case> cases{
    {"+pi at a grid edge midpoint", 0.5, Vec2(3.5, -2), false, 3, 1, 1},
    {"+pi at a grid point", 0.5, Vec2(3, -2), true, 2, 0, 1},
    {"-pi at a cell centre", 1.5, Vec2(-1.5, 0.5), false, 6, 1, 0},
    {"-pi at a grid point", 1.5, Vec2(2, 1), true, 6, 0, 1},
    {"-pi at a grid edge midpoint", 1.5, Vec2(2, 1.5), true, 3, 3, 1},
  };
  for(const Cone_case& cs : cases)
  for(const bool exact : {true, false})
  {
    SCOPED_TRACE(std::string(cs.name) + (exact ? ", exact border" : ", straight border panels"));
    Mesh q[2];
    for(int cut = 0; cut < 2; ++cut)
    {
      const Uv_map uv = cone_layout(m, cs.power, lambda, cs.w0, cut == 0 ? pi : 0.0);
      const auto r = QL::extract_quad_mesh(m, uv, q[cut], exact ? exact_border() : QL::Quad_extraction_options());
      drop(m, uv);
      const Mesh_check c = check_mesh(q[cut]);
      expect_valid_disk(q[cut], c);
      ASSERT_EQ(r.cones.size(), 1u);
      EXPECT_EQ(r.cones[0].curvature_over_pi, cs.power < 1 ? 1.0 : -1.0);
      EXPECT_EQ(r.cones[0].is_quad_mesh_vertex, cs.at_vertex);
      EXPECT_EQ(r.cones[0].valence_or_sides, cs.valence_or_sides);
      EXPECT_FALSE(r.cones[0].at_border);
      EXPECT_GT(r.seam_edges, 10u);
      // No T-junction and no unsewn cut: one border loop, on the input border; the only
      // interior irregularity is the cone's.
      if(exact)
        for(vertex_descriptor v : q[cut].vertices())
          if(q[cut].is_border(v)) EXPECT_NEAR(xy(q[cut], v).norm(), 1.0, 1e-3);
      EXPECT_EQ(r.interior_non_quads, cs.interior_non_quads);
      EXPECT_EQ(c.interior_vertices_not_valence_4, cs.irregular_vertices);
      if(cs.power < 1 && !cs.at_vertex) EXPECT_GE(r.slit_segments, 1u);
    }
    // The quad mesh of the map does not depend on where the cut is.
    EXPECT_TRUE(same_quad_mesh(q[0], q[1], 1e-9));
  }
}

TEST(QuadExtraction, PlusPiConeAtACellCentreIsRefused)
{
  Mesh m = graded_disk();
  const Uv_map uv = cone_layout(m, 0.5, 9.1, Vec2(0.5, 0.5), pi);
  Mesh q;
  try
  {
    QL::extract_quad_mesh(m, uv, q);
    ADD_FAILURE() << "a two-sided face was made";
  }
  catch(const QL::Quad_extraction_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("cell centre"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Isothermic reference surfaces with their exact isothermic coordinates.
// ---------------------------------------------------------------------------------------

TEST(QuadExtraction, IsothermicSurfacesFollowPrincipalDirections)
{
  for(const std::string& name : Reference_surfaces::isothermic_surface_names())
  {
    SCOPED_TRACE(name);
    const Reference_surfaces::Surface S = Reference_surfaces::make_surface(name);
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, 3000);
    Mesh m = to_mesh(ref);
    const double k = std::sqrt(1000 / parameter_area(ref)); // about 1000 cells
    const Isothermic_layout L = isothermic_layout(m, ref, S, k, Vec2(0.2718281828, 0.3141592654));
    const AABB_tree tree(faces(m).first, faces(m).second, m);
    for(bool projective : {true, false})
    {
      SCOPED_TRACE(projective ? "projective" : "affine");
      Mesh q;
      QL::Quad_extraction_options options;
      options.lifting = projective ? QL::Lifting::projective : QL::Lifting::affine;
      const auto r = QL::extract_quad_mesh(m, L.uv, L.log_scale, q, options);
      const Mesh_check c = check_mesh(q);
      expect_valid_disk(q, c);
      EXPECT_EQ(r.interior_non_quads, 0u);
      EXPECT_EQ(c.interior_vertices_not_valence_4, 0u);
      EXPECT_GE(r.quad_fraction(), 0.85);
      const double distance = max_distance_to_surface(q, tree) / ref.bbox_diagonal();
      EXPECT_LE(distance, 1e-6);
      const auto deviation = principal_deviation(q, m, tree, ref, S);
      EXPECT_LE(deviation.first, 1.0);
      std::cout << "[ figures  ] " << name << (projective ? " projective" : " affine") << ": " << r.faces << " faces, "
                << 100 * r.quad_fraction() << "% quads, " << r.trimmed_faces << " trimmed, distance/diagonal "
                << distance << ", principal deviation mean " << deviation.first << " max " << deviation.second
                << " deg, min edge/mean " << c.min_edge / c.mean_edge << ", " << r.seconds << " s\n";
    }
  }
}

TEST(QuadExtraction, IsothermicSurfacesWithThePackagesLayout)
{
  // The layout computed by Quasiisothermic_parameterization from the exact curvature line
  // angles (no cones on these surfaces), at its default scale of about 1000 cells.
  for(const std::string name : {"enneper", "catenoid-polygon", "torus"})
  {
    SCOPED_TRACE(name);
    const Reference_surfaces::Surface S = Reference_surfaces::make_surface(name);
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, 3000);
    Mesh m = to_mesh(ref);
    auto dmax = m.add_property_map<vertex_descriptor, K::Vector_3>("v:dmax").first;
    for(vertex_descriptor v : m.vertices())
    {
      const Vec3& d = ref.frames[std::size_t(v)].dmax;
      dmax[v] = K::Vector_3(d.x(), d.y(), d.z());
    }
    auto alpha = m.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
    QL::compute_curvature_line_angles(m, dmax, alpha);
    Uv_map uv = m.add_property_map<halfedge_descriptor, K::Point_2>("h:uv").first;
    Scale_map log_scale = m.add_property_map<vertex_descriptor, double>("v:log_scale").first;
    auto seam = m.add_property_map<Mesh::Edge_index, bool>("e:seam").first;
    QL::Parameterization_options options;
    options.cells = 1000;
    QL::Quasiisothermic_parameterization<Mesh>(options).parameterize(m, alpha, {}, uv, log_scale, seam);
    Mesh q;
    const auto r = QL::extract_quad_mesh(m, uv, log_scale, q);
    const Mesh_check c = check_mesh(q);
    expect_valid_disk(q, c);
    EXPECT_EQ(r.interior_non_quads, 0u);
    EXPECT_GE(r.quad_fraction(), 0.85);
    const AABB_tree tree(faces(m).first, faces(m).second, m);
    const double distance = max_distance_to_surface(q, tree) / ref.bbox_diagonal();
    EXPECT_LE(distance, 1e-6);
    const auto deviation = principal_deviation(q, m, tree, ref, S);
    EXPECT_LE(deviation.first, 1.0);
    std::cout << "[ figures  ] " << name << " with the package's layout: " << r.faces << " faces, "
              << 100 * r.quad_fraction() << "% quads, distance/diagonal " << distance << ", principal deviation mean "
              << deviation.first << " max " << deviation.second << " deg, " << r.seconds << " s\n";
  }
}

TEST(QuadExtraction, FaceCountScalesWithTheInverseSquareOfTheSpacing)
{
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface("enneper");
  const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, 3000);
  Mesh m = to_mesh(ref);
  const double k0 = std::sqrt(1000 / parameter_area(ref));
  std::vector<double> x, y;
  for(double f : {0.5, 1.0, 2.0, 4.0})
  {
    const Isothermic_layout L = isothermic_layout(m, ref, S, f * k0, Vec2(0.1, 0.7));
    Mesh q;
    const auto r = QL::extract_quad_mesh(m, L.uv, L.log_scale, q);
    expect_valid_disk(q, check_mesh(q));
    // spacing H is proportional to 1/k
    x.push_back(std::log(1 / (f * k0)));
    y.push_back(std::log(double(r.faces)));
    std::cout << "[ figures  ] spacing factor " << 1 / f << ": " << r.faces << " faces (" << r.interior_faces
              << " whole cells)\n";
    drop(m, L.uv);
    drop(m, L.log_scale);
  }
  const double slope = (y.back() - y.front()) / (x.back() - x.front());
  std::cout << "[ figures  ] faces ~ H^" << slope << '\n';
  EXPECT_NEAR(slope, -2.0, 0.12);
}

TEST(QuadExtraction, RefinementKeepsCombinatoricsAndConverges)
{
  // A polygon domain keeps the same border polygon at every resolution, so the grid meets it
  // identically: the same cells, grid points and crossings; the vertices converge to the
  // exact surface points X(s,t) of the grid.
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface("enneper-polygon");
  const double k = 12.3;
  const Vec2 shift(0.3183098862, 0.1414213562);
  std::vector<double> error, spacing;
  std::size_t face_count = 0, grid = 0, crossings = 0, whole = 0;
  for(int n : {750, 3000, 12000})
  {
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, n);
    Mesh m = to_mesh(ref);
    const Isothermic_layout L = isothermic_layout(m, ref, S, k, shift);
    Mesh q;
    const auto r = QL::extract_quad_mesh(m, L.uv, L.log_scale, q);
    expect_valid_disk(q, check_mesh(q));
    if(face_count == 0)
    {
      face_count = r.faces;
      grid = r.grid_vertices;
      crossings = r.boundary_crossings;
      whole = r.interior_faces;
    }
    EXPECT_EQ(r.faces, face_count);
    EXPECT_EQ(r.grid_vertices, grid);
    EXPECT_EQ(r.boundary_crossings, crossings);
    EXPECT_EQ(r.interior_faces, whole);
    // Interior grid vertices against the exact surface at their grid point.
    const AABB_tree tree(faces(m).first, faces(m).second, m);
    double worst = 0;
    for(vertex_descriptor v : q.vertices())
    {
      if(q.is_border(v)) continue;
      const Vec2 st = parameters_at(m, tree, ref, q.point(v));
      const Vec2 g = k * st + shift;
      const Vec2 exact_st = (Vec2(std::round(g.x()), std::round(g.y())) - shift) / k;
      worst = std::max(worst, (xyz(q.point(v)) - S.position(exact_st.x(), exact_st.y())).norm());
    }
    error.push_back(worst);
    spacing.push_back(ref.mean_edge_length());
    std::cout << "[ figures  ] " << n << " input vertices: " << r.faces << " faces, max vertex error " << worst
              << " (mean input edge " << ref.mean_edge_length() << ")\n";
  }
  const double order = std::log(error.front() / error.back()) / std::log(spacing.front() / spacing.back());
  std::cout << "[ figures  ] convergence order " << order << '\n';
  EXPECT_GT(order, 1.6);
}

TEST(QuadExtraction, InvariantUnderReindexingGridSymmetriesAndRigidMotions)
{
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface("catenoid");
  Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, 1500);
  const double k = 9.7;
  const Vec2 shift(0.123, 0.456);
  Mesh m = to_mesh(ref);
  const Isothermic_layout L = isothermic_layout(m, ref, S, k, shift);
  Mesh reference;
  QL::extract_quad_mesh(m, L.uv, L.log_scale, reference);

  // Integer shifts and quarter turns of the layout map the grid to itself.
  for(int turns = 0; turns < 4; ++turns)
  {
    Mesh m2 = to_mesh(ref);
    Vec2 s = shift;
    for(int r = 0; r < turns; ++r) s = Vec2(-s.y(), s.x());
    const Isothermic_layout L2 = isothermic_layout(m2, ref, S, k, s + Vec2(4, -7), turns);
    Mesh q;
    QL::extract_quad_mesh(m2, L2.uv, L2.log_scale, q);
    EXPECT_TRUE(same_quad_mesh(q, reference, 1e-12)) << turns << " quarter turns";
  }
  // Re-indexed input: vertices and faces in reversed order.
  {
    Reference_surfaces::Reference_mesh permuted = ref;
    const std::size_t n = ref.points.size();
    for(std::size_t i = 0; i < n; ++i)
    {
      permuted.points[n - 1 - i] = ref.points[i];
      permuted.parameters[n - 1 - i] = ref.parameters[i];
    }
    permuted.triangles.clear();
    for(auto it = ref.triangles.rbegin(); it != ref.triangles.rend(); ++it)
      permuted.triangles.push_back({{int(n) - 1 - (*it)[1], int(n) - 1 - (*it)[2], int(n) - 1 - (*it)[0]}});
    Mesh m2 = to_mesh(permuted);
    const Isothermic_layout L2 = isothermic_layout(m2, permuted, S, k, shift);
    Mesh q;
    QL::extract_quad_mesh(m2, L2.uv, L2.log_scale, q);
    EXPECT_TRUE(same_quad_mesh(q, reference, 1e-12));
  }
  // A rigid motion of the input moves the quad mesh with it.
  {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const Vec3 t(3, -1, 2);
    Reference_surfaces::Reference_mesh moved = ref;
    for(Vec3& p : moved.points) p = R * p + t;
    Mesh m2 = to_mesh(moved);
    const Isothermic_layout L2 = isothermic_layout(m2, ref, S, k, shift);
    Mesh q;
    QL::extract_quad_mesh(m2, L2.uv, L2.log_scale, q);
    Mesh back = q;
    for(vertex_descriptor v : back.vertices())
    {
      const Vec3 p = R.transpose() * (xyz(back.point(v)) - t);
      back.point(v) = K::Point_3(p.x(), p.y(), p.z());
    }
    EXPECT_TRUE(same_quad_mesh(back, reference, 1e-12));
  }
}

TEST(QuadExtraction, OtherGraphTypes)
{
  // Polyhedron_3 in and out: the same quad mesh as with Surface_mesh.
  using Polyhedron = CGAL::Polyhedron_3<K>;
  const Reference_surfaces::Surface S = Reference_surfaces::make_surface("torus-polygon");
  const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, 800);
  Mesh m = to_mesh(ref);
  const double k = 6.1;
  const Isothermic_layout L = isothermic_layout(m, ref, S, k, Vec2(0.5, 0.25));
  Mesh expected;
  QL::extract_quad_mesh(m, L.uv, L.log_scale, expected);

  Polyhedron P;
  Reference_surfaces::copy_to_polygon_mesh(ref, P);
  std::map<Polyhedron::Halfedge_handle, K::Point_2> uv_values;
  std::map<Polyhedron::Vertex_handle, double> scale_values;
  std::map<Polyhedron::Vertex_handle, std::size_t> index;
  std::size_t i = 0;
  for(auto v : vertices(P)) index[v] = i++;
  for(auto h : halfedges(P))
    if(!is_border(h, P))
    {
      const Vec2 p = k * ref.parameters[index[target(h, P)]] + Vec2(0.5, 0.25);
      uv_values[h] = K::Point_2(p.x(), p.y());
    }
  for(auto v : vertices(P))
  {
    const Vec2 st = ref.parameters[index[v]];
    scale_values[v] = std::log(k / S.evaluate(st.x(), st.y()).Xs.norm());
  }
  Polyhedron out;
  const auto r = QL::extract_quad_mesh(P, boost::make_assoc_property_map(uv_values), boost::make_assoc_property_map(scale_values), out);
  EXPECT_TRUE(out.is_valid());
  EXPECT_EQ(r.faces, expected.number_of_faces());
  Mesh copy;
  CGAL::copy_face_graph(out, copy);
  EXPECT_TRUE(same_quad_mesh(copy, expected, 1e-12));
}

/// Checks of a quad mesh of the pipeline against the exact surface: validity, Euler
/// characteristic 1, quad fraction, non-quads away from the border only next to cones,
/// distance to the input, deviation from the exact principal directions.
struct Pipeline_figures
{
  std::size_t faces = 0;
  double quad_fraction = 0, distance = 0, mean_deviation = 0, max_deviation = 0, min_edge = 0;
  double mean_deviation_away_from_cones = 0; // edges farther than two mean edge lengths from every cone
  std::size_t interior_non_quads = 0, far_from_cones = 0;
};

Pipeline_figures check_pipeline_quads(const Mesh& q, const Mesh& input, const Reference_surfaces::Reference_mesh& ref,
                                      const Reference_surfaces::Surface& S, const std::vector<Vec3>& cone_points)
{
  Pipeline_figures out;
  const Mesh_check c = check_mesh(q);
  expect_valid_disk(q, c);
  out.faces = q.number_of_faces();
  out.quad_fraction = c.sizes.count(4) ? double(c.sizes.at(4)) / double(q.number_of_faces()) : 0.0;
  out.min_edge = c.min_edge / c.mean_edge;
  for(face_descriptor f : q.faces())
  {
    std::vector<Vec3> corners;
    bool border = false;
    for(halfedge_descriptor h : halfedges_around_face(q.halfedge(f), q))
    {
      corners.push_back(xyz(q.point(q.target(h))));
      border = border || q.is_border(q.target(h));
    }
    if(border || corners.size() == 4) continue;
    ++out.interior_non_quads;
    Vec3 centre(0, 0, 0);
    double size = 0;
    for(std::size_t i = 0; i < corners.size(); ++i)
    {
      centre += corners[i] / double(corners.size());
      size = std::max(size, (corners[i] - corners[(i + 1) % corners.size()]).norm());
    }
    double nearest = std::numeric_limits<double>::max();
    for(const Vec3& p : cone_points) nearest = std::min(nearest, (p - centre).norm());
    if(nearest > 1.5 * size) ++out.far_from_cones;
  }
  const AABB_tree tree(faces(input).first, faces(input).second, input);
  out.distance = max_distance_to_surface(q, tree) / ref.bbox_diagonal();
  const auto deviation = principal_deviation(q, input, tree, ref, S);
  out.mean_deviation = deviation.first;
  out.max_deviation = deviation.second;
  out.mean_deviation_away_from_cones = principal_deviation(q, input, tree, ref, S, cone_points, 2 * c.mean_edge).first;
  return out;
}

TEST(QuadExtraction, QuadricsAndRoofThroughThePipelineWithCones)
{
  // The pipeline with the exact principal directions, at the default spacing, up to the
  // remesh stage: the criteria of the quad mesh on surfaces with umbilics. The cones are the
  // ones the pipeline finds (two lemons on the quadrics; two lemons and two stars on the
  // roof), or the vertices nearest to the exact umbilics.
  for(const std::string name : {"paraboloid", "ellipsoid", "roof"})
  {
    const Reference_surfaces::Surface S = Reference_surfaces::make_surface(name);
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, 3000);
    for(const bool cones_at_umbilics : {false, true})
    {
      SCOPED_TRACE(name + (cones_at_umbilics ? " with cones at the exact umbilics" : " with the cones the pipeline finds"));
      Mesh m = to_mesh(ref);
      auto dmax = m.add_property_map<vertex_descriptor, K::Vector_3>("v:exact_dmax").first;
      auto dmin = m.add_property_map<vertex_descriptor, K::Vector_3>("v:exact_dmin").first;
      auto kmax = m.add_property_map<vertex_descriptor, double>("v:exact_kmax").first;
      auto kmin = m.add_property_map<vertex_descriptor, double>("v:exact_kmin").first;
      for(vertex_descriptor v : m.vertices())
      {
        const auto& fr = ref.frames[std::size_t(v)];
        dmax[v] = K::Vector_3(fr.dmax.x(), fr.dmax.y(), fr.dmax.z());
        dmin[v] = K::Vector_3(fr.dmin.x(), fr.dmin.y(), fr.dmin.z());
        kmax[v] = fr.kmax;
        kmin[v] = fr.kmin;
      }
      QL::Quasiisothermic_mesh_layout<Mesh> layout(m);
      layout.set_principal_curvatures(kmax, kmin, dmax, dmin);
      QL::Quasiisothermic_layout_options options;
      options.last_stage = QL::Pipeline_stage::remesh;
      if(cones_at_umbilics)
      {
        options.cones = QL::Cone_choice::given;
        std::vector<QL::Cone<vertex_descriptor>> cones;
        for(const auto& u : ref.umbilics)
        {
          std::size_t best = 0;
          for(std::size_t i = 0; i < ref.parameters.size(); ++i)
            if((ref.parameters[i] - u.st).norm() < (ref.parameters[best] - u.st).norm()) best = i;
          cones.push_back({vertex_descriptor(Mesh::size_type(best)), u.twice_index});
        }
        layout.set_cones(cones);
      }
      const auto& report = layout.compute(options);
      std::vector<Vec3> cone_points;
      for(const auto& c : layout.cones()) cone_points.push_back(xyz(m.point(c.vertex)));
      EXPECT_EQ(layout.cones().size(), name == "roof" ? 4u : 2u);
      // Placing a cone at an umbilic may insert a vertex into `m`; the same surface with the
      // vertices of `ref` is what the figures are taken on.
      const Mesh reference_mesh = to_mesh(ref);
      const Pipeline_figures f = check_pipeline_quads(layout.quad_mesh(), reference_mesh, ref, S, cone_points);
      const double modulus = report.modulus.mean * 180 / pi;
      EXPECT_GE(f.faces, 300u);
      EXPECT_LE(f.faces, 5000u);
      EXPECT_GE(f.quad_fraction, 0.85);
      EXPECT_EQ(f.far_from_cones, 0u);
      EXPECT_LE(f.interior_non_quads, 3 * layout.cones().size());
      EXPECT_LE(f.distance, 1e-6);
      // The quadrics meet the 6 degree target. The roof does not (7.5 degrees, 6.4 away from
      // the cones): its layout's modulus is 4.7 degrees per input edge with these cones, and
      // the grid lines cannot follow the curvature lines better than the layout does; the
      // bound guards what is reached.
      EXPECT_LE(f.mean_deviation, name == "roof" ? 8.0 : 6.0);
      std::cout << "[ figures  ] " << name << " (exact directions, " << (cones_at_umbilics ? "umbilic" : "found")
                << " cones " << layout.cones().size() << ", default spacing): " << f.faces << " faces, " << 100 * f.quad_fraction << "% quads, "
                << f.interior_non_quads << " interior non-quads, distance/diagonal " << f.distance
                << ", principal deviation mean " << f.mean_deviation << " max " << f.max_deviation
                << " deg, mean farther than two edges from the cones " << f.mean_deviation_away_from_cones
                << " deg (layout modulus mean " << modulus << " deg), min edge/mean " << f.min_edge << '\n';
    }
  }
}

TEST(QuadExtraction, BundledMeshesThroughQisoWithEstimatedDirections)
{
  // qiso as a user runs it (estimated curvature, automatic cones, default spacing) on the
  // bundled meshes, which are reference meshes of 3000 vertices: the quad mesh against the
  // exact surface.
  const std::filesystem::path dir =
    std::filesystem::temp_directory_path() / ("qiso_test_remesh_bundled_" + std::to_string(::getpid()));
  for(const std::string name : {"enneper", "paraboloid", "ellipsoid", "roof"})
  {
    SCOPED_TRACE(name);
    const Reference_surfaces::Surface S = Reference_surfaces::make_surface(name);
    const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh(S, 3000);
    const std::string off = std::string(QISO_SOURCE_DIR) + "/examples/Quasiisothermic_layout/data/" + name + ".off";
    Mesh m;
    ASSERT_TRUE(CGAL::IO::read_polygon_mesh(off, m));
    ASSERT_EQ(m.number_of_vertices(), ref.points.size());
    double mismatch = 0;
    for(vertex_descriptor v : m.vertices()) mismatch = std::max(mismatch, (xyz(m.point(v)) - ref.points[std::size_t(v)]).norm());
    ASSERT_LE(mismatch, 1e-9 * ref.bbox_diagonal()) << "the bundled mesh is not the reference mesh";
    const std::string command = std::string("\"") + QISO_EXECUTABLE + "\" \"" + off + "\" --stage remesh --quiet -o \"" +
                                dir.string() + "\"";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    Mesh q;
    ASSERT_TRUE(CGAL::IO::read_polygon_mesh((dir / "quads.obj").string(), q));
    // The cones by their vertices in layout.obj: the input's, then those inserted at umbilics.
    std::vector<Vec3> layout_points;
    std::ifstream layout(dir / "layout.obj");
    for(std::string line; std::getline(layout, line);)
    {
      std::istringstream ss(line);
      std::string tag;
      Vec3 x;
      if(ss >> tag && tag == "v" && ss >> x.x() >> x.y() >> x.z()) layout_points.push_back(x);
    }
    ASSERT_GE(layout_points.size(), ref.points.size());
    std::vector<Vec3> cone_points;
    std::ifstream cones(dir / "cones.txt");
    for(std::string line; std::getline(cones, line);)
    {
      std::istringstream ss(line);
      std::size_t vertex;
      if(line.empty() || line[0] == '#' || !(ss >> vertex)) continue;
      ASSERT_LT(vertex, layout_points.size());
      cone_points.push_back(layout_points[vertex]);
    }
    const Pipeline_figures f = check_pipeline_quads(q, m, ref, S, cone_points);
    // The layout's modulus against the estimated directions, from report.json.
    std::ifstream report(dir / "report.json");
    const std::string json((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
    const std::size_t at = json.find("\"mean\":", json.find("\"modulus\": {"));
    ASSERT_NE(at, std::string::npos);
    const double modulus = std::stod(json.substr(at + 7)) * 180 / pi;
    EXPECT_GE(f.quad_fraction, 0.85);
    EXPECT_EQ(f.far_from_cones, 0u);
    EXPECT_LE(f.distance, 1e-6);
    // As with the exact directions: the roof misses the 6 degree target by its layout's modulus.
    EXPECT_LE(f.mean_deviation, name == "roof" ? 8.0 : 6.0);
    std::cout << "[ figures  ] " << name << " (estimated directions, " << cone_points.size() << " cones, default spacing): "
              << f.faces << " faces, " << 100 * f.quad_fraction << "% quads, " << f.interior_non_quads
              << " interior non-quads, distance/diagonal " << f.distance << ", principal deviation mean "
              << f.mean_deviation << " max " << f.max_deviation << " deg, mean farther than two edges from the cones "
              << f.mean_deviation_away_from_cones << " deg (layout modulus against the estimated directions "
              << modulus << " deg), min edge/mean " << f.min_edge << '\n';
    std::filesystem::remove_all(dir);
  }
}

// ---------------------------------------------------------------------------------------
// The projective lifting.
// ---------------------------------------------------------------------------------------

TEST(QuadExtraction, ProjectiveLiftingPreservesCircumcircles)
{
  // A surface triangle, its conformally equivalent layout triangle (lengths
  // exp((u_i+u_j)/2) l_ij), and points on the layout's circumcircle: lifted with the
  // homogeneous weights exp(-u) they land on the surface triangle's circumcircle. The
  // weights exp(-u/2) do not: the test tells the two apart.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(-1, 1);
  for(int trial = 0; trial < 20; ++trial)
  {
    const std::array<Vec3, 3> P{{Vec3(uni(rng), uni(rng), uni(rng)), Vec3(2 + uni(rng), uni(rng), uni(rng)),
                                 Vec3(uni(rng), 2 + uni(rng), uni(rng))}};
    const std::array<double, 3> u{{uni(rng), uni(rng), uni(rng)}};
    auto len = [&](int i, int j) { return std::exp(0.5 * (u[std::size_t(i)] + u[std::size_t(j)])) * (P[std::size_t(i)] - P[std::size_t(j)]).norm(); };
    // Layout triangle with those lengths.
    const double c = len(0, 1), b = len(0, 2), a = len(1, 2);
    if(a + b <= c || a + c <= b || b + c <= a) continue;
    const double x = (b * b + c * c - a * a) / (2 * c);
    const std::array<Vec2, 3> T{{Vec2(0, 0), Vec2(c, 0), Vec2(x, std::sqrt(std::max(0.0, b * b - x * x)))}};
    // Circumcircle of T.
    auto circumcentre2 = [](const std::array<Vec2, 3>& t) {
      const Vec2 b = t[1] - t[0], c = t[2] - t[0];
      const double d = 2 * (b.x() * c.y() - b.y() * c.x());
      return Vec2(t[0] + Vec2(c.y() * b.squaredNorm() - b.y() * c.squaredNorm(), b.x() * c.squaredNorm() - c.x() * b.squaredNorm()) / d);
    };
    const Vec2 o = circumcentre2(T);
    const double rho = (T[0] - o).norm();
    const Vec3 n = (P[1] - P[0]).cross(P[2] - P[0]);
    const Vec3 e1 = (P[1] - P[0]).normalized(), e2 = n.normalized().cross(e1);
    std::array<Vec2, 3> flat;
    for(int i = 0; i < 3; ++i) flat[std::size_t(i)] = Vec2((P[std::size_t(i)] - P[0]).dot(e1), (P[std::size_t(i)] - P[0]).dot(e2));
    const Vec2 o3 = circumcentre2(flat);
    const double rho3 = (flat[0] - o3).norm();
    double worst_half = 0, worst_full = 0;
    for(int s = 0; s < 12; ++s)
    {
      const Vec2 y = o + rho * Vec2(std::cos(0.5 + s), std::sin(0.5 + s));
      // Unclamped layout barycentric coordinates of y.
      auto cross = [](const Vec2& p, const Vec2& q) { return p.x() * q.y() - p.y() * q.x(); };
      const double area = cross(T[1] - T[0], T[2] - T[0]);
      const std::array<double, 3> beta{{cross(T[1] - y, T[2] - y) / area, cross(T[2] - y, T[0] - y) / area, cross(T[0] - y, T[1] - y) / area}};
      for(int convention = 0; convention < 2; ++convention)
      {
        std::array<double, 3> uu = u;
        if(convention == 1)
          for(double& w : uu) w *= 0.5; // weights exp(-u/2)
        const std::array<double, 3> bs = QL::internal::quad_extraction::projective_surface_barycentric<3>(beta, uu);
        const Vec2 p = bs[0] * flat[0] + bs[1] * flat[1] + bs[2] * flat[2];
        const double off = std::abs((p - o3).norm() - rho3) / rho3;
        (convention == 0 ? worst_half : worst_full) = std::max(convention == 0 ? worst_half : worst_full, off);
      }
    }
    EXPECT_LT(worst_half, 1e-9);
    EXPECT_GT(worst_full, 1e-3);
  }
}

// ---------------------------------------------------------------------------------------
// The remesh stage of qiso.
// ---------------------------------------------------------------------------------------

TEST(QuadExtraction, QisoRemeshStageFromTheCommandLine)
{
  // The whole pipeline up to the remesh stage on the bundled Enneper patch (no cones).
  const std::filesystem::path dir =
    std::filesystem::temp_directory_path() / ("qiso_test_remesh_cli_" + std::to_string(::getpid()));
  const std::string command = std::string("\"") + QISO_EXECUTABLE + "\" \"" + QISO_SOURCE_DIR +
                              "/examples/Quasiisothermic_layout/data/enneper.off\" --stage remesh --quiet -o \"" +
                              dir.string() + "\"";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream report(dir / "report.json");
  std::stringstream text;
  text << report.rdbuf();
  const std::string json = text.str();
  for(const char* key : {"\"remesh\"", "\"faces_by_sides\"", "\"quad_fraction\"", "\"mean_quad_edge_length\"",
                         "\"in_mean_input_edge_lengths\"", "\"trimmed_faces\"", "\"boundary_crossings\"",
                         "\"euler_characteristic\": 1"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  Mesh q;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh((dir / "quads.obj").string(), q));
  const Mesh_check c = check_mesh(q);
  expect_valid_disk(q, c);
  EXPECT_GE(double(c.sizes.at(4)) / double(q.number_of_faces()), 0.85);
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------------------
// The seamless correction before the extraction: its linear algebra through every kind of
// solver traits model, and the log scale factors refitted to a layout.
// ---------------------------------------------------------------------------------------

/// A reference surface with its exact curvature line angles, parameterized with `cones`.
struct Parameterized_surface
{
  Mesh mesh;
  Uv_map uv;
  Scale_map log_scale;
  Mesh::Property_map<Mesh::Edge_index, bool> seam;
  std::vector<QL::Cone<vertex_descriptor>> cones;
  QL::Parameterization_report report;

  std::vector<K::Point_2> corners() const
  {
    std::vector<K::Point_2> c;
    for(halfedge_descriptor h : mesh.halfedges())
      if(!mesh.is_border(h)) c.push_back(uv[h]);
    return c;
  }
  void set_corners(const std::vector<K::Point_2>& c)
  {
    std::size_t i = 0;
    for(halfedge_descriptor h : mesh.halfedges())
      if(!mesh.is_border(h)) uv[h] = c[i++];
  }
};

/// The parameterization of `ref`, with cones at the vertices nearest to its exact umbilics
/// when `with_cones`.
std::unique_ptr<Parameterized_surface> parameterize_reference(const Reference_surfaces::Reference_mesh& ref, bool with_cones)
{
  auto p = std::make_unique<Parameterized_surface>();
  p->mesh = to_mesh(ref);
  auto dmax = p->mesh.add_property_map<vertex_descriptor, K::Vector_3>("v:dmax").first;
  for(vertex_descriptor v : p->mesh.vertices())
  {
    const Vec3& d = ref.frames[std::size_t(v)].dmax;
    dmax[v] = K::Vector_3(d.x(), d.y(), d.z());
  }
  auto alpha = p->mesh.add_property_map<Mesh::Edge_index, double>("e:alpha").first;
  QL::compute_curvature_line_angles(p->mesh, dmax, alpha);
  if(with_cones)
    for(const auto& u : ref.umbilics)
    {
      std::size_t nearest = 0;
      for(std::size_t i = 0; i < ref.parameters.size(); ++i)
        if((ref.parameters[i] - u.st).norm() < (ref.parameters[nearest] - u.st).norm()) nearest = i;
      p->cones.push_back({vertex_descriptor(Mesh::size_type(nearest)), u.twice_index});
    }
  p->uv = p->mesh.add_property_map<halfedge_descriptor, K::Point_2>("h:uv").first;
  p->log_scale = p->mesh.add_property_map<vertex_descriptor, double>("v:log_scale", 0).first;
  p->seam = p->mesh.add_property_map<Mesh::Edge_index, bool>("e:seam", false).first;
  p->report =
    QL::Quasiisothermic_parameterization<Mesh>().parameterize(p->mesh, alpha, p->cones, p->uv, p->log_scale, p->seam);
  return p;
}

/// A model of `SparseLinearAlgebraWithFactorTraits_d` that is none of the package's own:
/// Eigen's simplicial LDL^T through `CGAL::Eigen_solver_traits`, counting its calls (in
/// counters that its copies share); with `fail`, every factorization fails.
struct Counting_solver_traits
{
  using Base = CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<CGAL::Eigen_sparse_matrix<double>::EigenType>>;
  using Matrix = Base::Matrix;
  using Vector = Base::Vector;
  using NT = Base::NT;
  struct Counts
  {
    std::size_t factorizations = 0, solves = 0;
  };

  bool factor(const Matrix& A, NT& D)
  {
    ++counts->factorizations;
    return !fail && base.factor(A, D);
  }
  bool linear_solver(const Vector& B, Vector& X)
  {
    ++counts->solves;
    return base.linear_solver(B, X);
  }
  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D) { return factor(A, D) && linear_solver(B, X); }

  Base base;
  std::shared_ptr<Counts> counts = std::make_shared<Counts>();
  bool fail = false;
};

TEST(SeamlessCorrection, EveryKindOfSolverTraitsGivesTheSameLayout)
{
  // The paraboloid with its two lemons: the package's CHOLMOD model (the default), its Eigen
  // simplicial models, CGAL's Eigen_solver_traits and a model of the concept that is none
  // of these give the same corrected layout.
  const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh("paraboloid", 2000);
  const auto p = parameterize_reference(ref, true);
  ASSERT_EQ(p->cones.size(), 2u);
  const std::vector<K::Point_2> input = p->corners();
  auto correct = [&](auto solver_traits) {
    p->set_corners(input);
    const QL::Seamless_layout_report s =
      QL::make_seamless(p->mesh, p->uv, p->seam, p->cones, QL::Seamless_layout_parameters(),
                        CGAL::parameters::sparse_linear_solver(solver_traits));
    EXPECT_EQ(s.cones, 2u);
    EXPECT_LE(s.max_seam_defect, 1e-9);
    EXPECT_LE(s.max_cone_offset, 1e-9);
    EXPECT_GT(s.max_displacement, 1e-3); // the input is not seamless: the correction moves it
    return p->corners();
  };
  const std::vector<K::Point_2> reference = correct(QL::Default_sparse_cholesky_solver_traits());
  Counting_solver_traits counting;
  const std::vector<std::pair<std::string, std::vector<K::Point_2>>> layouts = {
    {"Simplicial_ldlt_solver_traits", correct(QL::Simplicial_ldlt_solver_traits())},
    {"Sparse_cholesky_solver_traits<SimplicialLLT>",
     correct(QL::Sparse_cholesky_solver_traits<Eigen::SimplicialLLT<Eigen::SparseMatrix<double>>>())},
    {"Eigen_solver_traits<SimplicialLDLT>",
     correct(CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<CGAL::Eigen_sparse_matrix<double>::EigenType>>())},
    {"a model of the concept", correct(counting)}};
  for(const auto& [name, layout] : layouts)
  {
    double difference = 0;
    for(std::size_t i = 0; i < layout.size(); ++i)
      difference = std::max({difference, std::abs(layout[i].x() - reference[i].x()),
                             std::abs(layout[i].y() - reference[i].y())});
    EXPECT_LE(difference, 1e-8) << name;
    std::cout << "[ solvers  ] " << name << ": largest difference to the default model " << difference << " grid units\n";
  }
  // The model of the concept factorizes once per solve round and solves one right side at a
  // time: at least the minimiser and the responses to the four cone coordinates.
  EXPECT_GE(counting.counts->factorizations, 1u);
  EXPECT_GE(counting.counts->solves, 5 * counting.counts->factorizations);
}

TEST(SeamlessCorrection, AFailingFactorizationIsReportedAndLeavesTheLayout)
{
  const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh("paraboloid", 1000);
  const auto p = parameterize_reference(ref, true);
  const std::vector<K::Point_2> input = p->corners();
  Counting_solver_traits failing;
  failing.fail = true;
  EXPECT_THROW(QL::make_seamless(p->mesh, p->uv, p->seam, p->cones, QL::Seamless_layout_parameters(),
                                 CGAL::parameters::sparse_linear_solver(failing)),
               QL::Seamless_layout_error);
  EXPECT_EQ(failing.counts->factorizations, 1u);
  EXPECT_TRUE(p->corners() == input);
}

TEST(SeamlessCorrection, RefittedLogScaleOfAConformalLayout)
{
  // The torus patch needs no cones: its layout is the conformal map of the metric
  // e^{(u_i+u_j)/2} l_ij, which the fit recovers on every edge, from any start.
  const Reference_surfaces::Reference_mesh ref = Reference_surfaces::make_reference_mesh("torus", 1500);
  const auto p = parameterize_reference(ref, false);
  ASSERT_EQ(p->report.conformal.intrinsic_flips, 0u); // the relation holds on the mesh's own edges
  std::vector<double> exact;
  for(vertex_descriptor v : p->mesh.vertices()) exact.push_back(p->log_scale[v]);
  auto fitted = p->mesh.add_property_map<vertex_descriptor, double>("v:fitted", 0).first;
  auto largest_difference = [&](double shift) {
    double d = 0;
    for(vertex_descriptor v : p->mesh.vertices()) d = std::max(d, std::abs(fitted[v] - exact[std::size_t(v)] - shift));
    return d;
  };
  const double rms = QL::refit_log_scale(p->mesh, p->uv, fitted);
  EXPECT_LE(rms, 1e-10);
  EXPECT_LE(largest_difference(0), 1e-10);
  std::cout << "[ refit    ] torus: rms " << rms << ", largest difference to the conformal factors "
            << largest_difference(0) << '\n';

  // The layout scaled by s: every u shifts by log s. Also with a start that conjugate
  // gradients cannot use, which leaves the fit to a factorization with the solver traits.
  const std::vector<K::Point_2> input = p->corners();
  const double s = 3.7;
  std::vector<K::Point_2> scaled;
  for(const K::Point_2& c : input) scaled.emplace_back(s * c.x(), s * c.y());
  p->set_corners(scaled);
  for(vertex_descriptor v : p->mesh.vertices()) fitted[v] = 0;
  EXPECT_LE(QL::refit_log_scale(p->mesh, p->uv, fitted), 1e-10);
  EXPECT_LE(largest_difference(std::log(s)), 1e-10);
  Counting_solver_traits counting;
  for(vertex_descriptor v : p->mesh.vertices()) fitted[v] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_LE(QL::refit_log_scale(p->mesh, p->uv, fitted, CGAL::parameters::sparse_linear_solver(counting)), 1e-10);
  EXPECT_EQ(counting.counts->factorizations, 1u);
  EXPECT_LE(largest_difference(std::log(s)), 1e-10);

  // The surface's own point map is the default one; another one changes the lengths l_ij:
  // the surface scaled by 2 halves every scale factor.
  auto doubled = p->mesh.add_property_map<vertex_descriptor, K::Point_3>("v:doubled").first;
  for(vertex_descriptor v : p->mesh.vertices())
    doubled[v] = CGAL::ORIGIN + 2 * (p->mesh.point(v) - CGAL::ORIGIN);
  EXPECT_LE(QL::refit_log_scale(p->mesh, p->uv, fitted, CGAL::parameters::vertex_point_map(doubled)), 1e-10);
  EXPECT_LE(largest_difference(std::log(s / 2)), 1e-10);
}

} // namespace

