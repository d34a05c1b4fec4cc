// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_PRINCIPAL_CURVATURE_TYPES_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_PRINCIPAL_CURVATURE_TYPES_H

#include <array>
#include <cstddef>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The principal curvature estimators of the package.
enum class Principal_curvature_method
{
  /// The default: least-squares jets whose degree (2 to 4) and radius are chosen per
  /// vertex from the data, so that the fit residual is consistent with the noise the
  /// mesh shows (`Adaptive_jet_curvature_estimator`).
  adaptive_jet_fitting,
  /// `CGAL::Monge_via_jet_fitting` over k-rings or balls (`Jet_fitting_curvature_estimator`).
  jet_fitting,
  /// The normal-cycle curvature tensor of Cohen-Steiner and Morvan averaged over a ball
  /// (`Normal_cycle_curvature_estimator`), the estimator of the paper.
  normal_cycle
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The name of a method as the command line spells it: "auto", "jet", "normal-cycle".
inline const char* method_name(Principal_curvature_method m)
{
  switch(m)
  {
  case Principal_curvature_method::adaptive_jet_fitting: return "auto";
  case Principal_curvature_method::jet_fitting: return "jet";
  case Principal_curvature_method::normal_cycle: return "normal-cycle";
  }
  return "?";
}

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// Principal curvatures and directions at one point. `kmax >= kmin`; a curvature is
/// positive where the surface bends towards `normal`, the normal of the face orientation.
/// `dmax` and `dmin` are unit tangent vectors with (`dmin`, `dmax`, `normal`) positively
/// oriented: `dmin` = `dmax` x `normal`.
template <class Vector_3>
struct Principal_curvature_frame
{
  double kmax = 0; ///< the maximal principal curvature
  double kmin = 0; ///< the minimal principal curvature
  Vector_3 dmax;   ///< the unit direction of maximal curvature
  Vector_3 dmin;   ///< the unit direction of minimal curvature
  Vector_3 normal; ///< the unit normal of the fitted surface, oriented as the faces
};

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// What an estimation did: the method, the neighbourhoods it used, and for the adaptive
/// estimator what it found about the noise. Lengths are in mean edge lengths of the mesh.
struct Principal_curvature_report
{
  Principal_curvature_method method = Principal_curvature_method::adaptive_jet_fitting; ///< the estimator
  std::size_t vertices = 0;    ///< the vertices estimated
  double mean_edge_length = 0; ///< in the units of the mesh
  double seconds = 0;          ///< wall-clock time of the estimation

  /// Jet degree: the fixed one, or for the adaptive estimator the most frequent choice
  /// (0 for the normal cycle).
  int degree = 0;
  /// k-ring size, when k-rings were the neighbourhoods (0 otherwise).
  int rings = 0;
  /// Ball radius: the fixed one, or the mean of the adaptive choices (0 with k-rings).
  double radius = 0;
  double min_radius = 0; ///< smallest radius used
  double max_radius = 0; ///< largest radius used

  /// Adaptive estimator: standard deviation of the noise along the normal, estimated
  /// from the residuals of the fits (0 on a clean mesh up to discretisation).
  double noise_estimate = 0;
  /// Adaptive estimator: how many vertices chose each degree (index = degree).
  std::array<std::size_t, 5> vertices_by_degree{{0, 0, 0, 0, 0}};
  /// Vertices whose requested neighbourhood held too few points for the fit and was
  /// enlarged until it did (small meshes, corners).
  std::size_t enlarged_neighbourhoods = 0;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_PRINCIPAL_CURVATURE_TYPES_H
