// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Face-based line fields on an indexed triangle mesh: the connection between the faces and
// the indices of a field at the vertices.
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
#include <CGAL/Quasiisothermic_layout/internal/Indexed_triangle_mesh.h>
#include <CGAL/Quasiisothermic_layout/internal/constants.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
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

/// The frames of the faces of an indexed triangle mesh and the discrete Levi-Civita
/// connection between them: the transport across every interior edge, the dual lengths
/// and the surface angle sums at the vertices.
struct Face_connection
{
  const Indexed_triangle_mesh& mesh;
  /// An orthonormal frame per face: e1 along side 0, e2 = normal x e1.
  std::vector<Eigen::Vector3d> face_e1, face_e2, face_normal;
  std::vector<double> face_area;
  std::vector<double> edge_length;
  /// Frame angle change from the face of side 0 to the face of side 1 (interior edges): a
  /// direction at angle a in the first face's frame is at a + transport in the second one's.
  std::vector<double> edge_transport;
  /// Distance of the barycentres of the two faces, unfolded about the edge.
  std::vector<double> edge_dual_length;
  std::vector<double> angle_sum; ///< surface angle sum at each vertex

  /// \throws std::invalid_argument when a vertex has no face or is on the border twice (the
  ///         mesh is not a manifold there): its star must be one fan or one closed star
  explicit Face_connection(const Indexed_triangle_mesh& m) : mesh(m)
  {
    const std::size_t nv = mesh.number_of_vertices(), nf = mesh.number_of_faces(), ne = mesh.number_of_edges();
    face_e1.resize(nf);
    face_e2.resize(nf);
    face_normal.resize(nf);
    face_area.resize(nf);
    for(std::size_t f = 0; f < nf; ++f)
    {
      const Eigen::Vector3d n = mesh.face_area_normal(int(f));
      face_area[f] = 0.5 * n.norm();
      Eigen::Vector3d e1 = point(mesh.target_of(int(3 * f))) - point(mesh.source_of(int(3 * f)));
      e1 = e1.norm() > 0 ? Eigen::Vector3d(e1.normalized()) : Eigen::Vector3d::UnitX();
      const Eigen::Vector3d nn = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : e1.unitOrthogonal();
      face_normal[f] = nn;
      face_e1[f] = e1;
      face_e2[f] = nn.cross(e1);
    }

    edge_length.resize(ne);
    edge_transport.assign(ne, 0.0);
    edge_dual_length.assign(ne, 0.0);
    for(std::size_t e = 0; e < ne; ++e)
    {
      const Eigen::Vector3d d = edge_vector(int(e));
      edge_length[e] = d.norm();
      if(mesh.is_border_edge(int(e))) continue;
      const int f = mesh.edge_sides[e][0] / 3, g = mesh.edge_sides[e][1] / 3;
      edge_transport[e] = frame_angle(g, d) - frame_angle(f, d);
      // Barycentres: height over the edge and position along it, in each face.
      const Eigen::Vector3d u = edge_length[e] > 0 ? Eigen::Vector3d(d / edge_length[e]) : Eigen::Vector3d::Zero();
      auto offset = [&](int face) {
        const auto& c = mesh.corner_vertex[std::size_t(face)];
        const Eigen::Vector3d b = (point(c[0]) + point(c[1]) + point(c[2])) / 3.0 - point(mesh.edge_vertices[e][0]);
        const double along = b.dot(u);
        return std::make_pair(along, (b - along * u).norm());
      };
      const auto [sf, hf] = offset(f);
      const auto [sg, hg] = offset(g);
      edge_dual_length[e] = std::hypot(hf + hg, sf - sg);
    }

    angle_sum.assign(nv, 0.0);
    for(std::size_t v = 0; v < nv; ++v)
    {
      const int begin = mesh.star_offsets[v], end = mesh.star_offsets[v + 1];
      if(begin == end) throw std::invalid_argument("vertex " + std::to_string(v) + " has no face");
      for(int j = begin; j < end; ++j)
      {
        const int c = mesh.star_corners[std::size_t(j)];
        if(c >= 0) angle_sum[v] += corner_angle(c);
        else if(j + 1 != end)
          throw std::invalid_argument("vertex " + std::to_string(v) +
                                      " is on the boundary twice (the mesh is not a manifold there)");
      }
    }
  }

  const Eigen::Vector3d& point(int v) const { return mesh.points[std::size_t(v)]; }

  /// The vector from the first end of edge e to the second.
  Eigen::Vector3d edge_vector(int e) const
  {
    return point(mesh.edge_vertices[std::size_t(e)][1]) - point(mesh.edge_vertices[std::size_t(e)][0]);
  }

  /// The angle of the vector `d` (in or near the plane of face f) in the frame of f.
  double frame_angle(int f, const Eigen::Vector3d& d) const
  {
    return std::atan2(d.dot(face_e2[std::size_t(f)]), d.dot(face_e1[std::size_t(f)]));
  }

  /// The angle of the corner `c` (of id 3 f + k).
  double corner_angle(int c) const
  {
    const int f = c / 3, k = c % 3;
    const auto& cv = mesh.corner_vertex[std::size_t(f)];
    const Eigen::Vector3d a = point(cv[std::size_t((k + 1) % 3)]) - point(cv[std::size_t(k)]);
    const Eigen::Vector3d b = point(cv[std::size_t((k + 2) % 3)]) - point(cv[std::size_t(k)]);
    return std::atan2(a.cross(b).norm(), a.dot(b));
  }
};

/// Rotation of the doubled field across every interior edge relative to the transport,
/// from the face of side 0 to the face of side 1, in (-pi, pi]; zero on border edges.
inline std::vector<double> edge_field_rotations(const Face_connection& c, const std::vector<double>& psi)
{
  const Indexed_triangle_mesh& mesh = c.mesh;
  std::vector<double> delta(mesh.number_of_edges(), 0.0);
  for(std::size_t e = 0; e < delta.size(); ++e)
    if(!mesh.is_border_edge(int(e)))
    {
      const int f = mesh.edge_sides[e][0] / 3, g = mesh.edge_sides[e][1] / 3;
      delta[e] = wrap_to_pi(psi[std::size_t(g)] - psi[std::size_t(f)] - 2 * c.edge_transport[e]);
    }
  return delta;
}

/// Twice the index of the face-based line field with doubled angles `psi` at every vertex.
/// `edge_alpha[e]` is the line angle of border edge e (paper eq. 1), used to close the
/// loops around border vertices as the layout does. Each value is an integer up to
/// round-off; `max_rounding` receives the largest distance to it.
inline std::vector<int> vertex_twice_indices(const Face_connection& c, const std::vector<double>& psi,
                                             const std::vector<double>& edge_alpha, double* max_rounding = nullptr)
{
  const Indexed_triangle_mesh& mesh = c.mesh;
  const std::vector<double> delta = edge_field_rotations(c, psi);
  const std::size_t nv = mesh.number_of_vertices();
  std::vector<int> twice_index(nv, 0);
  double worst = 0;
  for(std::size_t v = 0; v < nv; ++v)
  {
    // Around the star, from the face of each corner to the next one across the side into
    // the corner (the side with the corner's id), with the sign of that crossing.
    const int begin = mesh.star_offsets[v], end = mesh.star_offsets[v + 1];
    const bool border = mesh.on_border[v] != 0;
    double sum = 0;
    for(int j = begin; j < (border ? end - 2 : end); ++j)
    {
      const int side = mesh.star_corners[std::size_t(j)], e = mesh.edge_of(side);
      sum += (mesh.edge_sides[std::size_t(e)][0] == side ? 1 : -1) * delta[std::size_t(e)];
    }
    if(!border)
      sum += 2 * (2 * pi - c.angle_sum[v]);
    else
    {
      // Field rotation from the last face to the incoming border edge's alpha, and from
      // the outgoing edge's alpha into the first face; then the layout's defect theta - Theta.
      const int e_out = mesh.star_edges[std::size_t(begin)], e_in = mesh.star_edges[std::size_t(end - 1)];
      const int f_first = mesh.star_corners[std::size_t(begin)] / 3, f_last = mesh.star_corners[std::size_t(end - 2)] / 3;
      auto to_edge = [&](int f, int e) {
        return wrap_to_pi(2 * edge_alpha[std::size_t(e)] - (psi[std::size_t(f)] - 2 * c.frame_angle(f, c.edge_vector(e))));
      };
      sum += to_edge(f_last, e_in) - to_edge(f_first, e_out);
      const double theta =
        boundary_interior_angle(edge_alpha[std::size_t(e_in)], edge_alpha[std::size_t(e_out)], c.angle_sum[v]);
      sum += 2 * (theta - c.angle_sum[v]);
    }
    const double value = sum / (2 * pi);
    twice_index[v] = int(std::lround(value));
    worst = std::max(worst, std::abs(value - twice_index[v]));
  }
  if(max_rounding) *max_rounding = worst;
  return twice_index;
}

} // namespace internal
} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INTERNAL_LINE_FIELD_CONNECTION_H
