// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INCIRCLES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INCIRCLES_H

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/graph/graph_traits.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The circle that best fits inside a face: in the plane through the centroid with the
/// Newell normal (the least-squares plane of a nearly planar face), the centre and radius
/// that minimize \f$\sum_i (d_i - r)^2\f$, with \f$d_i\f$ the signed distance of the centre to
/// the line of edge \f$i\f$. For a planar tangential polygon it is the incircle.
template <class GeomTraits>
struct Face_incircle
{
  typename GeomTraits::Point_3 center; ///< the centre
  /// Unit normal, oriented as the face.
  typename GeomTraits::Vector_3 normal;
  double radius = 0; ///< the radius
  /// \f$\max_i |\mathrm{dist}(c, \ell_i) - r| / r\f$ over the 3D lines \f$\ell_i\f$ of the edges.
  double tangency_error = 0;
  /// \f$\max_i |\langle p_i - c, n\rangle| / r\f$ over the vertices: how far the face is from
  /// the circle's plane.
  double planarity_error = 0;
  /// Whether the foot of the centre on every edge line lies within the edge.
  bool touches_inside_edges = false;

  /// Whether this is an incircle within `tolerance` (relative to the radius).
  bool is_incircle(double tolerance) const
  {
    return radius > 0 && tangency_error <= tolerance && planarity_error <= tolerance && touches_inside_edges;
  }
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The best-fitting inscribed circle of face `f` (see `Face_incircle`), or nothing when
/// the face is degenerate (fewer than three vertices, zero area, or no circle of positive
/// radius).
///
/// \tparam PolygonMesh a model of `FaceGraph`
/// \param f the face
/// \param pm the mesh
/// \param np optional `vertex_point_map` and `geom_traits`
template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
std::optional<Face_incircle<typename GetGeomTraits<PolygonMesh, NamedParameters>::type>>
best_fitting_incircle(typename boost::graph_traits<PolygonMesh>::face_descriptor f, const PolygonMesh& pm,
                      const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Traits = typename GetGeomTraits<PolygonMesh, NamedParameters>::type;
  using Point_3 = typename Traits::Point_3;
  using Vector_3 = typename Traits::Vector_3;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, pm));

  std::vector<Eigen::Vector3d> p;
  for(auto v : vertices_around_face(halfedge(f, pm), pm))
  {
    const auto& q = get(vpm, v);
    p.emplace_back(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z()));
  }
  const std::size_t n = p.size();
  if(n < 3) return std::nullopt;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for(const auto& q : p) centroid += q / double(n);
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for(std::size_t i = 0; i < n; ++i) normal += (p[i] - centroid).cross(p[(i + 1) % n] - centroid);
  if(!(normal.norm() > 0)) return std::nullopt;
  normal.normalize();
  Eigen::Vector3d e1 = (p[1] - p[0]) - (p[1] - p[0]).dot(normal) * normal;
  if(!(e1.norm() > 0)) return std::nullopt;
  e1.normalize();
  const Eigen::Vector3d e2 = normal.cross(e1);

  // Rows: m_i . z - r = m_i . q_i, with m_i the inward unit normal of edge i in the plane.
  Eigen::MatrixXd A(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(n));
  for(std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector2d q0((p[i] - centroid).dot(e1), (p[i] - centroid).dot(e2));
    const Eigen::Vector2d q1((p[(i + 1) % n] - centroid).dot(e1), (p[(i + 1) % n] - centroid).dot(e2));
    const Eigen::Vector2d t = q1 - q0;
    if(!(t.norm() > 0)) return std::nullopt;
    const Eigen::Vector2d m = Eigen::Vector2d(-t.y(), t.x()).normalized();
    A.row(Eigen::Index(i)) << m.x(), m.y(), -1.0;
    b[Eigen::Index(i)] = m.dot(q0);
  }
  const Eigen::Vector3d solution = A.colPivHouseholderQr().solve(b);
  const double r = solution[2];
  if(!(r > 0) || !solution.allFinite()) return std::nullopt;
  const Eigen::Vector3d c = centroid + solution[0] * e1 + solution[1] * e2;

  Face_incircle<Traits> result;
  result.center = Point_3(c.x(), c.y(), c.z());
  result.normal = Vector_3(normal.x(), normal.y(), normal.z());
  result.radius = r;
  result.touches_inside_edges = true;
  for(std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector3d a = p[i], d = p[(i + 1) % n] - p[i];
    const double u = (c - a).dot(d) / d.squaredNorm();
    const double distance = (c - (a + u * d)).norm();
    result.tangency_error = std::max(result.tangency_error, std::abs(distance - r) / r);
    result.planarity_error = std::max(result.planarity_error, std::abs((p[i] - c).dot(normal)) / r);
    if(u < 0 || u > 1) result.touches_inside_edges = false;
  }
  return result;
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The incircles of the faces of `pm` that have one within `tolerance`: every face whose
/// best-fitting inscribed circle (see `best_fitting_incircle()`) is tangent to the lines
/// of all its edges within `tolerance` times its radius, touches them inside the edges,
/// and whose vertices lie within `tolerance` times its radius of its plane.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): on the S-isothermic mesh, with
/// `S_isothermic_options::incircle_tolerance`.
///
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \param pm the mesh
/// \param tolerance the relative tolerance of the tangency, the touching and the planarity
/// \param np optional `vertex_point_map` and `geom_traits`
/// \return (face, incircle) pairs, in face order
template <class PolygonMesh, class NamedParameters = parameters::Default_named_parameters>
std::vector<std::pair<typename boost::graph_traits<PolygonMesh>::face_descriptor,
                      Face_incircle<typename GetGeomTraits<PolygonMesh, NamedParameters>::type>>>
compute_incircles(const PolygonMesh& pm, double tolerance = 1e-5,
                  const NamedParameters& np = parameters::default_values())
{
  std::vector<std::pair<typename boost::graph_traits<PolygonMesh>::face_descriptor,
                        Face_incircle<typename GetGeomTraits<PolygonMesh, NamedParameters>::type>>>
    result;
  for(auto f : faces(pm))
  {
    const auto circle = best_fitting_incircle(f, pm, np);
    if(circle && circle->is_incircle(tolerance)) result.emplace_back(f, *circle);
  }
  return result;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INCIRCLES_H
