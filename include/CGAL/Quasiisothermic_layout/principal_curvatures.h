// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_PRINCIPAL_CURVATURES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_PRINCIPAL_CURVATURES_H

#include <CGAL/Quasiisothermic_layout/Adaptive_jet_curvature_estimator.h>
#include <CGAL/Quasiisothermic_layout/Jet_fitting_curvature_estimator.h>
#include <CGAL/Quasiisothermic_layout/Normal_cycle_curvature_estimator.h>
#include <CGAL/Quasiisothermic_layout/principal_curvature_types.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/tags.h>

#include <stdexcept>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The choice of estimator for `estimate_principal_curvatures()` and its parameters.
/// Lengths are in mean edge lengths of the mesh.
struct Principal_curvature_options
{
  /// The estimator.
  Principal_curvature_method method = Principal_curvature_method::adaptive_jet_fitting;
  /// Neighbourhood radius. 0 (the default) is automatic: a per-vertex choice for the
  /// adaptive estimator, k-rings (`rings`) for jet fitting, 4 for the normal cycle. A
  /// positive value fixes the ball radius of every method (the adaptive estimator then
  /// only chooses the degree).
  double radius = 0;
  /// Jet fitting: the degree (0 means 4).
  int degree = 0;
  /// Jet fitting with `radius` 0: the size of the k-rings.
  int rings = 3;
  /// Adaptive estimator: the width of the confidence intervals, in standard deviations.
  double confidence = 3;
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Estimates the principal curvatures and directions at every vertex of `tm`.
///
/// Fills, per vertex, `kmax >= kmin` (positive where the surface bends towards the normal
/// of the face orientation) and the unit directions `dmax`, `dmin`, tangent to the
/// estimated surface, with (`dmin`, `dmax`, normal) positively oriented
/// (`dmin` = `dmax` x normal). The default estimator (`Adaptive_jet_curvature_estimator`)
/// adapts its neighbourhoods to the noise of the mesh; `options.method` selects CGAL's
/// `Monge_via_jet_fitting` over k-rings or balls (`Jet_fitting_curvature_estimator`) or
/// the paper's normal-cycle tensor (`Normal_cycle_curvature_estimator`).
///
/// In the pipeline (`Quasiisothermic_mesh_layout`): the curvature stage, unless the curvatures are
/// given (`Quasiisothermic_mesh_layout::set_principal_curvatures()`) or the options choose the
/// normal cycle with its edge tensors; the vertices inserted later get theirs from
/// `interpolate_principal_curvatures()`.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag` or `CGAL::Parallel_tag` (TBB; the
///         default when TBB is available)
/// \tparam TriangleMesh a model of `FaceListGraph` and `EdgeListGraph`, triangles only
/// \tparam KmaxMap, KminMap writable vertex property maps with `double` values
/// \tparam DmaxMap, DminMap writable vertex property maps with the traits' `Vector_3`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param tm the mesh; its face orientation gives the normal
/// \param kmax, kmin receive the principal curvatures
/// \param dmax, dmin receive the principal directions
/// \param options the estimator and its parameters
/// \param np optional: `vertex_point_map` (default: the internal one) and `geom_traits`
///        (default: the kernel of the points)
/// \returns what the estimation did (`Principal_curvature_report`)
/// \throws std::invalid_argument for a mesh that is not a triangle mesh, a vertex without
///         enough neighbours for a fit, or invalid options
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class TriangleMesh, class KmaxMap, class KminMap,
          class DmaxMap, class DminMap, class NamedParameters = parameters::Default_named_parameters>
Principal_curvature_report estimate_principal_curvatures(const TriangleMesh& tm, KmaxMap kmax, KminMap kmin,
                                                         DmaxMap dmax, DminMap dmin,
                                                         const Principal_curvature_options& options = {},
                                                         const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Vertex_point_map = typename GetVertexPointMap<TriangleMesh, NamedParameters>::const_type;
  using Geom_traits = typename GetGeomTraits<TriangleMesh, NamedParameters>::type;
  const Vertex_point_map vpm =
    choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));
  const Geom_traits gt = choose_parameter<Geom_traits>(get_parameter(np, internal_np::geom_traits));

  if(!(options.radius >= 0))
    throw std::invalid_argument("principal curvatures: the radius must be a non-negative number of edge lengths");

  internal::Stopwatch watch;
  Principal_curvature_report report;
  switch(options.method)
  {
  case Principal_curvature_method::adaptive_jet_fitting:
  {
    Adaptive_jet_options o;
    o.radius = options.radius;
    o.confidence = options.confidence;
    const Adaptive_jet_curvature_estimator<TriangleMesh, ConcurrencyTag, Vertex_point_map, Geom_traits> estimator(
      tm, o, vpm, gt);
    report = estimator.estimate_all(kmax, kmin, dmax, dmin);
    break;
  }
  case Principal_curvature_method::jet_fitting:
  {
    Jet_fitting_options o;
    o.degree = options.degree > 0 ? options.degree : 4;
    o.rings = options.rings;
    o.radius = options.radius;
    const Jet_fitting_curvature_estimator<TriangleMesh, ConcurrencyTag, Vertex_point_map, Geom_traits> estimator(
      tm, o, vpm, gt);
    report = estimator.estimate_all(kmax, kmin, dmax, dmin);
    break;
  }
  case Principal_curvature_method::normal_cycle:
  {
    Normal_cycle_options o;
    o.radius = options.radius;
    const Normal_cycle_curvature_estimator<TriangleMesh, ConcurrencyTag, Vertex_point_map, Geom_traits> estimator(
      tm, o, vpm, gt);
    report = estimator.estimate_all(kmax, kmin, dmax, dmin);
    break;
  }
  }
  report.seconds = watch.seconds();
  return report;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_PRINCIPAL_CURVATURES_H
