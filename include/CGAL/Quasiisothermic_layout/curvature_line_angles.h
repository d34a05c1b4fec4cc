// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_ANGLES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_ANGLES_H

#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>

#include <CGAL/Kernel/global_functions.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/helpers.h>

#include <boost/graph/graph_traits.hpp>

namespace CGAL {
namespace Quasiisothermic_layout {
namespace internal {

/// The unit normal of the plane of the edge of `h`: the sum of the unit normals of the
/// faces on its two sides (one on the border).
template <class Vector_3, class TriangleMesh, class VertexPointMap>
Vector_3 edge_plane_normal(typename boost::graph_traits<TriangleMesh>::halfedge_descriptor h, const TriangleMesh& tm,
                           const VertexPointMap& vpm)
{
  auto face_normal = [&](typename boost::graph_traits<TriangleMesh>::halfedge_descriptor g) {
    const auto& a = get(vpm, source(g, tm));
    const auto& b = get(vpm, target(g, tm));
    const auto& c = get(vpm, target(next(g, tm), tm));
    return CGAL::cross_product(Vector_3(a, b), Vector_3(a, c));
  };
  Vector_3 n = CGAL::NULL_VECTOR;
  if(!is_border(h, tm)) n = n + unit(face_normal(h));
  const auto o = opposite(h, tm);
  if(!is_border(o, tm)) n = n + unit(face_normal(o));
  return unit(n);
}

} // namespace internal

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The angle of the edge vector `edge` against the curvature line `dmax` in the tangent
/// plane with unit normal `normal`: the angle `alpha` in \f$(-\pi/2, \pi/2]\f$ with
/// \f$\tan\alpha = \langle e, d_{min}\rangle / \langle e, d_{max}\rangle\f$, where
/// \f$d_{min} = d_{max}\times n\f$.
///
/// This is the paper's eq. (1): in a parameterization with these angles, the maximal
/// curvature line goes to the \f$v\f$ axis, the minimal one to the \f$u\f$ axis, and the
/// image of the edge satisfies \f$\tan\alpha = \Delta u / \Delta v\f$. It depends neither on
/// the orientation of the edge nor on the sign of `dmax`.
template <class Vector_3>
double curvature_line_angle(const Vector_3& edge, const Vector_3& dmax, const Vector_3& normal)
{
  const Vector_3 dmin = CGAL::cross_product(dmax, normal);
  return internal::line_angle(CGAL::to_double(edge * dmin), CGAL::to_double(edge * dmax));
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Computes, for every edge, the angle \f$\alpha\in(-\pi/2, \pi/2]\f$ from the maximal
/// curvature line to the edge, as `curvature_line_angle()` defines it.
///
/// The line at the edge is the mean of the lines `dmax` at its two vertices: both are
/// projected into the plane of the edge (normal: the sum of the normals of its faces),
/// and their angles against the edge are averaged as lines, i.e. on the doubled angle.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): after the curvature estimate, and again for the
/// edges of every vertex the layout stage inserts.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`
/// \tparam VertexDirectionMap a readable property map from vertices to `Vector_3`: the
///         unit direction of maximal curvature (its sign does not matter)
/// \tparam EdgeAngleMap a writable property map from edges to `double`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param tm the mesh, oriented: the orientation of its faces gives the normal
/// \param dmax the maximal curvature directions
/// \param alpha receives the angle of every edge
/// \param np optional `vertex_point_map` and `geom_traits`
template <class TriangleMesh, class VertexDirectionMap, class EdgeAngleMap,
          class NamedParameters = parameters::Default_named_parameters>
void compute_curvature_line_angles(const TriangleMesh& tm, VertexDirectionMap dmax, EdgeAngleMap alpha,
                                   const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Traits = typename GetGeomTraits<TriangleMesh, NamedParameters>::type;
  using Vector_3 = typename Traits::Vector_3;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;

  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  for(auto e : edges(tm))
  {
    const halfedge_descriptor h = halfedge(e, tm);
    const Vector_3 n = internal::edge_plane_normal<Vector_3>(h, tm, vpm);
    const Vector_3 edge(get(vpm, source(h, tm)), get(vpm, target(h, tm)));
    const double a0 = curvature_line_angle(edge, internal::project_to_plane(get(dmax, source(h, tm)), n), n);
    const double a1 = curvature_line_angle(edge, internal::project_to_plane(get(dmax, target(h, tm)), n), n);
    put(alpha, e, internal::mean_line_angle(a0, a1));
  }
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Computes, for every edge, the angle \f$\alpha\in(-\pi/2, \pi/2]\f$ from the maximal
/// curvature line to the edge, as `curvature_line_angle()` defines it, from a line given
/// at every edge (for example the normal-cycle tensor at edge midpoints, the paper's
/// choice: `Normal_cycle_curvature_estimator::estimate_all_edges()`).
///
/// The line is projected into the plane of the edge (normal: the sum of the normals of its
/// faces) before its angle against the edge is taken.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`
/// \tparam EdgeDirectionMap a readable property map from edges to `Vector_3`: the direction
///         of maximal curvature at the edge (its sign does not matter)
/// \tparam EdgeAngleMap a writable property map from edges to `double`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param tm the mesh, oriented: the orientation of its faces gives the normal
/// \param edge_dmax the maximal curvature directions at the edges
/// \param alpha receives the angle of every edge
/// \param np optional `vertex_point_map` and `geom_traits`
template <class TriangleMesh, class EdgeDirectionMap, class EdgeAngleMap,
          class NamedParameters = parameters::Default_named_parameters>
void compute_curvature_line_angles_from_edge_lines(const TriangleMesh& tm, EdgeDirectionMap edge_dmax,
                                                   EdgeAngleMap alpha,
                                                   const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Traits = typename GetGeomTraits<TriangleMesh, NamedParameters>::type;
  using Vector_3 = typename Traits::Vector_3;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;

  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  for(auto e : edges(tm))
  {
    const halfedge_descriptor h = halfedge(e, tm);
    const Vector_3 n = internal::edge_plane_normal<Vector_3>(h, tm, vpm);
    const Vector_3 edge(get(vpm, source(h, tm)), get(vpm, target(h, tm)));
    put(alpha, e, curvature_line_angle(edge, internal::project_to_plane(get(edge_dmax, e), n), n));
  }
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CURVATURE_LINE_ANGLES_H
