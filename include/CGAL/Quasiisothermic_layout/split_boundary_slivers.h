// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_SPLIT_BOUNDARY_SLIVERS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_SPLIT_BOUNDARY_SLIVERS_H

#include <CGAL/Quasiisothermic_layout/Inserted_vertex.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_type_config.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Splits, at its midpoint, every boundary edge whose triangle is nearly flat across it (the
/// angle opposite the edge above `max_opposite_angle`), and joins the new vertex to the
/// opposite corner; then looks again, for at most four rounds in all.
///
/// Why: `Quasiisothermic_parameterization` prescribes the angle at every boundary vertex and
/// keeps the boundary edges, which no intrinsic flip may remove. A triangle of, say, 178
/// degrees on a boundary edge cannot keep such angles and the conformal map degenerates it
/// (CAD tessellations and locally refined meshes have them). The split leaves the surface as
/// it is; new vertices are added after the existing ones, each split adding one vertex, two
/// edges and one face. Meshes without such triangles are left untouched.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): first in the layout stage, before the cones are
/// detected; the new vertices get curvatures from `interpolate_principal_curvatures()`.
///
/// \tparam TriangleMesh a model of `MutableFaceGraph`, `FaceListGraph` and `HalfedgeListGraph`
///         (triangles)
/// \tparam NamedParameters optional `vertex_point_map` (writable)
///
/// \param tm the mesh, modified
/// \param max_opposite_angle the largest angle (radians) opposite a boundary edge that is kept
/// \param np optional `vertex_point_map`
///
/// \returns the inserted vertices, in the order of insertion: each the midpoint of the
///          first two of its corners (weights 1/2, 1/2, 0), the third the corner opposite
///          the edge it split
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
std::vector<Inserted_vertex<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>>
split_boundary_slivers(TriangleMesh& tm, double max_opposite_angle = 150.0 * CGAL_PI / 180.0,
                       const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  const auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_property_map(vertex_point, tm));
  auto coordinates = [&](vertex_descriptor v) {
    const auto& p = get(vpm, v);
    return std::array<double, 3>{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  };
  const double cos_max = std::cos(max_opposite_angle);
  auto is_sliver = [&](halfedge_descriptor h) { // h: the face side of a boundary edge
    const auto a = coordinates(source(h, tm)), b = coordinates(target(h, tm)), c = coordinates(target(next(h, tm), tm));
    double dot = 0, ca = 0, cb = 0;
    for(int i = 0; i < 3; ++i)
    {
      dot += (a[i] - c[i]) * (b[i] - c[i]);
      ca += (a[i] - c[i]) * (a[i] - c[i]);
      cb += (b[i] - c[i]) * (b[i] - c[i]);
    }
    return dot < cos_max * std::sqrt(ca * cb);
  };

  std::vector<Inserted_vertex<vertex_descriptor>> inserted;
  for(int round = 0; round < 4; ++round)
  {
    std::vector<halfedge_descriptor> slivers;
    for(halfedge_descriptor h : halfedges(tm))
      if(!is_border(h, tm) && is_border(opposite(h, tm), tm) && is_sliver(h)) slivers.push_back(h);
    if(slivers.empty()) break;
    for(halfedge_descriptor h : slivers)
    {
      const vertex_descriptor a = source(h, tm), b = target(h, tm), c = target(next(h, tm), tm);
      const auto midpoint = CGAL::midpoint(get(vpm, a), get(vpm, b));
      // split_edge returns the halfedge from a to the new vertex, followed by h; the new
      // edge joins the new vertex to the corner opposite the boundary edge.
      const halfedge_descriptor to_new = CGAL::Euler::split_edge(h, tm);
      CGAL::Euler::split_face(to_new, next(h, tm), tm);
      const vertex_descriptor v = target(to_new, tm);
      put(vpm, v, midpoint);
      inserted.push_back({v, {a, b, c}, {0.5, 0.5, 0.0}});
    }
  }
  return inserted;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_SPLIT_BOUNDARY_SLIVERS_H
