// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The flat, integer-indexed view of a triangle mesh that the numerical kernels of the
// package run on: the topology (corners, sides, edges, vertex stars) and the points in
// double precision, built once from any FaceListGraph. It holds no descriptors, so that
// code on it is not templated on the mesh; `Indexed_triangle_mesh_descriptors` maps its
// elements back to those of the mesh it was built from.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INDEXED_TRIANGLE_MESH_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INDEXED_TRIANGLE_MESH_H

#include <CGAL/Named_function_parameters.h>
#include <CGAL/assertions.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// How the vertices of an `Indexed_triangle_mesh` are numbered.
enum class Vertex_order
{
  /// vertex i is the vertex of index i in the vertex index map
  input,
  /// along a Morton (Z-order) curve of the points, so that the vertices of a neighbourhood
  /// are close in memory (the curvature estimators visit hundreds of them per vertex)
  morton
};

/// A triangle mesh as arrays.
///
/// Faces are numbered by the face index map, edges as `for_each_edge_with_id()` says,
/// vertices as `Vertex_order` says. Side `k` of face `f`, the side with id `3 f + k`, is
/// the `k`-th halfedge of the face (`halfedge(f)`, then `next`): it runs from corner
/// `k + 2` to corner `k` (mod 3) and lies opposite corner `k + 1`. Corner `k` of face `f`
/// has the id `3 f + k` too, that of the side that ends at it.
struct Indexed_triangle_mesh
{
  std::vector<Eigen::Vector3d> points;    ///< per vertex
  std::vector<int> input_vertex;          ///< per vertex: its index in the vertex index map
  std::vector<int> vertex_of_input;       ///< the inverse permutation
  std::vector<char> on_border;            ///< per vertex: whether a border edge ends there

  std::vector<std::array<int, 3>> corner_vertex; ///< the vertex of corner k of face f
  std::vector<std::array<int, 3>> side_edge;     ///< the edge of side k of face f

  /// The two sides of every edge. Side 0 is the one of `halfedge(e)`, unless that is a
  /// border halfedge: then it is the other one, so that side 1 is -1 exactly on the border.
  std::vector<std::array<int, 2>> edge_sides;
  /// The ends of every edge: the source and target of its side 0.
  std::vector<std::array<int, 2>> edge_vertices;

  /// The star of vertex v, counterclockwise (the orientation of the faces): entries
  /// `star_offsets[v] .. star_offsets[v + 1]`, entry j with the edge `star_edges[j]` from v to
  /// `star_vertices[j]`, and `star_corners[j]` the corner of v in the face between that edge
  /// and the next entry's. At a border vertex the star is a fan that starts at the outgoing
  /// border edge (the border walked with the surface on the left) and ends at the incoming
  /// one, whose entry has no corner (-1); a vertex on several fans has them one after the
  /// other.
  std::vector<int> star_offsets, star_vertices, star_edges, star_corners;

  double mean_edge_length = 0;

  std::size_t number_of_vertices() const { return points.size(); }
  std::size_t number_of_edges() const { return edge_sides.size(); }
  std::size_t number_of_faces() const { return corner_vertex.size(); }

  int edge_of(int side) const { return side_edge[std::size_t(side / 3)][std::size_t(side % 3)]; }
  int source_of(int side) const { return corner_vertex[std::size_t(side / 3)][std::size_t((side + 2) % 3)]; }
  int target_of(int side) const { return corner_vertex[std::size_t(side / 3)][std::size_t(side % 3)]; }
  /// The side across the edge of `side`, -1 on the border.
  int opposite_side(int side) const
  {
    const std::array<int, 2>& s = edge_sides[std::size_t(edge_of(side))];
    return s[0] == side ? s[1] : s[0];
  }
  /// The face across side k of f, -1 on the border.
  int face_across(int f, int k) const
  {
    const int o = opposite_side(3 * f + k);
    return o < 0 ? -1 : o / 3;
  }
  /// The edge opposite corner k of f.
  int edge_opposite(int f, int k) const { return side_edge[std::size_t(f)][std::size_t((k + 2) % 3)]; }
  bool is_border_edge(int e) const { return edge_sides[std::size_t(e)][1] < 0; }

  /// Twice the area of face f times its unit normal.
  Eigen::Vector3d face_area_normal(int f) const
  {
    const std::array<int, 3>& c = corner_vertex[std::size_t(f)];
    const Eigen::Vector3d& a = points[std::size_t(c[2])];
    return (points[std::size_t(c[0])] - a).cross(points[std::size_t(c[1])] - a);
  }

  /// The unit normal at v: the area-weighted mean of the normals of its faces (zero when
  /// they have no area).
  Eigen::Vector3d vertex_normal(int v) const
  {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for(int j = star_offsets[std::size_t(v)]; j < star_offsets[std::size_t(v) + 1]; ++j)
      if(star_corners[std::size_t(j)] >= 0) n += face_area_normal(star_corners[std::size_t(j)] / 3);
    const double length = n.norm();
    return length > 0 ? Eigen::Vector3d(n / length) : n;
  }

  /// Fills the stars and the border flags from the faces and edges.
  /// \throws std::invalid_argument when the corners of a vertex do not form fans (the mesh
  ///         is not a manifold there)
  void build_stars()
  {
    const std::size_t nv = number_of_vertices(), nc = 3 * number_of_faces();
    // Every corner adds an entry; every fan adds one more, for its incoming border edge.
    // A fan starts at the corner whose outgoing side (side k + 1) is on the border.
    auto outgoing_on_border = [&](int c) { return opposite_side(3 * (c / 3) + (c + 1) % 3) < 0; };
    star_offsets.assign(nv + 1, 0);
    on_border.assign(nv, 0);
    for(int c = 0; c < int(nc); ++c)
    {
      const int v = target_of(c);
      star_offsets[std::size_t(v) + 1] += outgoing_on_border(c) ? 2 : 1;
      if(outgoing_on_border(c)) on_border[std::size_t(v)] = 1;
    }
    for(std::size_t v = 0; v < nv; ++v) star_offsets[v + 1] += star_offsets[v];
    star_vertices.resize(std::size_t(star_offsets[nv]));
    star_edges.resize(star_vertices.size());
    star_corners.resize(star_vertices.size());
    std::vector<int> fill(star_offsets.begin(), star_offsets.end() - 1);
    std::vector<char> visited(nc, 0);
    // Walks from corner `start` counterclockwise: across the side into the corner (side c)
    // to the corner of the same vertex in the next face, until the border or `start`.
    // Several fans of one vertex are told apart by their ends; a closed star must be alone.
    auto walk = [&](int start, bool fan) {
      const int v = target_of(start);
      if(!fan && fill[std::size_t(v)] != star_offsets[std::size_t(v)])
        throw std::invalid_argument("the faces around vertex " + std::to_string(v) +
                                    " are not one fan (the mesh is not a manifold there)");
      for(int c = start;;)
      {
        if(visited[std::size_t(c)])
          throw std::invalid_argument("the faces around vertex " + std::to_string(v) + " are not a fan");
        visited[std::size_t(c)] = 1;
        const int f = c / 3, k = c % 3, out = 3 * f + (k + 1) % 3;
        const int j = fill[std::size_t(v)]++;
        star_vertices[std::size_t(j)] = target_of(out);
        star_edges[std::size_t(j)] = edge_of(out);
        star_corners[std::size_t(j)] = c;
        const int across = opposite_side(c);
        if(across < 0)
        {
          const int end = fill[std::size_t(v)]++;
          star_vertices[std::size_t(end)] = source_of(c);
          star_edges[std::size_t(end)] = edge_of(c);
          star_corners[std::size_t(end)] = -1;
          return;
        }
        // The side across runs from v: its source, corner position + 2, is v.
        c = 3 * (across / 3) + (across % 3 + 2) % 3;
        if(c == start) return;
      }
    };
    for(int c = 0; c < int(nc); ++c)
      if(outgoing_on_border(c)) walk(c, true);
    for(int c = 0; c < int(nc); ++c)
      if(!visited[std::size_t(c)]) walk(c, false);
  }
};

/// The permutation that sorts `points` along a Morton (Z-order) curve of their bounding
/// box, ties broken by index.
inline std::vector<int> morton_order(const std::vector<Eigen::Vector3d>& points)
{
  std::vector<int> order(points.size());
  for(std::size_t i = 0; i < points.size(); ++i) order[i] = int(i);
  if(points.empty()) return order;
  Eigen::Vector3d lo = points[0], hi = points[0];
  for(const Eigen::Vector3d& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max((hi - lo).maxCoeff(), std::numeric_limits<double>::min());
  auto spread = [](std::uint64_t x) { // 21 bits -> every third of 63 bits
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::vector<std::uint64_t> code(points.size());
  for(std::size_t i = 0; i < points.size(); ++i)
  {
    const Eigen::Vector3d q = (points[i] - lo) / extent * double((1 << 21) - 1);
    code[i] = spread(std::uint64_t(q.x())) | spread(std::uint64_t(q.y())) << 1 | spread(std::uint64_t(q.z())) << 2;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return code[a] != code[b] ? code[a] < code[b] : a < b; });
  return order;
}

/// Calls `f(e, i)` for every edge e of `tm` with its id i in an index: its value in the
/// `edge_index_map` of `np`, or else its position in `edges(tm)`. (The default edge index
/// map of a graph may not be usable: CGAL 5.5's for `Polyhedron_3` needs halfedge ids.)
template <class TriangleMesh, class NamedParameters, class Function>
void for_each_edge_with_id(const TriangleMesh& tm, const NamedParameters& np, const Function& f)
{
  std::size_t position = 0;
  for(auto e : edges(tm))
  {
    if constexpr(parameters::is_default_parameter<NamedParameters, internal_np::edge_index_t>::value)
      f(e, position++);
    else
      f(e, std::size_t(get(parameters::get_parameter(np, internal_np::edge_index), e)));
  }
}

/// Builds the index of `tm`.
///
/// \tparam NamedParameters optional `vertex_point_map`, `vertex_index_map`,
///         `edge_index_map` and `face_index_map` (edges without an edge index map are
///         numbered as `for_each_edge_with_id()` says)
///
/// \pre every index map numbers its elements from 0 to their number minus one
/// \throws std::invalid_argument when a face is not a triangle or the mesh is not a
///         manifold at a vertex; std::length_error when the mesh has too many elements for
///         `int` ids
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Indexed_triangle_mesh make_indexed_triangle_mesh(const TriangleMesh& tm,
                                                 const NamedParameters& np = parameters::default_values(),
                                                 Vertex_order order = Vertex_order::input)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  const auto vim = CGAL::get_initialized_vertex_index_map(tm, np);
  const auto fim = CGAL::get_initialized_face_index_map(tm, np);
  const std::size_t nv = num_vertices(tm), ne = num_edges(tm), nf = num_faces(tm);
  const std::size_t largest = std::size_t(std::numeric_limits<int>::max());
  if(nv >= largest || 2 * ne >= largest || 3 * nf >= largest)
    throw std::length_error("the mesh has too many elements for the integer ids of its index");

  Indexed_triangle_mesh m;
  m.points.resize(nv);
  for(auto v : vertices(tm))
  {
    CGAL_precondition(std::size_t(get(vim, v)) < nv);
    const auto& p = get(vpm, v);
    m.points[std::size_t(get(vim, v))] =
      Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  if(order == Vertex_order::morton)
  {
    m.input_vertex = morton_order(m.points);
    std::vector<Eigen::Vector3d> sorted(nv);
    for(std::size_t i = 0; i < nv; ++i) sorted[i] = m.points[std::size_t(m.input_vertex[i])];
    m.points.swap(sorted);
  }
  else
  {
    m.input_vertex.resize(nv);
    for(std::size_t i = 0; i < nv; ++i) m.input_vertex[i] = int(i);
  }
  m.vertex_of_input.resize(nv);
  for(std::size_t i = 0; i < nv; ++i) m.vertex_of_input[std::size_t(m.input_vertex[i])] = int(i);

  m.corner_vertex.resize(nf);
  for(auto f : faces(tm))
  {
    const std::size_t fi = std::size_t(get(fim, f));
    CGAL_precondition(fi < nf);
    const halfedge_descriptor h[3] = {halfedge(f, tm), next(halfedge(f, tm), tm), next(next(halfedge(f, tm), tm), tm)};
    if(next(h[2], tm) != h[0])
    {
      std::size_t sides = 3;
      for(halfedge_descriptor g = next(h[2], tm); g != h[0]; g = next(g, tm)) ++sides;
      throw std::invalid_argument("the mesh has a face with " + std::to_string(sides) + " sides; it needs triangles");
    }
    for(std::size_t k = 0; k < 3; ++k)
      m.corner_vertex[fi][k] = m.vertex_of_input[std::size_t(get(vim, target(h[k], tm)))];
  }

  // The side of a halfedge: its face and its position after halfedge(face); -1 on the border.
  auto side_of = [&](halfedge_descriptor g) {
    if(is_border(g, tm)) return -1;
    const auto f = face(g, tm);
    const halfedge_descriptor first = halfedge(f, tm);
    return 3 * int(get(fim, f)) + (g == first ? 0 : g == next(first, tm) ? 1 : 2);
  };
  m.side_edge.resize(nf);
  m.edge_sides.resize(ne);
  m.edge_vertices.resize(ne);
  double total_length = 0;
  for_each_edge_with_id(tm, np, [&](auto e, std::size_t ei) {
    CGAL_precondition(ei < ne);
    const halfedge_descriptor h = halfedge(e, tm);
    std::array<int, 2> s{side_of(h), side_of(opposite(h, tm))};
    if(s[0] < 0) std::swap(s[0], s[1]);
    m.edge_sides[ei] = s;
    for(int side : s)
      if(side >= 0) m.side_edge[std::size_t(side / 3)][std::size_t(side % 3)] = int(ei);
    m.edge_vertices[ei] = s[0] >= 0 ? std::array<int, 2>{m.source_of(s[0]), m.target_of(s[0])}
                                    : std::array<int, 2>{m.vertex_of_input[std::size_t(get(vim, source(h, tm)))],
                                                         m.vertex_of_input[std::size_t(get(vim, target(h, tm)))]};
    const std::array<int, 2>& ends = m.edge_vertices[ei];
    total_length += (m.points[std::size_t(ends[1])] - m.points[std::size_t(ends[0])]).norm();
  });
  m.mean_edge_length = ne > 0 ? total_length / double(ne) : 0;
  m.build_stars();
  return m;
}

/// The descriptors of the elements of an `Indexed_triangle_mesh` in the mesh it was built
/// from, by their ids in the index.
template <class TriangleMesh>
struct Indexed_triangle_mesh_descriptors
{
  using Graph_traits = boost::graph_traits<TriangleMesh>;

  std::vector<typename Graph_traits::vertex_descriptor> vertex_handles;
  std::vector<typename Graph_traits::edge_descriptor> edge_handles;
  std::vector<typename Graph_traits::face_descriptor> face_handles;
  std::vector<typename Graph_traits::halfedge_descriptor> side_halfedges; ///< the halfedge of every side

  /// The descriptors of `mesh`, which `make_indexed_triangle_mesh()` built from `tm` with the
  /// index maps of `np`.
  template <class NamedParameters = parameters::Default_named_parameters>
  Indexed_triangle_mesh_descriptors(const TriangleMesh& tm, const Indexed_triangle_mesh& mesh,
                                    const NamedParameters& np = parameters::default_values())
  {
    const auto vim = CGAL::get_initialized_vertex_index_map(tm, np);
    const auto fim = CGAL::get_initialized_face_index_map(tm, np);
    vertex_handles.resize(mesh.number_of_vertices());
    for(auto v : vertices(tm)) vertex_handles[std::size_t(mesh.vertex_of_input[std::size_t(get(vim, v))])] = v;
    edge_handles.resize(mesh.number_of_edges());
    for_each_edge_with_id(tm, np, [&](auto e, std::size_t i) { edge_handles[i] = e; });
    face_handles.resize(mesh.number_of_faces());
    side_halfedges.resize(3 * mesh.number_of_faces());
    for(auto f : faces(tm))
    {
      const std::size_t fi = std::size_t(get(fim, f));
      face_handles[fi] = f;
      auto h = halfedge(f, tm);
      for(std::size_t k = 0; k < 3; ++k, h = next(h, tm)) side_halfedges[3 * fi + k] = h;
    }
  }
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INDEXED_TRIANGLE_MESH_H
