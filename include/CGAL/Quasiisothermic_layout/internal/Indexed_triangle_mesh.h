// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A flat, index-based copy of a triangle mesh (points in double precision, triangles,
// vertex adjacency, edges with their faces and dihedral angles) and the gathering of
// vertex neighbourhoods on it: k-rings and the connected part of a Euclidean ball.
// The curvature estimators visit hundreds of neighbours per vertex; on contiguous arrays
// this is several times faster than through the graph interface.

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INDEXED_TRIANGLE_MESH_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INDEXED_TRIANGLE_MESH_H

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

using Index = std::uint32_t;
constexpr Index no_index = std::numeric_limits<Index>::max();

/// The index-based copy of an oriented triangle mesh. Its vertices are stored in the
/// order of a space-filling curve, so that neighbourhoods are close in memory;
/// `input_index` maps them back to the indices of the input vertex index map.
struct Indexed_triangle_mesh
{
  std::vector<Index> input_index;     // internal vertex -> input vertex index
  std::vector<Index> internal_index;  // input vertex index -> internal vertex
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<Index, 3>> triangles; // oriented as the input faces
  std::vector<std::array<Index, 3>> triangle_edges; // edge of side k: (corner k, corner k+1)

  // Vertex adjacency in compressed rows: the neighbours of v are
  // neighbours[neighbour_offsets[v] .. neighbour_offsets[v + 1]).
  std::vector<Index> neighbour_offsets, neighbours;
  // Triangles around each vertex, in the same layout.
  std::vector<Index> triangle_offsets, vertex_triangles;

  // Edges in the iteration order of edges(tm): endpoints (source, target of halfedge(e)),
  // the face on the left of source -> target and the one on the right (no_index on the
  // border).
  std::vector<std::array<Index, 2>> edge_vertices;
  std::vector<std::array<Index, 2>> edge_faces;

  std::vector<char> on_border; // per vertex
  double mean_edge_length = 0;

  std::size_t number_of_vertices() const { return points.size(); }
  std::size_t number_of_edges() const { return edge_vertices.size(); }

  Eigen::Vector3d triangle_area_normal(Index t) const // |n| = twice the area
  {
    const auto& c = triangles[t];
    return (points[c[1]] - points[c[0]]).cross(points[c[2]] - points[c[0]]);
  }

  /// Unit normal at `v`: the area-weighted mean of the normals of its triangles.
  Eigen::Vector3d vertex_normal(Index v) const
  {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for(Index k = triangle_offsets[v]; k < triangle_offsets[v + 1]; ++k) n += triangle_area_normal(vertex_triangles[k]);
    const double length = n.norm();
    return length > 0 ? Eigen::Vector3d(n / length) : n;
  }

  /// Signed dihedral angle at edge `e`: positive where the surface bends towards its
  /// normal (the face orientation), zero on the border.
  double dihedral_angle(std::size_t e) const
  {
    const auto& f = edge_faces[e];
    if(f[0] == no_index || f[1] == no_index) return 0;
    const Eigen::Vector3d n0 = triangle_area_normal(f[0]).normalized();
    const Eigen::Vector3d n1 = triangle_area_normal(f[1]).normalized();
    const Eigen::Vector3d along = (points[edge_vertices[e][1]] - points[edge_vertices[e][0]]).normalized();
    return std::atan2(-n0.cross(n1).dot(along), n0.dot(n1));
  }
};

/// The permutation that sorts `points` along a Morton (Z-order) curve of their bounding
/// box, ties broken by index.
inline std::vector<Index> morton_order(const std::vector<Eigen::Vector3d>& points)
{
  std::vector<Index> order(points.size());
  for(Index i = 0; i < Index(points.size()); ++i) order[i] = i;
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
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return code[a] != code[b] ? code[a] < code[b] : a < b; });
  return order;
}

/// Builds the indexed copy. Vertex i of the copy is the vertex whose index in `vim` is i;
/// the mesh must be a triangle mesh (every face a triangle).
template <class TriangleMesh, class VertexPointMap, class VertexIndexMap>
Indexed_triangle_mesh make_indexed_triangle_mesh(const TriangleMesh& tm, VertexPointMap vpm, VertexIndexMap vim)
{
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  Indexed_triangle_mesh m;
  const std::size_t nv = num_vertices(tm);
  if(nv >= std::size_t(no_index)) throw std::length_error("curvature estimation: too many vertices for 32-bit indices");
  std::vector<Eigen::Vector3d> input_points(nv);
  for(auto v : vertices(tm))
  {
    const auto& p = get(vpm, v);
    input_points[get(vim, v)] = Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  m.input_index = morton_order(input_points);
  m.internal_index.resize(nv);
  m.points.resize(nv);
  for(Index i = 0; i < Index(nv); ++i)
  {
    m.internal_index[m.input_index[i]] = i;
    m.points[i] = input_points[m.input_index[i]];
  }
  auto index_of = [&](auto v) { return m.internal_index[get(vim, v)]; };

  // Faces in iteration order, and the face of every non-border halfedge.
  const auto him = CGAL::get_initialized_halfedge_index_map(tm);
  std::vector<Index> triangle_of_halfedge(num_halfedges(tm), no_index);
  for(face_descriptor f : faces(tm))
  {
    const halfedge_descriptor h = halfedge(f, tm);
    if(next(next(next(h, tm), tm), tm) != h)
      throw std::invalid_argument("curvature estimation needs a triangle mesh; face " +
                                  std::to_string(m.triangles.size()) + " is not a triangle");
    const Index t = Index(m.triangles.size());
    m.triangles.push_back({index_of(source(h, tm)), index_of(target(h, tm)), index_of(target(next(h, tm), tm))});
    for(halfedge_descriptor g : halfedges_around_face(h, tm)) triangle_of_halfedge[get(him, g)] = t;
  }
  auto triangle_of = [&](halfedge_descriptor h) { return triangle_of_halfedge[get(him, h)]; };

  m.on_border.assign(nv, 0);
  m.triangle_edges.assign(m.triangles.size(), {no_index, no_index, no_index});
  double length = 0;
  for(auto e : edges(tm))
  {
    const halfedge_descriptor h = halfedge(e, tm), o = opposite(h, tm);
    const Index a = index_of(source(h, tm)), b = index_of(target(h, tm));
    const Index e_index = Index(m.edge_vertices.size());
    m.edge_vertices.push_back({a, b});
    const Index left = is_border(h, tm) ? no_index : triangle_of(h);
    const Index right = is_border(o, tm) ? no_index : triangle_of(o);
    m.edge_faces.push_back({left, right});
    for(Index t : {left, right})
    {
      if(t == no_index) continue;
      for(int k = 0; k < 3; ++k)
      {
        const Index u = m.triangles[t][k], w = m.triangles[t][(k + 1) % 3];
        if((u == a && w == b) || (u == b && w == a)) m.triangle_edges[t][k] = e_index;
      }
    }
    if(left == no_index || right == no_index) m.on_border[a] = m.on_border[b] = 1;
    length += (m.points[a] - m.points[b]).norm();
  }
  m.mean_edge_length = m.edge_vertices.empty() ? 0 : length / double(m.edge_vertices.size());

  // Compressed adjacency.
  m.neighbour_offsets.assign(nv + 1, 0);
  for(const auto& e : m.edge_vertices)
  {
    ++m.neighbour_offsets[e[0] + 1];
    ++m.neighbour_offsets[e[1] + 1];
  }
  for(std::size_t v = 0; v < nv; ++v) m.neighbour_offsets[v + 1] += m.neighbour_offsets[v];
  m.neighbours.resize(m.neighbour_offsets[nv]);
  {
    std::vector<Index> fill(m.neighbour_offsets.begin(), m.neighbour_offsets.end() - 1);
    for(const auto& e : m.edge_vertices)
    {
      m.neighbours[fill[e[0]]++] = e[1];
      m.neighbours[fill[e[1]]++] = e[0];
    }
  }
  m.triangle_offsets.assign(nv + 1, 0);
  for(const auto& t : m.triangles)
    for(Index v : t) ++m.triangle_offsets[v + 1];
  for(std::size_t v = 0; v < nv; ++v) m.triangle_offsets[v + 1] += m.triangle_offsets[v];
  m.vertex_triangles.resize(m.triangle_offsets[nv]);
  {
    std::vector<Index> fill(m.triangle_offsets.begin(), m.triangle_offsets.end() - 1);
    for(Index t = 0; t < Index(m.triangles.size()); ++t)
      for(Index v : m.triangles[t]) m.vertex_triangles[fill[v]++] = t;
  }
  return m;
}

/// Marks on the elements of one kind (vertices, triangles or edges) for one neighbourhood
/// at a time: a stamp per element, so that clearing is O(1) and a lookup one load.
class Element_marks
{
public:
  void resize(std::size_t n)
  {
    if(stamps_.size() != n) stamps_.assign(n, 0);
  }
  /// Forgets every mark.
  void clear()
  {
    if(++current_ == 0)
    {
      std::fill(stamps_.begin(), stamps_.end(), 0);
      current_ = 1;
    }
  }
  /// Marks `i`; returns false when it was marked already.
  bool insert(Index i)
  {
    if(stamps_[i] == current_) return false;
    stamps_[i] = current_;
    return true;
  }

private:
  std::vector<std::uint32_t> stamps_;
  std::uint32_t current_ = 0;
};

/// Gathers vertex neighbourhoods; one object per thread (it holds a mark per vertex).
class Neighbourhood_gatherer
{
public:
  explicit Neighbourhood_gatherer(const Indexed_triangle_mesh& mesh) : mesh_(mesh)
  {
    seen_.resize(mesh.number_of_vertices());
  }

  /// The vertices at most `rings` edges away from `v`, `v` first, ring by ring.
  void k_ring(Index v, int rings, std::vector<Index>& out)
  {
    out.clear();
    seen_.clear();
    out.push_back(v);
    seen_.insert(v);
    std::size_t ring_begin = 0;
    for(int r = 0; r < rings; ++r)
    {
      const std::size_t ring_end = out.size();
      for(std::size_t i = ring_begin; i < ring_end; ++i)
        for(Index k = mesh_.neighbour_offsets[out[i]]; k < mesh_.neighbour_offsets[out[i] + 1]; ++k)
          if(seen_.insert(mesh_.neighbours[k])) out.push_back(mesh_.neighbours[k]);
      ring_begin = ring_end;
    }
  }

  /// Starts a ball around `centre`, grown from the seed vertices (which are in the ball
  /// whatever their distance); `grow_to` then adds the vertices within a radius that are
  /// connected to the seeds through vertices within that radius.
  template <class SeedRange>
  void start_ball(const Eigen::Vector3d& centre, const SeedRange& seeds, std::vector<Index>& out)
  {
    centre_ = centre;
    out.clear();
    seen_.clear();
    pending_.clear();
    for(Index s : seeds)
      if(seen_.insert(s)) out.push_back(s);
    expanded_ = 0;
  }

  /// Grows the ball of `start_ball` to `radius` (non-decreasing from call to call); the
  /// new vertices are appended to `out`.
  void grow_to(double radius, std::vector<Index>& out)
  {
    const double r2 = radius * radius;
    // Vertices left outside at a smaller radius may now be inside.
    std::size_t keep = 0;
    for(Index p : pending_)
    {
      if((mesh_.points[p] - centre_).squaredNorm() <= r2) out.push_back(p);
      else pending_[keep++] = p;
    }
    pending_.resize(keep);
    for(; expanded_ < out.size(); ++expanded_)
    {
      const Index u = out[expanded_];
      for(Index k = mesh_.neighbour_offsets[u]; k < mesh_.neighbour_offsets[u + 1]; ++k)
      {
        const Index w = mesh_.neighbours[k];
        if(!seen_.insert(w)) continue;
        if((mesh_.points[w] - centre_).squaredNorm() <= r2) out.push_back(w);
        else pending_.push_back(w);
      }
    }
  }

  /// Whether the ball holds every vertex it can reach: growing it further adds nothing.
  bool exhausted() const { return pending_.empty(); }

  /// The connected part of the ball of `radius` around vertex `v`, `v` first.
  void ball(Index v, double radius, std::vector<Index>& out)
  {
    const Index seed[1] = {v};
    start_ball(mesh_.points[v], seed, out);
    grow_to(radius, out);
  }

  /// The triangles that have a corner in `vertices_in`, each once.
  void incident_triangles(const std::vector<Index>& vertices_in, std::vector<Index>& out)
  {
    out.clear();
    elements_.resize(mesh_.triangles.size());
    elements_.clear();
    for(Index v : vertices_in)
      for(Index k = mesh_.triangle_offsets[v]; k < mesh_.triangle_offsets[v + 1]; ++k)
        if(elements_.insert(mesh_.vertex_triangles[k])) out.push_back(mesh_.vertex_triangles[k]);
  }

  /// The edges of the triangles `triangles_in`, each once.
  void edges_of(const std::vector<Index>& triangles_in, std::vector<Index>& out)
  {
    out.clear();
    edge_marks_.resize(mesh_.number_of_edges());
    edge_marks_.clear();
    for(Index t : triangles_in)
      for(Index e : mesh_.triangle_edges[t])
        if(e != no_index && edge_marks_.insert(e)) out.push_back(e);
  }

private:
  const Indexed_triangle_mesh& mesh_;
  Element_marks seen_;       // vertices of the current neighbourhood
  Element_marks elements_;   // its triangles
  Element_marks edge_marks_; // its edges
  std::vector<Index> pending_;
  std::size_t expanded_ = 0;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_INDEXED_TRIANGLE_MESH_H
