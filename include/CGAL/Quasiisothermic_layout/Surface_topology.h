// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_SURFACE_TOPOLOGY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_SURFACE_TOPOLOGY_H

#include <cstddef>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The topology of a triangulated surface. The layout takes connected surfaces of any
/// genus with any number of boundary loops (a disk, a disk with holes, a closed surface, a
/// surface with handles); a mesh of several components, `Connected_component_layouts`.
struct Surface_topology
{
  std::size_t components = 0;     ///< connected components of faces (across edges)
  std::size_t boundary_loops = 0; ///< closed chains of border edges
  long long euler_characteristic = 0; ///< \f$\chi = V - E + F\f$
  /// of an orientable surface, summed over its components: \f$(2c - b - \chi)/2\f$ with
  /// \f$c\f$ components and \f$b\f$ boundary loops
  long long genus = 0;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_SURFACE_TOPOLOGY_H
