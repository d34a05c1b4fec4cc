// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_CONE_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_CONE_H

#include <vector>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// A cone singularity of the flat metric: an interior vertex whose angle sum is
/// \f$2\pi - k\pi\f$ instead of \f$2\pi\f$, with \f$k\f$ = `curvature_over_pi`.
///
/// A curvature line field can only have cones whose curvature is a multiple of
/// \f$\pi\f$: a rotation by \f$\pi\f$ maps the pair (minimal, maximal) curvature lines
/// to itself, a rotation by \f$\pi/2\f$ would swap them. Index \f$+1/2\f$ singularities
/// (lemon, monstar) are cones with `curvature_over_pi == 1` (angle \f$\pi\f$); index
/// \f$-1/2\f$ (star) with `curvature_over_pi == -1` (angle \f$3\pi\f$).
template <class VertexDescriptor>
struct Cone
{
  /// The interior vertex that carries the cone.
  VertexDescriptor vertex;
  /// Its curvature \f$2\pi - \Theta\f$ divided by \f$\pi\f$, for an angle sum \f$\Theta\f$.
  int curvature_over_pi = 0;
};

/// The total curvature of a set of cones, in units of \f$\pi\f$.
template <class VertexDescriptor>
int total_curvature_over_pi(const std::vector<Cone<VertexDescriptor>>& cones)
{
  int sum = 0;
  for(const auto& c : cones) sum += c.curvature_over_pi;
  return sum;
}

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_CONE_H
