// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_MODULUS_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_MODULUS_H

#include <CGAL/Quasiisothermic_layout/internal/line_angles.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/property_map.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The statistics of the quasiisothermic modulus \f$Q^\alpha\f$ over the edges, as in the
/// paper's Table 1 (radians).
struct Modulus_statistics
{
  double mean = 0;               ///< mean of Q over the edges
  double max = 0;                ///< max of Q over the edges
  double standard_deviation = 0; ///< population standard deviation of Q over the edges
  double boundary_max = 0;       ///< max of Q over the boundary edges (zero by construction)
  std::size_t edges = 0;          ///< the edges measured
  std::size_t boundary_edges = 0; ///< the boundary edges among them
  /// Edges left out of the statistics: where the curvature lines are not defined (a sphere,
  /// a plane, around an umbilic), \f$\alpha\f$ is a choice of the pipeline, not a property
  /// of the surface, and its modulus measures nothing.
  std::size_t left_out_edges = 0;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The line angle \f$\tilde\alpha\in(-\pi/2, \pi/2]\f$ of the image of edge `e` in the layout:
/// \f$\tan\tilde\alpha = \Delta u/\Delta v\f$, from the corner coordinates of one of its faces.
template <class TriangleMesh, class HalfedgeUVMap>
double layout_line_angle(typename boost::graph_traits<TriangleMesh>::edge_descriptor e, const TriangleMesh& tm,
                         HalfedgeUVMap uv)
{
  auto h = halfedge(e, tm);
  if(is_border(h, tm)) h = opposite(h, tm);
  const auto& p = get(uv, prev(h, tm)); // source(h) in face(h)
  const auto& q = get(uv, h);           // target(h) in face(h)
  return internal::line_angle(CGAL::to_double(q.x()) - CGAL::to_double(p.x()),
                              CGAL::to_double(q.y()) - CGAL::to_double(p.y()));
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Computes the quasiisothermic modulus of every edge (paper eq. 2),
/// \f$Q^\alpha(ij) = |\alpha_{ij} - \tilde\alpha_{ij}|\f$ taken modulo \f$\pi\f$ (in
/// \f$[0, \pi/2]\f$), where \f$\tilde\alpha\f$ is the angle of the edge image with the \f$v\f$
/// axis, and returns its statistics over the edges that `measured` selects.
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): at the end of the layout stage, on the
/// corrected layout, over the edges whose two vertices have their principal directions
/// defined (`compute_curvature_line_confidence()` of at least 1/2).
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`
/// \tparam EdgeAngleMap a readable property map from edges to `double`: \f$\alpha\f$
/// \tparam HalfedgeUVMap a readable property map from halfedges to a 2D point type: the
///         corner of `target(h)` in `face(h)` (as written by `Quasiisothermic_parameterization`)
/// \tparam EdgeModulusMap a writable property map from edges to `double`, written for every edge
/// \tparam EdgeMeasuredMap a readable property map from edges to `bool`: the edges of the
///         statistics. <b>%Default:</b> all
template <class TriangleMesh, class EdgeAngleMap, class HalfedgeUVMap,
          class EdgeModulusMap = CGAL::Constant_property_map<typename boost::graph_traits<TriangleMesh>::edge_descriptor, double>,
          class EdgeMeasuredMap = CGAL::Constant_property_map<typename boost::graph_traits<TriangleMesh>::edge_descriptor, bool>>
Modulus_statistics compute_modulus(const TriangleMesh& tm, EdgeAngleMap alpha, HalfedgeUVMap uv,
                                   EdgeModulusMap modulus = EdgeModulusMap(),
                                   EdgeMeasuredMap measured = EdgeMeasuredMap(true))
{
  Modulus_statistics s;
  double sum = 0, sum_sq = 0;
  for(auto e : edges(tm))
  {
    const double q = internal::line_angle_distance(get(alpha, e), layout_line_angle(e, tm, uv));
    put(modulus, e, q);
    if(!get(measured, e))
    {
      ++s.left_out_edges;
      continue;
    }
    ++s.edges;
    sum += q;
    sum_sq += q * q;
    s.max = std::max(s.max, q);
    if(is_border(e, tm))
    {
      ++s.boundary_edges;
      s.boundary_max = std::max(s.boundary_max, q);
    }
  }
  if(s.edges > 0)
  {
    s.mean = sum / double(s.edges);
    s.standard_deviation = std::sqrt(std::max(0.0, sum_sq / double(s.edges) - s.mean * s.mean));
  }
  return s;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_MODULUS_H
