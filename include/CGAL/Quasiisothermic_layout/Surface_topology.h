// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later

#ifndef CGAL_QUASIISOTHERMIC_LAYOUT_SURFACE_TOPOLOGY_H
#define CGAL_QUASIISOTHERMIC_LAYOUT_SURFACE_TOPOLOGY_H

#include <cstddef>

namespace CGAL {
namespace Quasiisothermic_layout {

/// \ingroup PkgQuasiisothermicLayoutRef
///
/// The topology of a triangulated surface. The layout takes connected surfaces of genus 0:
/// a disk (one boundary loop), a disk with holes (several), a closed surface (none).
struct Surface_topology
{
  std::size_t components = 0;     ///< connected components of faces (across edges)
  std::size_t boundary_loops = 0; ///< closed chains of border edges
  long long euler_characteristic = 0; ///< \f$\chi = V - E + F\f$
  /// of a connected orientable surface: \f$(2 - b - \chi)/2\f$ with \f$b\f$ boundary loops
  long long genus = 0;
};

} // namespace Quasiisothermic_layout
} // namespace CGAL

#endif // CGAL_QUASIISOTHERMIC_LAYOUT_SURFACE_TOPOLOGY_H
