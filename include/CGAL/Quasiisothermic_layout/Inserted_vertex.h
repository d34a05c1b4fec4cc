// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_INSERTED_VERTEX_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_INSERTED_VERTEX_H

#include <array>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// A vertex that a step of the package inserted into the mesh without changing the surface
/// (`split_boundary_slivers()`, `place_cones_at_umbilics()`): its point is the affine
/// combination of the points of `corners` with `weights`, which sum to 1 (one weight is 0
/// when an edge was split). Data given per vertex follows it by the same combination
/// (`interpolate_principal_curvatures()`).
template <class VertexDescriptor>
struct Inserted_vertex
{
  VertexDescriptor vertex;                 ///< the new vertex
  std::array<VertexDescriptor, 3> corners; ///< the corners of the triangle it lies in
  std::array<double, 3> weights;           ///< its barycentric coordinates there
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_INSERTED_VERTEX_H
