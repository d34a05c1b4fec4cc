// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Face-based line fields on a triangle mesh and their singularities.
//
// A line field (a direction modulo pi) is stored per face as the doubled angle psi_f in an
// orthonormal frame of the face's plane, i.e. as the unit complex number exp(i psi_f). The
// discrete Levi-Civita connection is exact across every interior edge: unfolding the two
// faces about their common edge, a direction keeps its angle to the edge. Its holonomy
// around an interior vertex is the angle defect 2 pi - Theta_v, so the index of the field at
// a vertex (the singularities of a face-based field sit at vertices, where the cones go) is
//
//   2 pi * twice_index(v) = sum over the edges around v of delta_e + 2 (2 pi - Theta_v),
//
// with delta_e in (-pi, pi] the rotation of the doubled field across e relative to the
// transport. At a boundary vertex the loop is closed through the boundary edges, where the
// layout puts the field at the edge's line angle alpha, and the defect is the one the layout
// gives the vertex: the interior angle theta_j of boundary_angles.h. The indices of all
// vertices then add up to exactly the cone curvature that Gauss-Bonnet asks of the layout,
// for any field (every interior delta_e appears twice with opposite signs).

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LINE_FIELD_CONNECTION_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LINE_FIELD_CONNECTION_H

#include <CGAL/Quasiisothermic_layout/boundary_angles.h>
#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <boost/graph/graph_traits.hpp>

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// The representative of `a` modulo 2 pi in (-pi, pi].
inline double wrap_to_pi(double a)
{
  a = std::fmod(a, 2 * pi);
  if(a > pi) a -= 2 * pi;
  else if(a <= -pi) a += 2 * pi;
  return a;
}

/// A triangle mesh as arrays, with a frame per face, the transport across every interior
/// edge and, per vertex, its faces in counterclockwise order.
template <class TriangleMesh>
struct Face_connection
{
  using Graph_traits = boost::graph_traits<TriangleMesh>;
  using vertex_descriptor = typename Graph_traits::vertex_descriptor;
  using halfedge_descriptor = typename Graph_traits::halfedge_descriptor;
  using edge_descriptor = typename Graph_traits::edge_descriptor;
  using face_descriptor = typename Graph_traits::face_descriptor;

  std::vector<vertex_descriptor> vertex_handles;
  std::vector<face_descriptor> face_handles;
  std::vector<edge_descriptor> edge_handles;
  std::vector<Eigen::Vector3d> point;
  std::vector<std::array<int, 3>> face_vertex; // counterclockwise (the face orientation)
  std::vector<Eigen::Vector3d> face_e1, face_e2, face_normal;
  std::vector<double> face_area;

  std::vector<std::array<int, 2>> edge_vertex; // source, target of halfedge(e)
  std::vector<std::array<int, 2>> edge_face;   // face(halfedge(e)), face(opposite); -1: border
  std::vector<double> edge_length;
  /// Frame angle change from edge_face[0] to edge_face[1] (interior edges): a direction at
  /// angle a in the first face's frame is at a + transport in the second one's.
  std::vector<double> edge_transport;
  /// Distance of the barycentres of the two faces, unfolded about the edge.
  std::vector<double> edge_dual_length;

  /// The star of vertex v: faces star_face[star_offset[v] .. star_offset[v+1]) in
  /// counterclockwise order; star_edge[k] is the edge crossed from star_face[k] to the next
  /// one, with star_edge_sign[k] = +1 when that crossing goes from edge_face[0] to
  /// edge_face[1]. At a boundary vertex the first face holds the outgoing boundary edge (the
  /// boundary walked with the surface on the left), the last one the incoming edge, and the
  /// last star_edge entry is unused.
  std::vector<int> star_offset, star_face, star_edge, star_edge_sign;
  std::vector<double> angle_sum;            // surface angle sum at each vertex
  std::vector<char> on_boundary;
  std::vector<std::array<int, 2>> boundary_edges; // per vertex: incoming, outgoing (-1 inside)
  double mean_edge_length = 0;

  template <class VertexPointMap>
  Face_connection(const TriangleMesh& tm, VertexPointMap vpm)
  {
    const auto vim = CGAL::get_initialized_vertex_index_map(tm);
    const auto fim = CGAL::get_initialized_face_index_map(tm);
    const auto eim = CGAL::get_initialized_edge_index_map(tm);
    const std::size_t nv = num_vertices(tm), nf = num_faces(tm), ne = num_edges(tm);
    vertex_handles.resize(nv);
    point.resize(nv);
    for(vertex_descriptor v : vertices(tm))
    {
      const std::size_t i = get(vim, v);
      vertex_handles[i] = v;
      const auto& p = get(vpm, v);
      point[i] = Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }

    face_handles.resize(nf);
    face_vertex.resize(nf);
    face_e1.resize(nf);
    face_e2.resize(nf);
    face_normal.resize(nf);
    face_area.resize(nf);
    for(face_descriptor f : faces(tm))
    {
      const std::size_t i = get(fim, f);
      face_handles[i] = f;
      const halfedge_descriptor h0 = halfedge(f, tm), h1 = next(h0, tm), h2 = next(h1, tm);
      if(next(h2, tm) != h0)
        throw std::invalid_argument("the mesh has a face with more than three sides (face " + std::to_string(i) +
                                    "); it needs triangles");
      face_vertex[i] = {int(get(vim, source(h0, tm))), int(get(vim, target(h0, tm))), int(get(vim, target(h1, tm)))};
      const Eigen::Vector3d &a = point[face_vertex[i][0]], &b = point[face_vertex[i][1]], &c = point[face_vertex[i][2]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      face_area[i] = 0.5 * n.norm();
      Eigen::Vector3d e1 = b - a;
      e1 = e1.norm() > 0 ? Eigen::Vector3d(e1.normalized()) : Eigen::Vector3d::UnitX();
      Eigen::Vector3d nn = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : e1.unitOrthogonal();
      face_normal[i] = nn;
      face_e1[i] = e1;
      face_e2[i] = nn.cross(e1);
    }

    edge_handles.resize(ne);
    edge_vertex.resize(ne);
    edge_face.assign(ne, {-1, -1});
    edge_length.resize(ne);
    edge_transport.assign(ne, 0.0);
    edge_dual_length.assign(ne, 0.0);
    double total_length = 0;
    for(edge_descriptor e : edges(tm))
    {
      const std::size_t i = get(eim, e);
      edge_handles[i] = e;
      const halfedge_descriptor h = halfedge(e, tm), o = opposite(h, tm);
      edge_vertex[i] = {int(get(vim, source(h, tm))), int(get(vim, target(h, tm)))};
      if(!is_border(h, tm)) edge_face[i][0] = int(get(fim, face(h, tm)));
      if(!is_border(o, tm)) edge_face[i][1] = int(get(fim, face(o, tm)));
      const Eigen::Vector3d d = point[edge_vertex[i][1]] - point[edge_vertex[i][0]];
      edge_length[i] = d.norm();
      total_length += edge_length[i];
      const int f = edge_face[i][0], g = edge_face[i][1];
      if(f >= 0 && g >= 0)
      {
        edge_transport[i] = frame_angle(g, d) - frame_angle(f, d);
        // Barycentres: height over the edge and position along it, in each face.
        const Eigen::Vector3d u = edge_length[i] > 0 ? Eigen::Vector3d(d / edge_length[i]) : Eigen::Vector3d::Zero();
        auto offset = [&](int face_index) {
          const Eigen::Vector3d b =
            (point[face_vertex[face_index][0]] + point[face_vertex[face_index][1]] + point[face_vertex[face_index][2]]) / 3.0 -
            point[edge_vertex[i][0]];
          const double along = b.dot(u);
          return std::make_pair(along, (b - along * u).norm());
        };
        const auto [sf, hf] = offset(f);
        const auto [sg, hg] = offset(g);
        edge_dual_length[i] = std::hypot(hf + hg, sf - sg);
      }
    }
    mean_edge_length = ne ? total_length / double(ne) : 0;

    // Stars, counterclockwise: from the face of halfedge h (target v) to the face of
    // prev(opposite(h)), crossing edge(h).
    angle_sum.assign(nv, 0.0);
    on_boundary.assign(nv, 0);
    boundary_edges.assign(nv, {-1, -1});
    star_offset.assign(nv + 1, 0);
    std::vector<halfedge_descriptor> first(nv, Graph_traits::null_halfedge());
    for(halfedge_descriptor h : halfedges(tm))
      if(is_border(h, tm))
      {
        // h runs k -> v along the border; opposite(h) = v -> k is the outgoing boundary edge.
        const int v = int(get(vim, target(h, tm)));
        if(on_boundary[v])
          throw std::invalid_argument("vertex " + std::to_string(v) +
                                      " is on the boundary twice (the mesh is not a manifold there)");
        on_boundary[v] = 1;
        first[v] = prev(opposite(h, tm), tm);
        boundary_edges[v][1] = int(get(eim, edge(h, tm)));
        boundary_edges[int(get(vim, source(h, tm)))][0] = int(get(eim, edge(h, tm)));
      }
    for(vertex_descriptor vd : vertices(tm))
    {
      const int v = int(get(vim, vd));
      if(!on_boundary[v])
      {
        const halfedge_descriptor h = halfedge(vd, tm);
        if(h == Graph_traits::null_halfedge() || is_border(h, tm))
          throw std::invalid_argument("vertex " + std::to_string(v) + " has no face");
        first[v] = h;
      }
    }
    for(int v = 0; v < int(nv); ++v)
    {
      star_offset[v] = int(star_face.size());
      halfedge_descriptor h = first[v];
      if(h == Graph_traits::null_halfedge()) continue;
      const halfedge_descriptor start = h;
      for(std::size_t guard = 0;; ++guard)
      {
        if(guard > 2 * num_halfedges(tm)) throw std::invalid_argument("the star of vertex " + std::to_string(v) + " is not a fan");
        const int f = int(get(fim, face(h, tm)));
        star_face.push_back(f);
        angle_sum[v] += corner_angle(f, v);
        // (Compare vertices, not halfedges: an edge descriptor may remember the halfedge it
        // was made from, e.g. Surface_mesh's, so halfedge(edge(h)) can be h itself.)
        const int e = int(get(eim, edge(h, tm)));
        star_edge.push_back(e);
        star_edge_sign.push_back(int(get(vim, source(h, tm))) == edge_vertex[e][0] ? 1 : -1);
        const halfedge_descriptor o = opposite(h, tm);
        if(is_border(o, tm)) break;
        h = prev(o, tm);
        if(h == start) break;
      }
    }
    star_offset[nv] = int(star_face.size());
  }

  /// The angle of the vector `d` (in or near the plane of face f) in the frame of f.
  double frame_angle(int f, const Eigen::Vector3d& d) const { return std::atan2(d.dot(face_e2[f]), d.dot(face_e1[f])); }

  /// The angle of face f at its corner at vertex v.
  double corner_angle(int f, int v) const
  {
    int k = 0;
    while(face_vertex[f][k] != v) ++k;
    const Eigen::Vector3d a = point[face_vertex[f][(k + 1) % 3]] - point[v];
    const Eigen::Vector3d b = point[face_vertex[f][(k + 2) % 3]] - point[v];
    return std::atan2(a.cross(b).norm(), a.dot(b));
  }
};

/// Rotation of the doubled field across every interior edge relative to the transport,
/// from edge_face[0] to edge_face[1], in (-pi, pi]; zero on border edges.
template <class TriangleMesh>
std::vector<double> edge_field_rotations(const Face_connection<TriangleMesh>& c, const std::vector<double>& psi)
{
  std::vector<double> delta(c.edge_handles.size(), 0.0);
  for(std::size_t e = 0; e < c.edge_handles.size(); ++e)
  {
    const int f = c.edge_face[e][0], g = c.edge_face[e][1];
    if(f >= 0 && g >= 0) delta[e] = wrap_to_pi(psi[g] - psi[f] - 2 * c.edge_transport[e]);
  }
  return delta;
}

/// Twice the index of the face-based line field with doubled angles `psi` at every vertex.
/// `edge_alpha[e]` is the line angle of boundary edge e (paper eq. 1), used to close the
/// loops around boundary vertices as the layout does. Each value is an integer up to
/// round-off; `max_rounding` receives the largest distance to it.
template <class TriangleMesh>
std::vector<int> vertex_twice_indices(const Face_connection<TriangleMesh>& c, const std::vector<double>& psi,
                                      const std::vector<double>& edge_alpha, double* max_rounding = nullptr)
{
  const std::vector<double> delta = edge_field_rotations(c, psi);
  const std::size_t nv = c.vertex_handles.size();
  std::vector<int> twice_index(nv, 0);
  double worst = 0;
  for(std::size_t v = 0; v < nv; ++v)
  {
    const int begin = c.star_offset[v], end = c.star_offset[v + 1];
    if(begin == end) continue;
    double sum = 0;
    const int crossings = c.on_boundary[v] ? end - begin - 1 : end - begin;
    for(int k = begin; k < begin + crossings; ++k) sum += c.star_edge_sign[k] * delta[c.star_edge[k]];
    if(!c.on_boundary[v])
      sum += 2 * (2 * pi - c.angle_sum[v]);
    else
    {
      // Field rotation from the last face to the incoming boundary edge's alpha, and from
      // the outgoing edge's alpha into the first face; then the layout's defect theta - Theta.
      const int e_in = c.boundary_edges[v][0], e_out = c.boundary_edges[v][1];
      const int f_first = c.star_face[begin], f_last = c.star_face[end - 1];
      auto to_edge = [&](int f, int e) {
        const Eigen::Vector3d d = c.point[c.edge_vertex[e][1]] - c.point[c.edge_vertex[e][0]];
        return wrap_to_pi(2 * edge_alpha[e] - (psi[f] - 2 * c.frame_angle(f, d)));
      };
      sum += to_edge(f_last, e_in) - to_edge(f_first, e_out);
      const double theta = boundary_interior_angle(edge_alpha[e_in], edge_alpha[e_out], c.angle_sum[v]);
      sum += 2 * (theta - c.angle_sum[v]);
    }
    const double value = sum / (2 * pi);
    twice_index[v] = int(std::lround(value));
    worst = std::max(worst, std::abs(value - twice_index[v]));
  }
  if(max_rounding) *max_rounding = worst;
  return twice_index;
}

/// Shortest edge-path distances (Dijkstra) on the vertex graph, for many small queries: a
/// query touches only the vertices it reaches.
template <class TriangleMesh>
class Edge_path_distances
{
public:
  explicit Edge_path_distances(const Face_connection<TriangleMesh>& c)
  {
    const std::size_t nv = c.vertex_handles.size();
    offset_.assign(nv + 1, 0);
    for(const auto& ev : c.edge_vertex)
    {
      ++offset_[ev[0] + 1];
      ++offset_[ev[1] + 1];
    }
    for(std::size_t v = 0; v < nv; ++v) offset_[v + 1] += offset_[v];
    neighbour_.resize(2 * c.edge_vertex.size());
    length_.resize(2 * c.edge_vertex.size());
    std::vector<int> fill(offset_.begin(), offset_.end() - 1);
    for(std::size_t e = 0; e < c.edge_vertex.size(); ++e)
    {
      const int a = c.edge_vertex[e][0], b = c.edge_vertex[e][1];
      neighbour_[fill[a]] = b;
      length_[fill[a]++] = c.edge_length[e];
      neighbour_[fill[b]] = a;
      length_[fill[b]++] = c.edge_length[e];
    }
    distance_.assign(nv, std::numeric_limits<double>::infinity());
  }

  /// Runs from `sources` up to `limit`; returns the vertices reached, nearest first.
  const std::vector<int>& run(const std::vector<int>& sources,
                              double limit = std::numeric_limits<double>::infinity())
  {
    for(int v : reached_) distance_[v] = std::numeric_limits<double>::infinity();
    reached_.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for(int s : sources)
      if(distance_[s] > 0)
      {
        distance_[s] = 0;
        queue.push({0.0, s});
      }
    // Every vertex whose distance is lowered is popped once at its final distance, so the
    // reached list is all there is to reset next time.
    while(!queue.empty())
    {
      const auto [d, v] = queue.top();
      queue.pop();
      if(d > distance_[v]) continue;
      reached_.push_back(v);
      for(int k = offset_[v]; k < offset_[v + 1]; ++k)
      {
        const int w = neighbour_[k];
        const double dw = d + length_[k];
        if(dw < distance_[w] && dw <= limit)
        {
          distance_[w] = dw;
          queue.push({dw, w});
        }
      }
    }
    return reached_;
  }

  /// The distance found by the last run, +infinity where it did not reach.
  double distance(int v) const { return distance_[v]; }

private:
  std::vector<int> offset_, neighbour_;
  std::vector<double> length_, distance_;
  std::vector<int> reached_;
};

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LINE_FIELD_CONNECTION_H
